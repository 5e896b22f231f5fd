/**
 * The semantic combination matrix (§3.8.1, Abb. 13; DESIGN §3) as measured: every pair
 * of effects is declared on the same subject — a ball on a floor — and rendered. A pair
 * *renders* when each effect still changes the picture in the other's presence (more
 * than 40 pixels by more than 8/255 against the frame with the other effect alone); it
 * is *refused* when the renderer throws an error that names both effects; it is
 * *ignored* when one effect makes no difference — allowed only where `explain()` says
 * why (one surface shading per shape; NPR shading ignores shadows). Anything else —
 * an effect silently lost — fails. The measured matrix must equal the one in
 * docs/combinations.md (`UPDATE_GOLDEN=1` rewrites that table from the measurement).
 */
import assert from 'node:assert/strict';
import { readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { after, test } from 'node:test';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import type { Attribute } from '../src/scene/attribute.js';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { box, plane, sphere } from '../src/scene/generators.js';
import { GreyscaleFilter, type GlobalEffect } from '../src/scene/global-effects.js';
import { DepthOfField } from '../src/scene/accumulation-effects.js';
import { Group } from '../src/scene/group.js';
import { AmbientLight, DirectionalLight } from '../src/scene/light.js';
import { Material } from '../src/scene/material.js';
import { EnvironmentMirror, Mirrored, PlanarMirror } from '../src/scene/mirror.js';
import type { SceneNode } from '../src/scene/node.js';
import { Scene } from '../src/scene/scene.js';
import type { ShadowTechniqueName } from '../src/scene/shadow-settings.js';
import { ShadowCasting, Shadowed } from '../src/scene/shadow.js';
import { Shape } from '../src/scene/shape.js';
import { Silhouette } from '../src/scene/silhouette.js';
import { Bumpmap, ToonShading } from '../src/scene/surface-shading.js';
import { EdgeEnhancement, GoochShading, HatchingShading } from '../src/scene/npr-shading.js';
import { Halo } from '../src/scene/halo.js';
import { TextureEdges } from '../src/scene/texture-edges.js';
import { Alternative } from '../src/scene/alternative.js';
import { CSGPrimitive, CSGSubtraction } from '../src/scene/csg.js';
import { Texture } from '../src/scene/texture.js';
import { Transform } from '../src/scene/transform.js';
import { Renderer } from '../src/renderer.js';
import { updatingGoldens } from './helpers/image-compare.js';

const size = 96;
const device = createHeadlessDevice(size, size);
after(() => device.dispose());
const camera = new PerspectiveCamera({ fovY: 0.9, near: 0.1, far: 60, position: [2.4, 2.6, 5.5], target: [0, 0.8, 0] });

/** What effects put into the test scene. */
interface Declaration {
  /** Attributes before the subject (the ball), outermost first. */
  readonly subject: Attribute[];
  /** Extra nodes: lights, mirrors, casters. */
  readonly nodes: SceneNode[];
  /** Attributes before the floor. */
  readonly floor: Attribute[];
  /** Placed first in the scene: Mirrored attributes, so everything after appears in the mirror. */
  readonly head: Attribute[];
  alpha: number;
  readonly effects: GlobalEffect[];
  /** The scene's transparency technique. */
  transparency: 'sorted' | 'depth-peeling';
  /** Build the subject as a CSG solid: the ball with a box carved out of it. */
  csg: boolean;
}

/** One effect of the matrix: its row, what it declares, and how errors name it. */
interface Effect {
  readonly name: string;
  readonly category:
    | 'PR surface'
    | 'NPR surface'
    | 'highlighting'
    | 'transparency'
    | 'shadows'
    | 'reflection'
    | 'post-processing'
    | 'CSG';
  readonly declare: (d: Declaration) => void;
  /** Matches this effect in an error message or an explain() note. */
  readonly named: RegExp;
}

function normalMap(): Texture {
  const n = 16;
  const data = new Uint8Array(n * n * 4);
  for (let j = 0; j < n; j++)
    for (let i = 0; i < n; i++) {
      const x = 0.6 * Math.sin((2 * Math.PI * i) / 4),
        y = 0.6 * Math.cos((2 * Math.PI * j) / 4);
      const l = Math.hypot(x, y, 1);
      data.set(
        [Math.round((x / l + 1) * 127.5), Math.round((y / l + 1) * 127.5), Math.round((1 / l + 1) * 127.5), 255],
        4 * (j * n + i),
      );
    }
  return new Texture({ width: n, height: n, data }, { colorSpace: 'linear' });
}

/** A shadow-casting light of its own per shadow effect: shadows combine for different lights (Abb. 13, note 1). */
function shadowEffect(name: string, technique: ShadowTechniqueName, direction: [number, number, number]): Effect {
  return {
    name,
    category: 'shadows',
    named: /ShadowVolume|shadow volume|Shadow|shadow/,
    declare: (d) => {
      const light = new DirectionalLight({ name, direction, intensity: 0.8, shadow: { technique, mapSize: 512 } });
      // A lid over the ball, so the subject receives a shadow as well as casting one.
      d.nodes.push(
        light,
        new Group([
          Transform.translate(-direction[0] * 0.9, 2.1, -direction[2] * 0.9),
          new ShadowCasting({ light }),
          new Shape(box({ width: 0.6, height: 0.08, depth: 0.6 }), {
            attributes: [new Material({ diffuse: [0.2, 0.2, 0.2] })],
          }),
        ]),
      );
      d.subject.push(new ShadowCasting({ light }), new Shadowed({ light }));
      d.floor.push(new Shadowed({ light }));
    },
  };
}

const effects: Effect[] = [
  {
    name: 'Bumpmap',
    category: 'PR surface',
    named: /Bumpmap/,
    declare: (d) => {
      d.subject.push(new Bumpmap({ name: 'bumps', normalMap: normalMap() }));
    },
  },
  {
    name: 'ToonShading',
    category: 'NPR surface',
    named: /ToonShading|NPR/,
    declare: (d) => {
      d.subject.push(new ToonShading({ name: 'toon', bands: 3 }));
    },
  },
  {
    name: 'GoochShading',
    category: 'NPR surface',
    named: /GoochShading|NPR/,
    declare: (d) => {
      d.subject.push(new GoochShading({ name: 'gooch' }));
    },
  },
  {
    name: 'HatchingShading',
    category: 'NPR surface',
    named: /HatchingShading|NPR/,
    declare: (d) => {
      d.subject.push(new HatchingShading({ name: 'hatching', spacing: 4 }));
    },
  },
  {
    name: 'EdgeEnhancement',
    category: 'NPR surface',
    named: /EdgeEnhancement/,
    declare: (d) => {
      d.subject.push(new EdgeEnhancement({ name: 'edges', width: 2 }));
    },
  },
  {
    name: 'Silhouette',
    category: 'highlighting',
    named: /Silhouette/,
    declare: (d) => {
      d.subject.push(new Silhouette({ name: 'outline', color: [0.1, 1, 0.2], width: 3 }));
    },
  },
  {
    name: 'Halo',
    category: 'highlighting',
    named: /Halo/,
    declare: (d) => {
      d.subject.push(new Halo({ name: 'glow', color: [1, 0.2, 0.9], width: 10, opacity: 0.8 }));
    },
  },
  {
    name: 'TextureEdges',
    category: 'highlighting',
    named: /TextureEdges/,
    declare: (d) => {
      d.subject.push(new TextureEdges({ name: 'strokes', stroke: 'ink', color: [0.1, 0.1, 0.9], width: 3 }));
    },
  },
  {
    name: 'sorted transparency',
    category: 'transparency',
    named: /alpha|Transparency/,
    declare: (d) => {
      d.alpha = 0.5;
    },
  },
  {
    name: 'depth peeling',
    category: 'transparency',
    named: /alpha|DepthPeeling|transparen/,
    declare: (d) => {
      d.alpha = 0.5;
      d.transparency = 'depth-peeling';
    },
  },
  {
    name: 'Alternative',
    category: 'transparency',
    named: /Alternative/,
    declare: (d) => {
      d.subject.push(new Alternative({ name: 'design', id: 'design', alpha: 0.5 }));
    },
  },
  shadowEffect('shadow map', 'shadow-map', [0.5, -1, -0.4]),
  shadowEffect('shadow volume', 'shadow-volume', [-0.5, -1, -0.3]),
  shadowEffect('soft shadow map', 'soft-shadow-map', [0.2, -1, 0.5]),
  {
    name: 'stencil mirror',
    category: 'reflection',
    named: /PlanarMirror|mirror/,
    declare: (d) => {
      const mirror = new PlanarMirror({ name: 'back mirror', technique: 'stencil', brightness: 0.9 });
      d.head.push(new Mirrored({ mirror }));
      d.nodes.push(
        new Group([
          Transform.translate(0, 1.5, -2.2),
          mirror,
          new Shape(plane({ width: 5, height: 3 }), {
            name: 'back wall',
            attributes: [new Material({ diffuse: [0.1, 0.1, 0.1] })],
          }),
        ]),
      );
    },
  },
  {
    name: 'texture mirror',
    category: 'reflection',
    named: /PlanarMirror|mirror/,
    declare: (d) => {
      const mirror = new PlanarMirror({ name: 'side mirror', technique: 'texture', brightness: 0.9 });
      d.head.push(new Mirrored({ mirror }));
      d.nodes.push(
        new Group([
          Transform.translate(-2.2, 1.5, 0),
          Transform.rotate(Math.PI / 2, [0, 1, 0]),
          mirror,
          new Shape(plane({ width: 5, height: 3 }), {
            name: 'side wall',
            attributes: [new Material({ diffuse: [0.1, 0.1, 0.1] })],
          }),
        ]),
      );
    },
  },
  {
    name: 'environment mirror',
    category: 'reflection',
    named: /EnvironmentMirror|mirror/,
    declare: (d) => {
      const mirror = new EnvironmentMirror({ name: 'chrome', size: 64, brightness: 1 });
      d.head.push(new Mirrored({ mirror }));
      d.nodes.push(
        new Group([
          Transform.translate(1.3, 0.5, 1.1),
          mirror,
          new Shape(sphere({ radius: 0.5 }), {
            name: 'chrome ball',
            attributes: [new Material({ diffuse: [0.1, 0.1, 0.1] })],
          }),
        ]),
      );
    },
  },
  // Accumulated over the lens (§3.5), focused on the subject: the floor's near and far parts blur (Abb. 14's "Tiefenunschärfe (Akkum)").
  {
    name: 'DepthOfField',
    category: 'post-processing',
    named: /DepthOfField/,
    declare: (d) => {
      d.effects.push(new DepthOfField({ name: 'lens', aperture: 0.5, focusDistance: 6.2, samples: 8 }));
    },
  },
  {
    name: 'GreyscaleFilter',
    category: 'post-processing',
    named: /Greyscale/,
    declare: (d) => {
      d.effects.push(new GreyscaleFilter());
    },
  },
  {
    name: 'CSG',
    category: 'CSG',
    named: /CSG/,
    declare: (d) => {
      d.csg = true;
    },
  },
];

/**
 * Pairs that are one effect's techniques rather than two effects: the scene has one
 * transparency technique, and an Alternative's alpha replaces the material's.
 */
const alternativesOfOneEffect = (a: Effect, b: Effect) =>
  a.category === 'transparency' && b.category === 'transparency';

function sceneOf(chosen: readonly Effect[]): Scene {
  const d: Declaration = {
    subject: [],
    nodes: [],
    floor: [],
    head: [],
    alpha: 1,
    effects: [],
    transparency: 'sorted',
    csg: false,
  };
  for (const e of chosen) e.declare(d);
  const material = () =>
    new Material({
      name: 'paint',
      diffuse: [0.9, 0.45, 0.15],
      specular: [0.3, 0.3, 0.3],
      shininess: 24,
      alpha: d.alpha,
    });
  const ball = new Shape(sphere({ radius: 0.7, widthSegments: 32, heightSegments: 16 }), {
    name: 'subject',
    attributes: [material()],
  });
  const subject: SceneNode = d.csg
    ? new CSGSubtraction(
        new CSGPrimitive([ball], { name: 'subject solid' }),
        new CSGPrimitive([
          Transform.translate(0.45, 0.45, 0.45),
          new Shape(box({ size: 0.9 }), { name: 'carved', attributes: [material()] }),
        ]),
        { name: 'carved ball' },
      )
    : ball;
  return new Scene(
    [
      ...d.head,
      new AmbientLight({ intensity: 0.15 }),
      new DirectionalLight({ name: 'key', direction: [-0.3, -1, -0.6], intensity: 0.6 }),
      ...d.nodes,
      new Group([
        ...d.floor,
        Transform.rotate(-Math.PI / 2, [1, 0, 0]),
        new Shape(plane({ width: 10, height: 10 }), {
          name: 'floor',
          attributes: [new Material({ diffuse: [0.7, 0.7, 0.7] })],
        }),
      ]),
      new Group([Transform.translate(0, 0.9, 0), ...d.subject, subject]),
    ],
    { background: [0.15, 0.2, 0.3, 1], effects: d.effects, transparency: { technique: d.transparency } },
  );
}

type Outcome =
  | { kind: 'renders'; marks: string[] }
  | { kind: 'refused'; message: string }
  | { kind: 'ignored'; which: Effect; why: string }
  | { kind: 'wrong'; problem: string };

const renderer = new Renderer(device);
after(() => renderer.dispose());
const cache = new Map<string, { pixels: Uint8Array; explain: string }>();

function render(chosen: readonly Effect[]): { pixels: Uint8Array; explain: string } {
  const key = chosen.map((e) => e.name).join(' + ');
  let hit = cache.get(key);
  if (!hit) {
    renderer.render(sceneOf(chosen), camera);
    hit = { pixels: device.readPixels(), explain: renderer.explain() };
    cache.set(key, hit);
  }
  return hit;
}

function changed(a: Uint8Array, b: Uint8Array): number {
  let n = 0;
  for (let p = 0; p < size * size; p++) {
    if (
      Math.max(
        Math.abs(a[4 * p]! - b[4 * p]!),
        Math.abs(a[4 * p + 1]! - b[4 * p + 1]!),
        Math.abs(a[4 * p + 2]! - b[4 * p + 2]!),
      ) > 8
    )
      n++;
  }
  return n;
}

/** Where explain() may excuse an effect that makes no difference in a pair. */
const surfaces = ['PR surface', 'NPR surface'];
const excuses: readonly { mark: string; why: string; note: RegExp; applies: (a: Effect, b: Effect) => boolean }[] = [
  {
    mark: 's',
    why: 'one surface shading per shape: the inner one draws',
    note: /one surface shading per shape/,
    applies: (a, b) => surfaces.includes(a.category) && surfaces.includes(b.category),
  },
  {
    mark: 't',
    why: 'EdgeEnhancement draws no lines on transparent shapes',
    note: /draws no lines on \d+ transparent shape/,
    applies: (a, b) =>
      [a.name, b.name].includes('EdgeEnhancement') && [a.category, b.category].includes('transparency'),
  },
  {
    mark: 'n',
    why: 'NPR shading ignores shadows: the NPR shape takes none, its own shadow falls on the others',
    note: /NPR shading ignores shadows/,
    applies: (a, b) => [a.category, b.category].includes('NPR surface') && [a.category, b.category].includes('shadows'),
  },
];

const VISIBLE = 40;

function measure(a: Effect, b: Effect): Outcome | null {
  if (alternativesOfOneEffect(a, b)) return null;
  let both: { pixels: Uint8Array; explain: string };
  try {
    both = render([a, b]);
  } catch (error) {
    const message = (error as Error).message;
    if (!(a.named.test(message) && b.named.test(message)))
      return { kind: 'wrong', problem: `refused without naming both: ${message}` };
    // The renderer stays usable after a refusal.
    render([a]);
    return { kind: 'refused', message };
  }
  const onlyA = render([a]),
    onlyB = render([b]);
  const seenA = changed(both.pixels, onlyB.pixels),
    seenB = changed(both.pixels, onlyA.pixels);
  const said = excuses.filter((x) => x.applies(a, b) && x.note.test(both.explain));
  for (const [effect, seen] of [
    [a, seenA],
    [b, seenB],
  ] as const) {
    if (seen >= VISIBLE) continue;
    if (!said[0])
      return { kind: 'wrong', problem: `${effect.name} changes only ${seen} px and explain() does not say why` };
    return { kind: 'ignored', which: effect, why: said[0].why };
  }
  return { kind: 'renders', marks: said.map((x) => x.mark) };
}

function cell(o: Outcome | null): string {
  if (!o) return 'one of';
  if (o.kind === 'renders') return o.marks.length > 0 ? `+ (${o.marks.join(', ')})` : '+';
  if (o.kind === 'refused') return 'refused';
  if (o.kind === 'wrong') return 'WRONG';
  return `${o.which.name} ignored`;
}

const docPath = join(import.meta.dirname, '..', 'docs', 'combinations.md');
const BEGIN = '<!-- measured matrix: generated by test/combinations.test.ts -->';
const END = '<!-- end of measured matrix -->';

test('every pair of effects on one subject renders, or is refused or ignored with a message; docs/combinations.md shows the result', () => {
  const rows: string[] = [];
  const notes: string[] = [];
  const marks = new Set<string>();
  const failures: string[] = [];
  const header = `| | ${effects.map((e) => e.name).join(' | ')} |`;
  rows.push(header, `|---|${effects.map(() => '---').join('|')}|`);
  for (let i = 0; i < effects.length; i++) {
    const cells: string[] = [];
    for (let j = 0; j < effects.length; j++) {
      if (j < i) {
        cells.push('');
        continue;
      }
      if (j === i) {
        cells.push('·');
        continue;
      }
      const o = measure(effects[i]!, effects[j]!);
      cells.push(cell(o));
      if (!o) continue;
      if (o.kind === 'wrong') failures.push(`${effects[i]!.name} + ${effects[j]!.name}: ${o.problem}`);
      if (o.kind === 'refused') notes.push(`- ${effects[i]!.name} + ${effects[j]!.name}: refused — "${o.message}"`);
      if (o.kind === 'renders') for (const m of o.marks) marks.add(m);
      if (o.kind === 'ignored')
        notes.push(
          `- ${effects[i]!.name} + ${effects[j]!.name}: ${o.which.name} makes no difference — ${o.why} (said in \`explain()\`)`,
        );
    }
    rows.push(`| **${effects[i]!.name}** | ${cells.join(' | ')} |`);
  }
  notes.push(
    '- "one of": techniques of one effect on one subject (the scene has one transparency technique; an Alternative\'s alpha replaces the material\'s), not a combination of two effects',
  );
  for (const x of excuses)
    if (marks.has(x.mark)) notes.push(`- (${x.mark}) both effects show; ${x.why} (said in \`explain()\`)`);
  const measured = [BEGIN, '', ...rows, '', ...notes, '', END].join('\n');
  console.log(measured);
  assert.deepEqual(failures, [], 'pairs where an effect is lost silently or refused without naming both');
  const doc = readFileSync(docPath, 'utf8');
  const start = doc.indexOf(BEGIN),
    end = doc.indexOf(END);
  assert.ok(start >= 0 && end > start, `docs/combinations.md lacks the markers ${BEGIN} … ${END}`);
  const written = doc.slice(start, end + END.length);
  if (updatingGoldens()) writeFileSync(docPath, doc.slice(0, start) + measured + doc.slice(end + END.length));
  else
    assert.equal(
      written,
      measured,
      'docs/combinations.md does not show the measured matrix; rerun with UPDATE_GOLDEN=1 and review the diff',
    );
});
