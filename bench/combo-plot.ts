/**
 * The combo benchmark's plot as hand-written SVG: per effect subset a bar each for
 * effectgraph, three.js and (where the subset highlights) three.js with OutlinePass,
 * at the median frame time with the IQR as a whisker, and the ratio effectgraph /
 * three.js above each group. (bench/plot.ts draws error over time; bars fit here.)
 */
import type { ComboComparison, ComboRun } from './combo-bench.js';

const width = 900,
  height = 420;
const margin = { left: 70, right: 170, top: 44, bottom: 60 };
const colours = { effectgraph: '#1f77b4', three: '#ff7f0e', 'three-outlinepass': '#fdbf6f' } as const;
const renderers = ['effectgraph', 'three', 'three-outlinepass'] as const;
const names = {
  effectgraph: 'effectgraph',
  three: 'three.js r187',
  'three-outlinepass': 'three.js, OutlinePass',
} as const;
const fixed = (n: number): string => n.toFixed(1);
const escapeXml = (s: string): string => s.replace(/&/g, '&amp;').replace(/</g, '&lt;').replace(/>/g, '&gt;');

/** A round step giving about five intervals up to `max`. */
function step(max: number): number {
  const raw = max / 5;
  const p = 10 ** Math.floor(Math.log10(raw));
  return [1, 2, 5, 10].map((m) => m * p).find((s) => s >= raw) ?? raw;
}

/** Renders the runs as one SVG document. */
export function comboSubsetsSvg(
  runs: readonly ComboRun[],
  comparisons: readonly ComboComparison[],
  title: string,
): string {
  const plotW = width - margin.left - margin.right,
    plotH = height - margin.top - margin.bottom;
  const top = Math.max(...runs.map((r) => r.q3)) * 1.12;
  const yStep = step(top),
    yHi = Math.ceil(top / yStep) * yStep;
  const y = (v: number) => margin.top + plotH - (v / yHi) * plotH;
  const group = plotW / comparisons.length,
    bar = Math.min(32, group / 4);
  const parts: string[] = [
    `<svg xmlns="http://www.w3.org/2000/svg" width="${width}" height="${height}" viewBox="0 0 ${width} ${height}" font-family="sans-serif" font-size="12">`,
    `<rect width="${width}" height="${height}" fill="#fff"/>`,
    `<text x="${margin.left}" y="22" font-size="14" font-weight="bold">${escapeXml(title)}</text>`,
  ];
  for (let v = 0; v <= yHi + 1e-9; v += yStep) {
    parts.push(
      `<line x1="${margin.left}" y1="${fixed(y(v))}" x2="${margin.left + plotW}" y2="${fixed(y(v))}" stroke="#e4e4e4"/>`,
    );
    parts.push(
      `<text x="${margin.left - 6}" y="${fixed(y(v) + 4)}" text-anchor="end">${Number(v.toPrecision(6))}</text>`,
    );
  }
  parts.push(
    `<rect x="${margin.left}" y="${margin.top}" width="${plotW}" height="${plotH}" fill="none" stroke="#333"/>`,
  );
  parts.push(
    `<text transform="translate(18 ${margin.top + plotH / 2}) rotate(-90)" text-anchor="middle">frame time, median ms (whisker: IQR)</text>`,
  );
  parts.push(
    `<text x="${margin.left + plotW / 2}" y="${height - 8}" text-anchor="middle">effect subset (up to "+ transparency" each adds one effect to the one on its left)</text>`,
  );
  comparisons.forEach((c, i) => {
    const centre = margin.left + group * (i + 0.5);
    const drawn = renderers.filter((renderer) =>
      runs.some((run) => run.subset === c.subset && run.renderer === renderer),
    );
    drawn.forEach((renderer, k) => {
      const r = runs.find((run) => run.subset === c.subset && run.renderer === renderer)!;
      const x = centre - (drawn.length * (bar + 4)) / 2 + k * (bar + 4) + 2;
      parts.push(
        `<rect x="${fixed(x)}" y="${fixed(y(r.median))}" width="${fixed(bar)}" height="${fixed(y(0) - y(r.median))}" fill="${colours[renderer]}"/>`,
      );
      const mid = x + bar / 2;
      parts.push(
        `<line x1="${fixed(mid)}" y1="${fixed(y(r.q1))}" x2="${fixed(mid)}" y2="${fixed(y(r.q3))}" stroke="#222" stroke-width="1.5"/>`,
      );
      for (const v of [r.q1, r.q3])
        parts.push(
          `<line x1="${fixed(mid - 5)}" y1="${fixed(y(v))}" x2="${fixed(mid + 5)}" y2="${fixed(y(v))}" stroke="#222" stroke-width="1.5"/>`,
        );
    });
    const highest = Math.max(...runs.filter((r) => r.subset === c.subset).map((r) => r.q3));
    parts.push(
      `<text x="${fixed(centre)}" y="${fixed(y(highest) - 8)}" text-anchor="middle" font-weight="bold">${c.ratio.toFixed(2)}×</text>`,
    );
    // Long names on two lines, split at the space nearest the middle, so that neighbours do not overprint.
    const words = c.subset.split(' ');
    const split =
      c.subset.length <= 14
        ? words.length
        : words.reduce(
            (best, _, i) =>
              Math.abs(words.slice(0, i).join(' ').length - c.subset.length / 2) <
              Math.abs(words.slice(0, best).join(' ').length - c.subset.length / 2)
                ? i
                : best,
            1,
          );
    [words.slice(0, split).join(' '), words.slice(split).join(' ')]
      .filter((l) => l)
      .forEach((line, k) => {
        parts.push(
          `<text x="${fixed(centre)}" y="${margin.top + plotH + 18 + k * 14}" text-anchor="middle">${escapeXml(line)}</text>`,
        );
      });
  });
  renderers.forEach((renderer, i) => {
    const ly = margin.top + 14 + i * 22;
    parts.push(
      `<rect x="${margin.left + plotW + 14}" y="${ly - 9}" width="14" height="14" fill="${colours[renderer]}"/>`,
    );
    parts.push(`<text x="${margin.left + plotW + 34}" y="${ly + 2}">${names[renderer]}</text>`);
  });
  parts.push(`<text x="${margin.left + plotW + 14}" y="${margin.top + 92}">bold: effectgraph /</text>`);
  parts.push(`<text x="${margin.left + plotW + 14}" y="${margin.top + 108}">three.js (medians)</text>`);
  parts.push('</svg>');
  return `${parts.join('\n')}\n`;
}
