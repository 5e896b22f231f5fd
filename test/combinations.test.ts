/**
 * The combination matrix, proven per cell: every pair of effects is declared on one
 * subject (a ball on a floor) and each effect's contribution inside the other is
 * compared, per pixel, with a reference in every view it appears in (the camera, each
 * mirror's virtual scene, the environment mirror's six views), by the checks of
 * test/helpers/combination-checks.ts. A cell is "+" when every comparison is within its
 * tolerance; "✗" cells are known failures listed below with their measured error; a
 * pair is "refused" when the renderer throws an error naming both effects (and the next
 * frame renders). The measured matrix must equal the one in docs/combinations.md
 * (`UPDATE_GOLDEN=1` rewrites it from the measurement).
 */
import assert from 'node:assert/strict';
import { readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { after, test } from 'node:test';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { Renderer } from '../src/renderer.js';
import { updatingGoldens } from './helpers/image-compare.js';
import { type Effect, effects, matrixCamera, sceneOf, twins } from './helpers/combination-scene.js';
import { type Check, CombinationChecks, CombinationReferences } from './helpers/combination-checks.js';

const size = 96;
const device = createHeadlessDevice(size, size);
const renderer = new Renderer(device);
const refs = new CombinationReferences(device, renderer, size);
const checks = new CombinationChecks(refs);
after(() => {
  refs.dispose();
  renderer.dispose();
  device.dispose();
});

/**
 * Cells the matrix measures as wrong today, with what is wrong. The test fails when a
 * cell not listed here fails, and when a listed cell passes (so the list stays true).
 */
const knownFailures: Readonly<Record<string, string>> = {};

/**
 * Cells where a part of the pair has no reference in this matrix: shown "○" with the
 * figure of what was compared, and the reason in the notes.
 */
const notProvenHere: Readonly<Record<string, string>> = {
  'sorted transparency + CSG':
    "transparent CSG has several layers per pixel, and this matrix's glass reference blends one; the solid's ids are compared opaque here, and test/csg-transparency.test.ts compares every layer count against the ray-traced crossings",
  'depth peeling + CSG':
    "transparent CSG has several layers per pixel, and this matrix's glass reference blends one; the solid's ids are compared opaque here, and test/csg-transparency.test.ts compares every layer count against the ray-traced crossings",
  'HatchingShading + environment mirror':
    "hatching strokes are laid out in screen pixels, and the cube's faces (128²) have other pixels than this matrix's six reference views (96²): the figure is shown, not judged",
};

/** Pairs that are one effect's techniques: the scene has one transparency technique, and an Alternative's alpha replaces the material's. */
const oneOf = (a: Effect, b: Effect) => a.category === 'transparency' && b.category === 'transparency';
const surfaces = ['PR surface', 'NPR surface'];
/** Bumpmaps for different lights combine: the diagonal's second one bumps a light of its own. */
const bumpmap = (e: Effect) => e.named.source === 'Bumpmap';

interface Excuse {
  readonly mark: string;
  readonly why: string;
  readonly note: RegExp;
  readonly applies: (a: Effect, b: Effect) => boolean;
}

/** Where explain() says why an effect does not apply, and the check then proves what is drawn instead. */
const excuses: readonly Excuse[] = [
  {
    mark: 's',
    why: 'one surface shading per shape: the inner one draws, the outer one does not apply',
    note: /one surface shading per shape/,
    applies: (a, b) => surfaces.includes(a.category) && surfaces.includes(b.category) && !(bumpmap(a) && bumpmap(b)),
  },
  {
    mark: 't',
    why: 'EdgeEnhancement draws no lines on transparent shapes',
    note: /draws no lines on \d+ transparent shape/,
    applies: (a, b) =>
      [a.name, b.name].includes('EdgeEnhancement') &&
      [a.name, b.name].some((n) => n === 'sorted transparency' || n === 'depth peeling'),
  },
  {
    mark: 'n',
    why: 'NPR shading ignores shadows: the NPR shape takes none, its own shadow falls on the others',
    note: /NPR shading ignores shadows/,
    applies: (a, b) => [a.category, b.category].includes('NPR surface') && [a.category, b.category].includes('shadows'),
  },
];

type Outcome =
  | { kind: 'checked'; checks: Check[]; marks: string[] }
  | { kind: 'refused'; message: string }
  | { kind: 'wrong'; problem: string };

/** The checks of `effect`'s contribution beside `other` (or alone). */
function checksOf(
  effect: Effect,
  other: Effect | undefined,
  pair: readonly Effect[],
  marks: readonly string[],
): Check[] {
  switch (effect.family) {
    case 'shadow':
      return [checks.shadow(effect, pair, { name: 'camera', camera: matrixCamera }, {}, null)];
    case 'highlighting':
      // Two highlights are compared together, once.
      if (!other || (other.family === 'highlighting' && pair[0] !== effect)) return [];
      return [checks.highlight(effect, other)];
    case 'surface':
      if (!other) return [];
      if (bumpmap(effect) && bumpmap(other)) return pair[0] === effect ? [checks.bumps(effect, other)] : [];
      if (other.family === 'surface') return pair[1] === other ? [checks.surface(effect, other, other)] : [];
      if (other.family === 'transparency' && marks.includes('t')) return [];
      return [checks.surface(effect, other)];
    case 'transparency':
      // Transparent CSG has several layers (see notProvenHere); an Alternative shows the solid's front layer only.
      if (other?.family === 'csg' && effect.name !== 'Alternative') return [];
      return [checks.transparency(effect, other, marks.includes('t'))];
    case 'mirror':
      return checks.mirror(effect, pair);
    case 'csg':
      return [checks.csg(effect, other)];
    case 'global':
      return [];
  }
}

function measure(pair: readonly Effect[]): Outcome {
  const [a, b] = pair as [Effect, Effect | undefined];
  let explain: string;
  try {
    renderer.render(sceneOf(pair), matrixCamera);
    explain = renderer.explain();
  } catch (error) {
    const message = (error as Error).message;
    if (!b || !(a.named.test(message) && b.named.test(message)))
      return { kind: 'wrong', problem: `refused without naming both: ${message}` };
    // The renderer stays usable after a refusal.
    renderer.render(sceneOf([a]), matrixCamera);
    return { kind: 'refused', message };
  }
  const marks: string[] = [];
  if (b)
    for (const x of excuses) {
      if (!x.applies(a, b)) continue;
      if (!x.note.test(explain)) return { kind: 'wrong', problem: `explain() does not say: ${x.why}` };
      marks.push(x.mark);
    }
  if (pair.some((e) => e.family === 'global')) return { kind: 'checked', checks: [checks.global(pair)], marks };
  const found = [...checksOf(a, b, pair, marks), ...(b ? checksOf(b, a, pair, marks) : [])];
  return { kind: 'checked', checks: found, marks };
}

const failing = (c: Check) => c.off > c.tolerance;
const percent = (c: Check) => (c.checked > 0 ? (100 * c.off) / c.checked : 0);
const worstOf = (cs: readonly Check[]) => cs.reduce((w, c) => (percent(c) > percent(w) ? c : w), cs[0]!);
const figure = (c: Check) => `${percent(c).toFixed(1)} %`;

function cell(o: Outcome, name: string): string {
  if (o.kind === 'refused') return 'refused';
  if (o.kind === 'wrong') return 'WRONG';
  if (o.checks.length === 0) return '?';
  const worst = worstOf(o.checks);
  const mark = o.marks.length > 0 ? ` (${o.marks.join(', ')})` : '';
  if (name in notProvenHere) return `○ ${figure(worst)}${mark}`;
  if (o.checks.some(failing)) return `✗ ${figure(worstOf(o.checks.filter(failing)))}${mark}`;
  return `+ ${figure(worst)}${mark}`;
}

const line = (c: Check) =>
  `${c.what}: ${c.off} of ${c.checked} px off (may be ${c.tolerance})${c.vacuous ? ', too few px to prove much' : ''}`;

const docPath = join(import.meta.dirname, '..', 'docs', 'combinations.md');
const BEGIN = '<!-- measured matrix: generated by test/combinations.test.ts -->';
const END = '<!-- end of measured matrix -->';

test('every pair of effects is checked against references in every view, or refused naming both; docs/combinations.md shows the errors', () => {
  const rows: string[] = [];
  const failures: string[] = [];
  const unproven: string[] = [];
  const measuredFailures = new Map<string, string>();
  const refused: string[] = [];
  /** Passing comparisons of few pixels: the effect shows little in that view of this scene. */
  const thin: string[] = [];
  let cellCount = 0;
  const marks = new Set<string>();
  rows.push(`| | ${effects.map((e) => e.name).join(' | ')} |`, `|---|${effects.map(() => '---').join('|')}|`);
  for (let i = 0; i < effects.length; i++) {
    const cells: string[] = [];
    for (let j = 0; j < effects.length; j++) {
      const a = effects[i]!,
        b = effects[j]!;
      if (j < i) {
        cells.push('');
        continue;
      }
      const second = j === i ? twins[a.name] : b;
      if (!second || oneOf(a, second)) {
        cells.push(j === i ? '·' : 'one of');
        continue;
      }
      const name = `${a.name} + ${second.name}`;
      const o = measure([a, second]);
      cellCount++;
      cells.push(cell(o, name));
      if (o.kind === 'wrong') failures.push(`${name}: ${o.problem}`);
      if (o.kind === 'refused') refused.push(`- **${name}**: ${o.message}`);
      if (o.kind !== 'checked') continue;
      for (const m of o.marks) marks.add(m);
      for (const c of o.checks) console.log(`${name} — ${line(c)}`);
      for (const c of o.checks) if (c.vacuous && !failing(c)) thin.push(`- ${name}: ${line(c)}`);
      if (o.checks.length === 0) unproven.push(name);
      const bad = o.checks.filter(failing);
      if (bad.length > 0 && !(name in notProvenHere)) measuredFailures.set(name, bad.map(line).join('; '));
    }
    rows.push(`| **${effects[i]!.name}** | ${cells.join(' | ')} |`);
  }
  const alone: string[] = ['| effect alone | compared | error |', '|---|---|---|'];
  for (const e of effects) {
    const o = measure([e]);
    if (o.kind !== 'checked') {
      failures.push(`${e.name} alone: ${o.kind}`);
      continue;
    }
    const found = e.family === 'global' ? [checks.global([e])] : checksOf(e, undefined, [e], []);
    for (const c of found) {
      console.log(`${e.name} alone — ${line(c)}`);
      alone.push(`| ${e.name} | ${c.what} | ${c.off} of ${c.checked} px (may be ${c.tolerance}) |`);
      if (failing(c)) failures.push(`${e.name} alone: ${line(c)}`);
    }
  }
  const known = Object.entries(knownFailures).map(
    ([pair, why]) => `- **${pair}** (✗): ${why}; measured: ${measuredFailures.get(pair) ?? 'passes now'}`,
  );
  const notes = [
    ...(known.length > 0 ? ['Known failures:', '', ...known, ''] : []),
    'Not proven by this matrix:',
    '',
    ...Object.entries(notProvenHere).map(([pair, why]) => `- **${pair}** (○): ${why}`),
    '',
    'Refused pairs, with the message the renderer gives:',
    '',
    ...refused,
    '',
    ...excuses.filter((x) => marks.has(x.mark)).map((x) => `- (${x.mark}) ${x.why} (said in \`explain()\`)`),
    '',
    'Comparisons within tolerance that cover few pixels (the effect shows little in that view of this scene):',
    '',
    ...thin,
  ];
  console.log(`${cellCount} cells from ${refs.renders} renders and ${refs.traces} ray-traced views`);
  const measured = [BEGIN, '', ...rows, '', ...notes, '', ...alone, '', END].join('\n');
  console.log(measured);
  for (const [pair, what] of measuredFailures) if (!(pair in knownFailures)) failures.push(`${pair}: ${what}`);
  for (const pair of Object.keys(knownFailures))
    if (!measuredFailures.has(pair)) failures.push(`${pair} is listed as a known failure but passes`);
  for (const pair of unproven) failures.push(`${pair}: no check compares it`);
  const doc = readFileSync(docPath, 'utf8');
  const start = doc.indexOf(BEGIN),
    end = doc.indexOf(END);
  assert.ok(start >= 0 && end > start, `docs/combinations.md lacks the markers ${BEGIN} … ${END}`);
  if (updatingGoldens()) writeFileSync(docPath, doc.slice(0, start) + measured + doc.slice(end + END.length));
  assert.deepEqual(failures, [], 'cells off their reference, unproven, or refused without naming both');
  if (!updatingGoldens())
    assert.equal(
      doc.slice(start, end + END.length),
      measured,
      'docs/combinations.md does not show the measured matrix; rerun with UPDATE_GOLDEN=1 and review the diff',
    );
});
