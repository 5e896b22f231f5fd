#!/usr/bin/env node
// Draws docs/architecture.svg from the source tree: one box per room (a folder of src,
// and each folder of src/techniques), in layers, and an arrow from a room to every room
// it imports at run time (type-only imports leave no code behind and are not drawn).
// `--check` exits 1 when the picture on disk differs from the one the tree gives.
import { readdirSync, readFileSync, statSync, writeFileSync } from 'node:fs';
import { dirname, join, relative, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const src = join(root, 'src');
const out = join(root, 'docs', 'architecture.svg');

/** The layers, top to bottom; every room of the tree must be in one (the test checks). */
export const layers = [
  { name: 'entry points', rooms: ['entries'] },
  {
    name: 'effect modules',
    rooms: [
      'techniques/shadows',
      'techniques/mirrors',
      'techniques/transparency',
      'techniques/highlighting',
      'techniques/shading',
      'techniques/csg',
    ],
  },
  { name: 'services', rooms: ['techniques/global', 'techniques/culling', 'techniques/picking'] },
  { name: 'core', rooms: ['techniques/core', 'techniques/resources'] },
  { name: 'description and GPU code', rooms: ['scene', 'shaders', 'csg'] },
  { name: 'WebGL2', rooms: ['gl'] },
];

function filesUnder(dir) {
  return readdirSync(dir).flatMap((e) => {
    const p = join(dir, e);
    return statSync(p).isDirectory() ? filesUnder(p) : p.endsWith('.ts') ? [p] : [];
  });
}

/** The room a source file lives in. */
export function roomOf(file) {
  const parts = relative(src, file).split('/');
  if (parts.length === 1) return 'entries';
  if (parts[0] === 'techniques') return parts.length === 2 ? 'techniques/core' : `techniques/${parts[1]}`;
  return parts[0];
}

/** The rooms of the tree, and the run-time imports between them with their counts. */
export function roomGraph() {
  const rooms = new Set();
  const edges = new Map();
  const statement = /(?:^|\n)\s*(import|export)\s(type\s)?[^'";]*?from\s*['"](\.[^'"]+)['"]/g;
  // The index of src/techniques only lists the rooms; it is no room of its own.
  for (const file of filesUnder(src).filter((f) => f !== join(src, 'techniques', 'index.ts'))) {
    const from = roomOf(file);
    rooms.add(from);
    for (const m of readFileSync(file, 'utf8').matchAll(statement)) {
      if (m[2]) continue;
      const to = roomOf(resolve(dirname(file), m[3].replace(/\.js$/, '.ts')));
      if (to === from) continue;
      const key = `${from}→${to}`;
      edges.set(key, (edges.get(key) ?? 0) + 1);
    }
  }
  return { rooms, edges };
}

const escapeXml = (s) => s.replace(/&/g, '&amp;').replace(/</g, '&lt;').replace(/>/g, '&gt;');

/** The SVG text of the diagram. */
export function diagram() {
  const { rooms, edges } = roomGraph();
  const boxW = 164;
  const boxH = 34;
  const gapX = 24;
  const rowH = 96;
  const left = 170;
  const width = left + 6 * (boxW + gapX) + 20;
  const height = layers.length * rowH + 40;
  const at = new Map();
  layers.forEach((layer, row) => {
    const present = layer.rooms.filter((r) => rooms.has(r));
    const span = present.length * boxW + (present.length - 1) * gapX;
    const x0 = left + (6 * (boxW + gapX) - gapX - span) / 2;
    for (const [i, room] of present.entries()) at.set(room, { x: x0 + i * (boxW + gapX), y: 30 + row * rowH });
  });
  const parts = [
    `<svg xmlns="http://www.w3.org/2000/svg" width="${width}" height="${height}" viewBox="0 0 ${width} ${height}" font-family="sans-serif" font-size="12">`,
    '<title>effectgraph: layers and rooms of the source, with run-time imports between rooms</title>',
    '<defs><marker id="arrow" viewBox="0 0 10 10" refX="10" refY="5" markerWidth="6" markerHeight="6" orient="auto-start-reverse"><path d="M 0 0 L 10 5 L 0 10 z" fill="#8a8f98"/></marker></defs>',
    `<rect width="${width}" height="${height}" fill="#ffffff"/>`,
  ];
  layers.forEach((layer, row) => {
    parts.push(`<text x="12" y="${30 + row * rowH + boxH / 2 + 4}" fill="#555">${escapeXml(layer.name)}</text>`);
  });
  for (const [key, count] of [...edges].sort()) {
    const [from, to] = key.split('→');
    const a = at.get(from);
    const b = at.get(to);
    if (!a || !b) continue;
    const down = b.y > a.y;
    const x1 = a.x + boxW / 2;
    const y1 = down ? a.y + boxH : a.y;
    const x2 = b.x + boxW / 2;
    const y2 = b.y === a.y ? b.y + boxH / 2 : down ? b.y : b.y + boxH;
    parts.push(
      `<line x1="${x1}" y1="${y1}" x2="${x2}" y2="${y2}" stroke="#8a8f98" stroke-width="${Math.min(3, 0.6 + Math.log2(count) / 2).toFixed(2)}" marker-end="url(#arrow)" opacity="0.55"><title>${escapeXml(`${from} imports ${to} (${count})`)}</title></line>`,
    );
  }
  for (const [room, { x, y }] of at) {
    const module = layers[1].rooms.includes(room);
    parts.push(
      `<rect x="${x}" y="${y}" width="${boxW}" height="${boxH}" rx="6" fill="${module ? '#e8f1fb' : '#f3f3f3'}" stroke="${module ? '#3d7cc9' : '#888'}"/>`,
      `<text x="${x + boxW / 2}" y="${y + boxH / 2 + 4}" text-anchor="middle" fill="#222">${escapeXml(room === 'entries' ? 'src/*.ts (entries)' : `src/${room}`)}</text>`,
    );
  }
  parts.push('</svg>');
  return `${parts.join('\n')}\n`;
}

if (process.argv[1] === fileURLToPath(import.meta.url)) {
  const text = diagram();
  if (process.argv.includes('--check')) {
    const current = readFileSync(out, 'utf8');
    if (current !== text) {
      console.error('docs/architecture.svg is out of date: run node scripts/architecture-diagram.mjs');
      process.exit(1);
    }
  } else {
    writeFileSync(out, text);
    console.log(`wrote ${relative(root, out)}`);
  }
}
