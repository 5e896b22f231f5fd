/**
 * Picking line segments and points. Screen queries are checked against what the GPU
 * drew: each segment and the points have colours of their own, so every pixel of the
 * rendered image says which element (or the wall, or nothing) a pick at its centre
 * must find. Ray queries are checked against a dense sampling of each segment.
 */
import assert from 'node:assert/strict';
import { after, describe, test } from 'node:test';
import { join } from 'node:path';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { Renderer } from '../src/renderer.js';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { linearToSrgb } from '../src/scene/color.js';
import { plane } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import { DirectionalLight } from '../src/scene/light.js';
import { Material } from '../src/scene/material.js';
import { Mesh } from '../src/scene/mesh.js';
import { Scene } from '../src/scene/scene.js';
import { Shape } from '../src/scene/shape.js';
import { Transform } from '../src/scene/transform.js';
import { PickQueryError, Picker, type PickResult } from '../src/techniques/picking/picking.js';
import { outputDir, writePng } from './helpers/image-compare.js';

const size = 96;
const device = createHeadlessDevice(size, size);
after(() => device.dispose());

type V3 = readonly [number, number, number];

/** Segments, each with a colour of its own; the fourth crosses the near plane. */
const segments: readonly (readonly [V3, V3])[] = [
  [
    [-1.5, 1.2, 0],
    [1.5, 1.0, -1],
  ],
  [
    [-1.4, -1.2, 1],
    [-0.6, 0.6, -2],
  ],
  [
    [0.3, -1.3, 0.6],
    [1.3, 0.2, -0.6],
  ],
  [
    [-0.05, -0.2, 3],
    [0.05, 0.2, 4.5],
  ],
];
const segmentColours: readonly V3[] = [
  [1, 0, 0],
  [0, 1, 0],
  [0, 0, 1],
  [1, 1, 0],
];
/** Points of 5 px: one in front of the wall, one behind it, two in the open. */
const points: readonly V3[] = [
  [0.25, 0.1, 0.8],
  [0.35, -0.1, -0.5],
  [-1.1, 0.2, 0],
  [0.9, -0.9, 1.2],
];
const pointColour: V3 = [1, 0, 1];
const wallColour: V3 = [0.3, 0.3, 0.3];

const camera = new PerspectiveCamera({ fovY: 0.9, near: 0.1, far: 50, position: [0, 0, 4], target: [0, 0, 0] });
const lines = new Shape(
  new Mesh({
    positions: segments.flatMap(([a, b]) => [...a, ...b]),
    colors: segmentColours.flatMap((c) => [...c, 1, ...c, 1]),
    primitive: 'lines',
    name: 'wires',
  }),
  { material: new Material({ diffuse: [1, 1, 1] }) },
);
const dots = new Shape(new Mesh({ positions: points.flat(), primitive: 'points', pointSize: 5, name: 'dots' }), {
  material: new Material({ diffuse: pointColour }),
});
const wall = new Shape(plane({ width: 1.3, height: 1, name: 'wall' }), {
  material: new Material({ diffuse: wallColour }),
});
const scene = new Scene([
  new DirectionalLight({ direction: [0, 0, -1], intensity: 1 }),
  new Group([Transform.translate(0.15, 0, 0.2), wall]),
  lines,
  dots,
]);

const bytes = (linear: V3) => linear.map((c) => Math.round(255 * linearToSrgb(c)));

/** What each pixel shows (bottom row first): 'segment k', 'point', 'wall' or 'none'. */
function drawnImage(): string[] {
  const renderer = new Renderer(device);
  try {
    renderer.render(scene, camera);
    const pixels = device.readPixels();
    writePng(join(outputDir, 'picking-lines.png'), { width: size, height: size, data: pixels });
    const palette = [
      ...segmentColours.map((c, k) => [`segment ${k}`, bytes(c)] as const),
      ['point', bytes(pointColour)] as const,
    ];
    const shown: string[] = [];
    for (let i = 0; i < size * size; i++) {
      const rgb = [pixels[4 * i]!, pixels[4 * i + 1]!, pixels[4 * i + 2]!];
      const match = palette.find(([, c]) => c.every((v, k) => Math.abs(v - rgb[k]!) <= 2));
      if (match) shown.push(match[0]);
      else if (rgb.every((v) => v === 0)) shown.push('none');
      else if (Math.max(...rgb) - Math.min(...rgb) <= 2) shown.push('wall');
      else shown.push(`unknown ${rgb.join(',')}`);
    }
    return shown;
  } finally {
    renderer.dispose();
  }
}

function label(hit: PickResult | null): string {
  if (!hit) return 'none';
  if (hit.shape === wall) return 'wall';
  if (hit.shape === dots) return 'point';
  if (hit.shape === lines) return `segment ${hit.index}`;
  return 'other';
}

