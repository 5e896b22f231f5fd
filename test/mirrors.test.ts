/**
 * Planar mirrors against the ray-traced one-bounce reflection (DESIGN §5, §3.4.1):
 * every shape is flat-coloured by its instance id (emissive only, no lights) and the
 * mirrors reflect fully (brightness 1), so each pixel of a mirror shows the colour of
 * the instance its reflection sees. That id image is compared with the reference's
 * outside a 1-pixel band at id changes; the mismatch is printed and must stay at or
 * below 0.5 % (the figure for stencil mirrors).
 */
import assert from 'node:assert/strict';
import { after, describe, test } from 'node:test';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { box, cylinder, plane, sphere, torus } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import { Material } from '../src/scene/material.js';
import type { Mesh } from '../src/scene/mesh.js';
import { Mirrored, PlanarMirror } from '../src/scene/mirror.js';
import type { SceneNode } from '../src/scene/node.js';
import { Scene } from '../src/scene/scene.js';
import { Shape } from '../src/scene/shape.js';
import { Transform } from '../src/scene/transform.js';
import { Renderer } from '../src/techniques/renderer.js';
import { outputDir, writePng } from './helpers/image-compare.js';
import { compareLabels, formatLabelMismatch } from './reference/metrics.js';
import { mirrorImage, NOT_A_MIRROR } from './reference/mirror-image.js';
import { ReferenceRayTracer } from './reference/ray-tracer.js';
import { join } from 'node:path';

const size = 256;
const device = createHeadlessDevice(size, size);
after(() => device.dispose());

/** The figure for stencil mirrors: id mismatch in the mirrors outside a 1-pixel band. */
const MAX_MISMATCH = 0.005;
const BACKGROUND = [0.02, 0.02, 0.02, 1] as const;

/** Distinct sRGB byte colours, far apart so that 8-bit rounding cannot confuse them. */
function paletteColor(id: number): [number, number, number] {
  return [40 + 70 * (id % 3), 40 + 70 * (Math.floor(id / 3) % 3), 40 + 70 * (Math.floor(id / 9) % 3)];
}

function decode(pixels: Uint8Array, count: number): Int32Array {
  const ids = new Int32Array(size * size);
  const palette = Array.from({ length: count }, (_, i) => paletteColor(i));
  for (let p = 0; p < ids.length; p++) {
    const r = pixels[4 * p]!, g = pixels[4 * p + 1]!, b = pixels[4 * p + 2]!;
    let best = -1, bestDistance = Math.hypot(r - BACKGROUND[0] * 255, g - BACKGROUND[1] * 255, b - BACKGROUND[2] * 255);
    palette.forEach((c, i) => {
      const d = Math.hypot(r - c[0], g - c[1], b - c[2]);
      if (d < bestDistance) { bestDistance = d; best = i; }
    });
    ids[p] = best;
  }
  return ids;
}

interface MirrorCase {
  readonly name: string;
  /** Shapes left out of every reflection (no Mirrored in effect for them). */
  readonly unmirrored?: readonly string[];
  readonly nodes: (mirrors: PlanarMirror[]) => SceneNode[];
  readonly mirrors: number;
  readonly camera: PerspectiveCamera;
}

function piece(mesh: Mesh, name: string, ...place: SceneNode[]): Group {
  return new Group([...place, new Shape(mesh, { name, attributes: [new Material({ diffuse: [0, 0, 0], specular: [0, 0, 0] })] })]);
}

function pieces(): SceneNode[] {
  return [
    piece(plane({ width: 12, height: 12 }), 'floor', Transform.rotate(-Math.PI / 2, [1, 0, 0])),
    piece(box(), 'box', Transform.translate(0, 0.5, 0)),
    piece(sphere({ radius: 0.5 }), 'ball', Transform.translate(1.5, 1.2, 1)),
    piece(torus({ radius: 0.5, tube: 0.18 }), 'ring', Transform.translate(-1.6, 0.7, 0.8)),
    piece(cylinder({ radius: 0.2, height: 2 }), 'post', Transform.translate(-0.6, 1, 2)),
  ];
}

function mirrorShape(mirror: PlanarMirror, name: string, width: number, height: number, ...place: SceneNode[]): Group {
  return new Group([...place, mirror, piece(plane({ width, height }), name)]);
}

