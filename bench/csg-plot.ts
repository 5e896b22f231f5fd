/**
 * The CSG scaling plot as hand-written SVG: three log–log panels, frame time over the
 * primitive count n (disjoint holes; rods with overlapping screen boxes) and over the
 * depth complexity k, one curve per setting, with
 * dashed slope-1 and slope-2 guides so O(n) and O(n²) read off directly.
 * (bench/plot.ts draws error over time for the knobs; its axes do not fit here.)
 */
import type { CsgExponent, CsgScalingPoint, CsgSweep } from './csg-bench.js';

const panelW = 300,
  panelH = 300;
const margin = { left: 64, right: 24, top: 48, bottom: 52 };
const width = 3 * (margin.left + panelW + margin.right) + 170,
  height = margin.top + panelH + margin.bottom;
const colours = ['#1f77b4', '#d62728', '#2ca02c', '#ff7f0e'];
const fixed = (n: number): string => n.toFixed(1);

/** Powers of two and 1-2-5 steps inside [lo, hi]. */
function ticks(lo: number, hi: number, base: 2 | 10): number[] {
  const out: number[] = [];
  if (base === 2) {
    for (let t = 2 ** Math.ceil(Math.log2(lo)); t <= hi; t *= 2) out.push(t);
    return out;
  }
  for (let d = 10 ** Math.floor(Math.log10(lo)); d <= hi; d *= 10)
    for (const m of [1, 2, 5]) if (m * d >= lo && m * d <= hi) out.push(m * d);
  return out;
}

/** Renders both sweeps as one SVG document. */
export function csgScalingSvg(
  points: readonly CsgScalingPoint[],
  exponents: readonly CsgExponent[],
  title: string,
): string {
  const labels = [...new Set(points.map((p) => p.setting))];
  const parts = [
    `<svg xmlns="http://www.w3.org/2000/svg" width="${width}" height="${height}" viewBox="0 0 ${width} ${height}" font-family="sans-serif" font-size="12">`,
    `<rect width="${width}" height="${height}" fill="#fff"/>`,
    `<text x="${margin.left}" y="22" font-size="14" font-weight="bold">${title}</text>`,
  ];
  const sweeps: readonly CsgSweep[] = ['n', 'n-overlap', 'k'];
  const axis: Record<CsgSweep, string> = {
    n: 'n disjoint spheres (k = 1)',
    'n-overlap': 'n rods, boxes overlap (k = 1)',
    k: 'depth complexity k (n = 32)',
  };
  sweeps.forEach((sweep, panel) => {
    const pts = points.filter((p) => p.sweep === sweep);
    const xOf = (p: CsgScalingPoint) => (sweep === 'k' ? p.k : p.n);
    const xs = pts.map(xOf),
      ys = pts.map((p) => p.median);
    const xLo = Math.min(...xs) / 1.2,
      xHi = Math.max(...xs) * 1.2,
      yLo = Math.min(...ys) / 1.5,
      yHi = Math.max(...ys) * 1.5;
    const left = panel * (margin.left + panelW + margin.right) + margin.left;
    const x = (v: number) => left + (Math.log(v / xLo) / Math.log(xHi / xLo)) * panelW;
    const y = (v: number) => margin.top + panelH - (Math.log(v / yLo) / Math.log(yHi / yLo)) * panelH;
    for (const t of ticks(xLo, xHi, 2)) {
      parts.push(
        `<line x1="${fixed(x(t))}" y1="${margin.top}" x2="${fixed(x(t))}" y2="${margin.top + panelH}" stroke="#e4e4e4"/>`,
      );
      parts.push(`<text x="${fixed(x(t))}" y="${margin.top + panelH + 16}" text-anchor="middle">${t}</text>`);
    }
    for (const t of ticks(yLo, yHi, 10)) {
      parts.push(`<line x1="${left}" y1="${fixed(y(t))}" x2="${left + panelW}" y2="${fixed(y(t))}" stroke="#e4e4e4"/>`);
      parts.push(`<text x="${left - 6}" y="${fixed(y(t) + 4)}" text-anchor="end">${t}</text>`);
    }
    // Guides through the lowest curve's first point: slope 1 (linear) and 2 (quadratic).
    const anchorX = Math.min(...xs),
      anchorY = Math.min(...pts.filter((p) => xOf(p) === anchorX).map((p) => p.median));
    for (const slope of [1, 2]) {
      const endX = xHi / 1.2,
        endY = Math.min(yHi, anchorY * (endX / anchorX) ** slope);
      const realX = anchorX * (endY / anchorY) ** (1 / slope);
      parts.push(
        `<line x1="${fixed(x(anchorX))}" y1="${fixed(y(anchorY))}" x2="${fixed(x(realX))}" y2="${fixed(y(endY))}" stroke="#999" stroke-dasharray="4 4"/>`,
      );
      parts.push(`<text x="${fixed(x(realX) + 4)}" y="${fixed(y(endY) + 12)}" fill="#777">slope ${slope}</text>`);
    }
    parts.push(`<rect x="${left}" y="${margin.top}" width="${panelW}" height="${panelH}" fill="none" stroke="#333"/>`);
    parts.push(`<text x="${left + panelW / 2}" y="${height - 14}" text-anchor="middle">${axis[sweep]}, log</text>`);
    if (panel === 0)
      parts.push(
        `<text transform="translate(16 ${margin.top + panelH / 2}) rotate(-90)" text-anchor="middle">median ms/frame, log</text>`,
      );
    labels.forEach((label, i) => {
      const curve = pts.filter((p) => p.setting === label).sort((a, b) => xOf(a) - xOf(b));
      if (curve.length === 0) return;
      const colour = colours[i % colours.length]!;
      parts.push(
        `<path d="${curve.map((p, j) => `${j === 0 ? 'M' : 'L'}${fixed(x(xOf(p)))},${fixed(y(p.median))}`).join(' ')}" fill="none" stroke="${colour}" stroke-width="2"/>`,
      );
      for (const p of curve)
        parts.push(`<circle cx="${fixed(x(xOf(p)))}" cy="${fixed(y(p.median))}" r="3.5" fill="${colour}"/>`);
    });
  });
  const legendX = 3 * (margin.left + panelW + margin.right);
  labels.forEach((label, i) => {
    const colour = colours[i % colours.length]!,
      ly = margin.top + 12 + i * 36;
    const e = (s: CsgSweep) => exponents.find((x) => x.sweep === s && x.setting === label)?.exponent.toFixed(2) ?? '–';
    parts.push(
      `<line x1="${legendX}" y1="${ly}" x2="${legendX + 22}" y2="${ly}" stroke="${colour}" stroke-width="2"/>`,
    );
    parts.push(`<text x="${legendX + 28}" y="${ly + 4}">${label}</text>`);
    parts.push(
      `<text x="${legendX + 28}" y="${ly + 18}" fill="#555">n^${e('n')} / n^${e('n-overlap')}, k^${e('k')}</text>`,
    );
  });
  parts.push('</svg>');
  return `${parts.join('\n')}\n`;
}
