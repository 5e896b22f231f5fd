/**
 * The error-vs-time plot as hand-written SVG: one curve per knob and backend, frame
 * time (median, log scale) on x, RMSE against the reference on y, each point labelled
 * with its knob value.
 */
import type { KnobRun } from './records.js';

const width = 780,
  height = 440;
const margin = { left: 70, right: 210, top: 40, bottom: 56 };
const colours = ['#1f77b4', '#d62728', '#2ca02c', '#ff7f0e', '#9467bd', '#8c564b'];

const escapeXml = (s: string): string => s.replace(/&/g, '&amp;').replace(/</g, '&lt;').replace(/>/g, '&gt;');
const fixed = (n: number): string => n.toFixed(1);

/** 1-2-5 steps covering [lo, hi], for log-scale ticks. */
function logTicks(lo: number, hi: number): number[] {
  const ticks: number[] = [];
  for (let decade = 10 ** Math.floor(Math.log10(lo)); decade <= hi; decade *= 10) {
    for (const m of [1, 2, 5]) if (m * decade >= lo && m * decade <= hi) ticks.push(m * decade);
  }
  return ticks;
}

/** A round step giving about five intervals up to `max`. */
function linearStep(max: number): number {
  const raw = max / 5;
  const p = 10 ** Math.floor(Math.log10(raw));
  return [1, 2, 5, 10].map((m) => m * p).find((s) => s >= raw) ?? raw;
}

/** Renders the runs of every knob as one SVG document. */
export function errorVsTimeSvg(runs: readonly KnobRun[], title: string): string {
  const curves = new Map<string, KnobRun[]>();
  for (const r of runs) {
    const key = `${r.knob} · ${r.backend}`;
    curves.set(key, [...(curves.get(key) ?? []), r]);
  }
  const times = runs.map((r) => r.median);
  const xLo = Math.min(...times) / 1.3,
    xHi = Math.max(...times) * 1.3;
  const yStep = linearStep(Math.max(...runs.map((r) => r.rmse), 0.5) * 1.1);
  const yHi = Math.ceil((Math.max(...runs.map((r) => r.rmse), 0.5) * 1.1) / yStep) * yStep;
  const plotW = width - margin.left - margin.right,
    plotH = height - margin.top - margin.bottom;
  const x = (ms: number) => margin.left + (Math.log(ms / xLo) / Math.log(xHi / xLo)) * plotW;
  const y = (e: number) => margin.top + plotH - (e / yHi) * plotH;

  const parts: string[] = [
    `<svg xmlns="http://www.w3.org/2000/svg" width="${width}" height="${height}" viewBox="0 0 ${width} ${height}" font-family="sans-serif" font-size="12">`,
    `<rect width="${width}" height="${height}" fill="#fff"/>`,
    `<text x="${margin.left}" y="22" font-size="14" font-weight="bold">${escapeXml(title)}</text>`,
  ];
  for (const t of logTicks(xLo, xHi)) {
    parts.push(
      `<line x1="${fixed(x(t))}" y1="${margin.top}" x2="${fixed(x(t))}" y2="${margin.top + plotH}" stroke="#e4e4e4"/>`,
    );
    parts.push(`<text x="${fixed(x(t))}" y="${margin.top + plotH + 16}" text-anchor="middle">${t}</text>`);
  }
  for (let e = 0; e <= yHi + 1e-9; e += yStep) {
    parts.push(
      `<line x1="${margin.left}" y1="${fixed(y(e))}" x2="${margin.left + plotW}" y2="${fixed(y(e))}" stroke="#e4e4e4"/>`,
    );
    parts.push(
      `<text x="${margin.left - 6}" y="${fixed(y(e) + 4)}" text-anchor="end">${Number(e.toPrecision(6))}</text>`,
    );
  }
  parts.push(
    `<rect x="${margin.left}" y="${margin.top}" width="${plotW}" height="${plotH}" fill="none" stroke="#333"/>`,
  );
  parts.push(
    `<text x="${margin.left + plotW / 2}" y="${height - 14}" text-anchor="middle">frame time, median ms (log scale)</text>`,
  );
  parts.push(
    `<text transform="translate(18 ${margin.top + plotH / 2}) rotate(-90)" text-anchor="middle">error: RMSE vs reference (0–255)</text>`,
  );

  [...curves].forEach(([key, points], i) => {
    const colour = colours[i % colours.length]!;
    const sorted = [...points].sort((a, b) => a.median - b.median);
    const path = sorted.map((p, j) => `${j === 0 ? 'M' : 'L'}${fixed(x(p.median))},${fixed(y(p.rmse))}`).join(' ');
    parts.push(`<path d="${path}" fill="none" stroke="${colour}" stroke-width="2"/>`);
    // Curves share their cheapest point (MSAA off = supersample 1×): alternate curves label below, so labels do not overprint.
    const labelDy = i % 2 === 0 ? -7 : 16;
    for (const p of sorted) {
      parts.push(`<circle cx="${fixed(x(p.median))}" cy="${fixed(y(p.rmse))}" r="4" fill="${colour}"/>`);
      const dy = y(p.rmse) + 16 > margin.top + plotH ? -7 : labelDy;
      parts.push(
        `<text x="${fixed(x(p.median) + 6)}" y="${fixed(y(p.rmse) + dy)}" fill="${colour}">${escapeXml(p.value)}</text>`,
      );
    }
    const ly = margin.top + 12 + i * 20;
    parts.push(
      `<line x1="${margin.left + plotW + 14}" y1="${ly}" x2="${margin.left + plotW + 38}" y2="${ly}" stroke="${colour}" stroke-width="2"/>`,
    );
    parts.push(`<text x="${margin.left + plotW + 44}" y="${ly + 4}">${escapeXml(key)}</text>`);
  });
  parts.push('</svg>');
  return `${parts.join('\n')}\n`;
}