const cases: MirrorCase[] = [
  {
    name: 'one wall mirror', mirrors: 1,
    nodes: ([m]) => [new Mirrored({ mirror: m! }), ...pieces(), mirrorShape(m!, 'mirror', 6, 3, Transform.translate(0, 1.5, -2))],
    camera: new PerspectiveCamera({ fovY: 0.8, near: 0.1, far: 50, position: [3, 3, 6], target: [0, 1, 0] }),
  },
  {
    name: 'two mirrors facing each other at an angle', mirrors: 2,
    nodes: ([a, b]) => [
      new Mirrored({ mirror: a! }), new Mirrored({ mirror: b! }), ...pieces(),
      mirrorShape(a!, 'left mirror', 4, 3, Transform.translate(-3, 1.5, -0.5), Transform.rotate(0.9, [0, 1, 0])),
      mirrorShape(b!, 'right mirror', 4, 3, Transform.translate(3, 1.5, -0.5), Transform.rotate(-0.9, [0, 1, 0])),
    ],
    camera: new PerspectiveCamera({ fovY: 0.9, near: 0.1, far: 50, position: [0, 2.5, 7], target: [0, 1, 0] }),
  },
  {
    name: 'a mirror seen at a grazing angle', mirrors: 1,
    nodes: ([m]) => [new Mirrored({ mirror: m! }), ...pieces(), mirrorShape(m!, 'mirror', 8, 3, Transform.translate(-2.5, 1.5, 0), Transform.rotate(Math.PI / 2, [0, 1, 0]))],
    camera: new PerspectiveCamera({ fovY: 0.8, near: 0.1, far: 50, position: [-1.3, 1.6, 6.5], target: [-2.4, 1.2, -2] }),
  },
  {
    name: 'only Mirrored shapes appear: the ball and the ring are not', mirrors: 1, unmirrored: ['ball', 'ring'],
    nodes: ([m]) => {
      const [floor, boxPiece, ball, ring, post] = pieces();
      return [ball!, ring!, new Mirrored({ mirror: m! }), floor!, boxPiece!, post!, mirrorShape(m!, 'mirror', 6, 3, Transform.translate(0, 1.5, -2))];
    },
    camera: new PerspectiveCamera({ fovY: 0.8, near: 0.1, far: 50, position: [3, 3, 6], target: [0, 1, 0] }),
  },
  {
    name: 'a mirror partly behind other geometry, with shapes behind it', mirrors: 1,
    nodes: ([m]) => [
      new Mirrored({ mirror: m! }), ...pieces(),
      // Behind the mirror and Mirrored: the oblique near plane must keep it out of the reflection.
      piece(box({ size: 1.5 }), 'hidden box', Transform.translate(0.5, 1, -3.5)),
      mirrorShape(m!, 'mirror', 6, 3, Transform.translate(0, 1.5, -2)),
      piece(box({ width: 0.6, height: 4, depth: 0.3 }), 'pillar in front', Transform.translate(1.4, 2, 0.5)),
    ],
    camera: new PerspectiveCamera({ fovY: 0.8, near: 0.1, far: 50, position: [2, 2.5, 6], target: [0, 1.2, -1] }),
  },
];

describe('stencil mirrors against the ray-traced reflection', () => {
  for (const c of cases) {
    test(`${c.name}: mirror-region id mismatch ≤ ${MAX_MISMATCH * 100} % outside a 1-px band`, () => {
      const mirrors = Array.from({ length: c.mirrors }, () => new PlanarMirror({ brightness: 1 }));
      const scene = new Scene(c.nodes(mirrors), { background: [...BACKGROUND] });
      const tracer = new ReferenceRayTracer(scene);
      const count = tracer.instanceCount;
      for (const instance of tracer.triangles.instances) {
        const material = instance.shape.attributes.find((a): a is Material => a instanceof Material)!;
        const [r, g, b] = paletteColor(instance.id).map((v) => v / 255);
        // Material colours are sRGB: the frame shades in linear light and encodes back to these bytes.
        material.emissive = [r!, g!, b!];
      }
      const renderer = new Renderer(device);
      renderer.render(scene, c.camera);
      // GL row order (bottom row first), as the reference images are.
      const pixels = device.readPixels();
      const glIds = decode(pixels, count);
      const image = tracer.render(c.camera, size, size);
      // Mirror shapes are the ones named "… mirror".
      const mirrorInstances = new Set(tracer.triangles.instances.filter((i) => i.shape.name.endsWith('mirror')).map((i) => i.id));
      const reference = mirrorImage(tracer, image, {
        isMirror: (i) => (mirrorInstances.has(i) ? 'planar' : false),
        visibleInMirror: (i, m) => i !== m && !(c.unmirrored ?? []).includes(tracer.triangles.instances[i]!.shape.name),
      });
      const hiddenBox = tracer.triangles.instances.find((i) => i.shape.name === 'hidden box')?.id;
      tracer.dispose();
      // Compared: pixels where the reference sees a mirror; elsewhere both are marked alike.
      const inMirror = (p: number) => reference[p] !== NOT_A_MIRROR;
      const actual = Int32Array.from(glIds, (id, p) => (inMirror(p) ? id : NOT_A_MIRROR));
      const region = reference.filter((v) => v !== NOT_A_MIRROR).length;
      const m = compareLabels(actual, reference, size, size, 1);
      const mismatchInRegion = m.outside.mismatched / Math.max(1, region);
      const seen = new Set(reference.filter((v) => v >= 0));
      console.log(`${c.name}: ${formatLabelMismatch('mirror ids', m)}; ${region} mirror px, ${(mismatchInRegion * 100).toFixed(3)}% of them differ outside the band; the mirrors show ${seen.size} instances`);
      const dir = join(outputDir, 'mirrors');
      writePng(join(dir, `${c.name.replace(/[^a-z0-9]+/gi, '-')}.png`), { width: size, height: size, data: pixels });
      if (hiddenBox !== undefined) {
        const leaked = actual.filter((id) => id === hiddenBox).length;
        console.log(`${c.name}: the box behind the mirror shows at ${leaked} mirror px`);
        assert.equal(leaked, 0, 'geometry behind the mirror leaked into the reflection');
      }
      for (const name of c.unmirrored ?? []) {
        const id = tracer.triangles.instances.find((i) => i.shape.name === name)!.id;
        assert.equal(actual.filter((v) => v === id).length, 0, `${name} is not Mirrored but shows in the mirror`);
      }
      assert.ok(region > 2000 && seen.size >= 3, `${c.name}: the mirrors cover ${region} px and show ${seen.size} instances; the case proves little`);
      assert.match(renderer.explain(), /StencilMirrorTechnique/);
      assert.ok(mismatchInRegion <= MAX_MISMATCH, `${c.name}: ${(mismatchInRegion * 100).toFixed(3)}% of mirror pixels differ`);
      renderer.dispose();
    });
  }
});