/** Pick at the centre of pixel (x, y) (y counted from the bottom row, as GL does). */
function pickPixel(picker: Picker, x: number, y: number, options: { pixelThreshold?: number; pixelRatio?: number }) {
  return picker.pick(
    scene,
    { screen: [x + 0.5, size - y - 0.5], camera, width: size, height: size, pixelRatio: options.pixelRatio },
    { pixelThreshold: options.pixelThreshold },
  );
}

describe('picking lines and points', () => {
  const shown = drawnImage();
  const near = (x: number, y: number, what: string, reach: number) => {
    for (let dy = -reach; dy <= reach; dy++)
      for (let dx = -reach; dx <= reach; dx++) {
        const i = x + dx,
          j = y + dy;
        if (i >= 0 && j >= 0 && i < size && j < size && shown[j * size + i] === what) return true;
      }
    return false;
  };

  test('the scene draws every segment, the points and the wall, in known colours only', () => {
    const counts = new Map<string, number>();
    for (const s of shown) counts.set(s, (counts.get(s) ?? 0) + 1);
    console.log(`drawn: ${[...counts].map(([k, n]) => `${k} ${n}`).join(', ')}`);
    assert.deepEqual(
      [...counts.keys()].filter((k) => k.startsWith('unknown')),
      [],
    );
    for (const k of ['segment 0', 'segment 1', 'segment 2', 'segment 3', 'point', 'wall', 'none'])
      assert.ok((counts.get(k) ?? 0) > 0, `${k} is drawn`);
  });

  test('a pick at a pixel a segment drew finds that segment; elsewhere it finds only what is drawn within the threshold', () => {
    const picker = new Picker();
    let drawnMissed = 0,
      stray = 0,
      ambiguous = 0,
      segmentPixels = 0;
    const errors: string[] = [];
    for (let y = 0; y < size; y++)
      for (let x = 0; x < size; x++) {
        const what = shown[y * size + x]!;
        const got = label(pickPixel(picker, x, y, { pixelThreshold: 1 }));
        // Where another element is drawn within 2 px, the nearer of the two is hit, which the image cannot tell.
        if (what.startsWith('segment') && got !== what && got !== 'none' && got !== 'wall' && near(x, y, got, 2)) {
          ambiguous++;
          continue;
        }
        if (what.startsWith('segment')) {
          segmentPixels++;
          if (got !== what) {
            drawnMissed++;
            if (errors.length < 5) errors.push(`(${x}, ${y}) shows ${what}, pick finds ${got}`);
          }
        } else if (got !== what && !(got !== 'none' && got !== 'wall' && near(x, y, got, 2))) {
          stray++;
          if (errors.length < 5) errors.push(`(${x}, ${y}) shows ${what}, pick finds ${got}`);
        }
      }
    console.log(
      `segments: ${drawnMissed} of ${segmentPixels} drawn px not picked as their segment (${ambiguous} more px have another element drawn within 2 px and pick it); ${stray} px pick what is not drawn within 2 px ${errors.join('; ')}`,
    );
    assert.ok(ambiguous <= 4, `${ambiguous} ambiguous px`);
    assert.equal(drawnMissed, 0);
    assert.equal(stray, 0);
  });

  test('with pixelThreshold 0 a point is picked exactly on the pixels its drawn square covers, and not behind the wall', () => {
    const picker = new Picker();
    let differ = 0,
      pointPixels = 0;
    for (let y = 0; y < size; y++)
      for (let x = 0; x < size; x++) {
        const drawn = shown[y * size + x] === 'point';
        if (drawn) pointPixels++;
        const picked = label(pickPixel(picker, x, y, { pixelThreshold: 0 })) === 'point';
        if (drawn !== picked) differ++;
      }
    console.log(`points: ${differ} px differ between drawn and picked (${pointPixels} px drawn)`);
    // Three points are in view in front of everything: 3 squares of 5 × 5; the fourth is behind the wall.
    assert.equal(pointPixels, 75);
    assert.equal(differ, 0);
  });

  test('pixelRatio turns a point size in drawing-buffer pixels into query pixels', () => {
    const picker = new Picker();
    let picked = 0;
    for (let y = 0; y < size; y++)
      for (let x = 0; x < size; x++)
        if (label(pickPixel(picker, x, y, { pixelThreshold: 0, pixelRatio: 5 })) === 'point') picked++;
    console.log(`pixelRatio 5: ${picked} px pick a 5-px point`);
    assert.equal(picked, 3);
  });

  test('ray queries hit a segment or point within worldThreshold, as a dense sampling of each finds', () => {
    const picker = new Picker();
    let state = 11;
    const next = () => {
      state = (state * 1103515245 + 12345) % 2147483648;
      return state / 2147483648;
    };
    const threshold = 0.05;
    let hits = 0,
      checked = 0;
    for (let n = 0; n < 300; n++) {
      // Aim at a point near a random segment or point, from a random origin.
      const target: V3 =
        n % 3 === 0
          ? points[Math.floor(next() * points.length)]!
          : (() => {
              const [a, b] = segments[Math.floor(next() * 3)]!;
              const s = next();
              return [a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1]), a[2] + s * (b[2] - a[2])];
            })();
      const aim: V3 = [target[0] + (next() - 0.5) * 0.12, target[1] + (next() - 0.5) * 0.12, target[2]];
      const origin: V3 = [(next() - 0.5) * 6, (next() - 0.5) * 6, 6 + next() * 4];
      const d = aim.map((v, k) => v - origin[k]!);
      const length = Math.hypot(...d);
      const direction = d.map((v) => v / length) as unknown as V3;
      // Reference: each element's closest approach (its sample nearest the ray); the nearest along the ray of those within the threshold.
      const approaches: { what: string; gap: number; t: number }[] = [];
      const approach = (what: string, samples: readonly V3[]) => {
        let closest = { what, gap: Infinity, t: 0 };
        for (const p of samples) {
          const w = p.map((v, k) => v - origin[k]!);
          const t = Math.max(0, w[0]! * direction[0] + w[1]! * direction[1] + w[2]! * direction[2]);
          const gap = Math.hypot(...w.map((v, k) => v - t * direction[k]!));
          if (gap < closest.gap) closest = { what, gap, t };
        }
        approaches.push(closest);
      };
      segments.forEach(([a, b], k) => {
        const samples = Array.from({ length: 4001 }, (_, i): V3 => {
          const s = i / 4000;
          return [a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1]), a[2] + s * (b[2] - a[2])];
        });
        approach(`segment ${k}`, samples);
      });
      for (const p of points) approach('point', [p]);
      const within = approaches.filter((a) => a.gap <= threshold).sort((a, b) => a.t - b.t);
      const want = within[0] ?? null;
      const ambiguous =
        approaches.some((a) => Math.abs(a.gap - threshold) < 2e-3) ||
        (within.length > 1 && within[1]!.t - within[0]!.t < 0.02);
      const hit = picker.pick(scene, { origin, direction }, { worldThreshold: threshold, filter: (s) => s !== wall });
      if (ambiguous) continue;
      checked++;
      assert.equal(label(hit), want?.what ?? 'none', `ray ${n} from [${origin.join(', ')}]`);
      if (hit && want) {
        hits++;
        // The sampling step along the longest segment (3.2 / 4000) bounds how far its closest sample lies.
        assert.ok(Math.abs(hit.distance - want.t) < 0.01, `ray ${n}: distance ${hit.distance} against ${want.t}`);
        assert.equal(hit.triangle, -1);
        assert.equal(hit.primitive, hit.shape === dots ? 'points' : 'lines');
      }
    }
    console.log(`ray queries: ${checked} rays checked, ${hits} hits, all as the sampling finds`);
    assert.ok(hits > 50 && checked - hits > 50, `${hits} hits of ${checked}`);
  });

  test('a line flattened by a singular transform is still picked where it is drawn', () => {
    const wire = new Shape(
      new Mesh({ positions: [-1, -0.5, 0.3, 1, 0.5, -0.4], primitive: 'lines', name: 'flat wire' }),
      {
        material: new Material({ diffuse: [1, 1, 1] }),
      },
    );
    const flattened = new Scene([new Group([Transform.scale(1, 1, 0), wire])]);
    // The segment's midpoint, flattened to z = 0, lies on the camera's axis: the centre of the view.
    const hit = new Picker().pick(flattened, { screen: [size / 2, size / 2], camera, width: size, height: size });
    assert.equal(hit?.shape, wire, 'the flattened wire is hit at the centre pixel');
    assert.ok(Math.abs(hit!.point[2]) < 1e-12, `hit on the flattened plane, z = ${hit!.point[2]}`);
  });

  test('a ray query without worldThreshold hits no line or point', () => {
    const picker = new Picker();
    const hit = picker.pick(scene, { origin: [0.1, 0.1, 5], direction: [0, 0, -1] }, { filter: (s) => s !== wall });
    assert.equal(hit, null);
  });

  test('bad thresholds and pixel ratios are refused by name', () => {
    const picker = new Picker();
    const query = { screen: [10, 10] as [number, number], camera, width: size, height: size };
    assert.throws(() => picker.pick(scene, query, { pixelThreshold: -1 }), PickQueryError);
    assert.throws(() => picker.pick(scene, query, { pixelThreshold: Number.NaN }), /pixelThreshold/);
    assert.throws(() => picker.pick(scene, { ...query, pixelRatio: 0 }), /pixelRatio/);
    assert.throws(
      () => picker.pick(scene, { origin: [0, 0, 5], direction: [0, 0, -1] }, { worldThreshold: -0.1 }),
      /worldThreshold/,
    );
  });
});
