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
import { EnvironmentMirror, Mirrored, PlanarMirror, type Mirror } from '../src/scene/mirror.js';
import type { SceneNode } from '../src/scene/node.js';
import { Scene } from '../src/scene/scene.js';
import { Shape } from '../src/scene/shape.js';
import { Transform } from '../src/scene/transform.js';
import { Renderer } from '../src/renderer.js';
import { decodePaletteIds, paletteColor } from './helpers/id-palette.js';
import { outputDir, writePng } from './helpers/image-compare.js';
import { compareLabels, formatLabelMismatch } from './reference/metrics.js';
import { mirrorImage, NOT_A_MIRROR } from './reference/mirror-image.js';
import { ReferenceRayTracer } from './reference/ray-tracer.js';
import type { Vec3 } from './reference/camera-rays.js';
import { join } from 'node:path';

const size = 256;
const device = createHeadlessDevice(size, size);
after(() => device.dispose());

/** The figures: id mismatch in the mirrors outside a 1-pixel band, stencil and texture mirrors. */
const MAX_MISMATCH = { stencil: 0.005, texture: 0.02 } as const;
const BACKGROUND = [0.02, 0.02, 0.02, 1] as const;

const decode = (pixels: Uint8Array, count: number): Int32Array => decodePaletteIds(pixels, count, BACKGROUND);

interface MirrorCase {
  readonly name: string;
  /** Shapes left out of every reflection (no Mirrored in effect for them). */
  readonly unmirrored?: readonly string[];
  readonly nodes: (mirrors: PlanarMirror[]) => SceneNode[];
  readonly mirrors: number;
  readonly camera: PerspectiveCamera;
}

function piece(mesh: Mesh, name: string, ...place: SceneNode[]): Group {
  return new Group([
    ...place,
    new Shape(mesh, { name, attributes: [new Material({ diffuse: [0, 0, 0], specular: [0, 0, 0] })] }),
  ]);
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
    name: 'one wall mirror',
    mirrors: 1,
    nodes: ([m]) => [
      new Mirrored({ mirror: m! }),
      ...pieces(),
      mirrorShape(m!, 'mirror', 6, 3, Transform.translate(0, 1.5, -2)),
    ],
    camera: new PerspectiveCamera({ fovY: 0.8, near: 0.1, far: 50, position: [3, 3, 6], target: [0, 1, 0] }),
  },
  {
    name: 'two mirrors facing each other at an angle',
    mirrors: 2,
    nodes: ([a, b]) => [
      new Mirrored({ mirror: a! }),
      new Mirrored({ mirror: b! }),
      ...pieces(),
      mirrorShape(a!, 'left mirror', 4, 3, Transform.translate(-3, 1.5, -0.5), Transform.rotate(0.9, [0, 1, 0])),
      mirrorShape(b!, 'right mirror', 4, 3, Transform.translate(3, 1.5, -0.5), Transform.rotate(-0.9, [0, 1, 0])),
    ],
    camera: new PerspectiveCamera({ fovY: 0.9, near: 0.1, far: 50, position: [0, 2.5, 7], target: [0, 1, 0] }),
  },
  {
    name: 'a mirror seen at a grazing angle',
    mirrors: 1,
    nodes: ([m]) => [
      new Mirrored({ mirror: m! }),
      ...pieces(),
      mirrorShape(m!, 'mirror', 8, 3, Transform.translate(-2.5, 1.5, 0), Transform.rotate(Math.PI / 2, [0, 1, 0])),
    ],
    camera: new PerspectiveCamera({
      fovY: 0.8,
      near: 0.1,
      far: 50,
      position: [-1.3, 1.6, 6.5],
      target: [-2.4, 1.2, -2],
    }),
  },
  {
    name: 'only Mirrored shapes appear: the ball and the ring are not',
    mirrors: 1,
    unmirrored: ['ball', 'ring'],
    nodes: ([m]) => {
      const [floor, boxPiece, ball, ring, post] = pieces();
      return [
        ball!,
        ring!,
        new Mirrored({ mirror: m! }),
        floor!,
        boxPiece!,
        post!,
        mirrorShape(m!, 'mirror', 6, 3, Transform.translate(0, 1.5, -2)),
      ];
    },
    camera: new PerspectiveCamera({ fovY: 0.8, near: 0.1, far: 50, position: [3, 3, 6], target: [0, 1, 0] }),
  },
  {
    name: 'a mirror partly behind other geometry, with shapes behind it',
    mirrors: 1,
    nodes: ([m]) => [
      new Mirrored({ mirror: m! }),
      ...pieces(),
      // Behind the mirror and Mirrored: the oblique near plane must keep it out of the reflection.
      piece(box({ size: 1.5 }), 'hidden box', Transform.translate(0.5, 1, -3.5)),
      mirrorShape(m!, 'mirror', 6, 3, Transform.translate(0, 1.5, -2)),
      piece(box({ width: 0.6, height: 4, depth: 0.3 }), 'pillar in front', Transform.translate(1.4, 2, 0.5)),
    ],
    camera: new PerspectiveCamera({ fovY: 0.8, near: 0.1, far: 50, position: [2, 2.5, 6], target: [0, 1.2, -1] }),
  },
];

describe('planar mirrors against the ray-traced reflection', () => {
  for (const technique of ['stencil', 'texture'] as const)
    for (const c of cases) {
      test(`${technique}: ${c.name}: mirror-region id mismatch ≤ ${MAX_MISMATCH[technique] * 100} % outside a 1-px band`, () => {
        const mirrors = Array.from({ length: c.mirrors }, () => new PlanarMirror({ brightness: 1, technique }));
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
        const mirrorInstances = new Set(
          tracer.triangles.instances.filter((i) => i.shape.name.endsWith('mirror')).map((i) => i.id),
        );
        const reference = mirrorImage(tracer, image, {
          isMirror: (i) => (mirrorInstances.has(i) ? 'planar' : false),
          visibleInMirror: (i, m) =>
            i !== m && !(c.unmirrored ?? []).includes(tracer.triangles.instances[i]!.shape.name),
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
        console.log(
          `${technique}: ${c.name}: ${formatLabelMismatch('mirror ids', m)}; ${region} mirror px, ${(mismatchInRegion * 100).toFixed(3)}% of them differ outside the band; the mirrors show ${seen.size} instances`,
        );
        const dir = join(outputDir, 'mirrors');
        writePng(join(dir, `${technique}-${c.name.replace(/[^a-z0-9]+/gi, '-')}.png`), {
          width: size,
          height: size,
          data: pixels,
        });
        if (hiddenBox !== undefined) {
          const leaked = actual.filter((id) => id === hiddenBox).length;
          console.log(`${c.name}: the box behind the mirror shows at ${leaked} mirror px`);
          assert.equal(leaked, 0, 'geometry behind the mirror leaked into the reflection');
        }
        for (const name of c.unmirrored ?? []) {
          const id = tracer.triangles.instances.find((i) => i.shape.name === name)!.id;
          assert.equal(actual.filter((v) => v === id).length, 0, `${name} is not Mirrored but shows in the mirror`);
        }
        assert.ok(
          region > 2000 && seen.size >= 3,
          `${c.name}: the mirrors cover ${region} px and show ${seen.size} instances; the case proves little`,
        );
        assert.match(renderer.explain(), technique === 'stencil' ? /StencilMirrorTechnique/ : /TextureMirrorTechnique/);
        assert.ok(
          mismatchInRegion <= MAX_MISMATCH[technique],
          `${c.name}: ${(mismatchInRegion * 100).toFixed(3)}% of mirror pixels differ`,
        );
        renderer.dispose();
      });
    }
});

/**
 * Environment mirrors, measured twice. Against the *cube-map model* — each reflected ray
 * traced from the reflector's centre, which is what a cube map rendered there holds —
 * the technique must agree up to the cube's resolution (≤ 1 %). Against the *exact*
 * reflection — the ray traced from the surface point — a point at distance D is
 * misplaced by up to r/D radians (r the reflector's radius): the parallax every cube
 * map has. That figure is printed and held at ≤ 10 % for this scene (r = 0.35, the
 * pieces 1–6 units away), so a regression shows, but it measures the method.
 */
const MAX_CUBE_MODEL_MISMATCH = 0.01;
const MAX_PARALLAX_MISMATCH = 0.1;

describe('environment mirrors against the ray-traced reflection', () => {
  test(`a chrome ball among the pieces: ≤ ${MAX_CUBE_MODEL_MISMATCH * 100} % off the cube-map model, ≤ ${MAX_PARALLAX_MISMATCH * 100} % off the exact reflection`, () => {
    const chrome = new EnvironmentMirror({ brightness: 1, size: 512 });
    const scene = new Scene(
      [
        new Mirrored({ mirror: chrome }),
        ...pieces(),
        new Group([
          Transform.translate(0.2, 1.6, 1.4),
          chrome,
          piece(sphere({ radius: 0.35, widthSegments: 64, heightSegments: 32 }), 'chrome mirror'),
        ]),
      ],
      { background: [...BACKGROUND] },
    );
    const camera = new PerspectiveCamera({
      fovY: 0.22,
      near: 0.1,
      far: 50,
      position: [0.9, 2.2, 4.6],
      target: [0.2, 1.6, 1.4],
    });
    const { region, exact, cubeModel, seen, explain } = compareMirrors(scene, camera, []);
    console.log(
      `chrome ball: ${region} mirror px; ${(cubeModel * 100).toFixed(3)}% differ from the cube-map model, ${(exact * 100).toFixed(3)}% from the exact reflection (parallax), outside the band; shows ${seen} instances`,
    );
    assert.match(explain, /EnvironmentMirrorTechnique/);
    assert.ok(
      region > 5000 && seen >= 3,
      `the ball covers ${region} px and shows ${seen} instances; the case proves little`,
    );
    assert.ok(
      cubeModel <= MAX_CUBE_MODEL_MISMATCH,
      `${(cubeModel * 100).toFixed(3)}% of the ball's pixels differ from the cube-map model`,
    );
    assert.ok(
      exact <= MAX_PARALLAX_MISMATCH,
      `${(exact * 100).toFixed(3)}% of the ball's pixels differ from the exact reflection`,
    );
  });

  test('a walkthrough renders the cube once; changing the scene renders it again', () => {
    const chrome = new EnvironmentMirror({ size: 64 });
    const ballPlace = Transform.translate(1.5, 1.2, 1);
    const scene = new Scene([
      new Mirrored({ mirror: chrome }),
      piece(box(), 'box', ballPlace),
      new Group([chrome, piece(sphere({ radius: 0.5 }), 'chrome mirror')]),
    ]);
    const renderer = new Renderer(device);
    const cubes = (renderer as unknown as { resources: { environmentMaps: { renders: number } } }).resources
      .environmentMaps;
    const walk = new PerspectiveCamera({ position: [3, 2, 5], target: [0, 0, 0] });
    for (let i = 0; i < 6; i++) {
      walk.position = [3 * Math.cos(i * 0.4), 2, 5 * Math.sin(i * 0.4) + 2];
      walk.lookAt([0, 0, 0]);
      renderer.render(scene, walk);
    }
    const walked = cubes.renders;
    ballPlace.matrix = Transform.translate(1.2, 1.2, 1).matrix;
    renderer.render(scene, walk);
    console.log(
      `environment cube renders: ${walked} over a 6-frame walkthrough, ${cubes.renders - walked} after moving the box`,
    );
    assert.equal(walked, 1);
    assert.equal(cubes.renders - walked, 1);
    assert.match(renderer.explain(), /environment-map:Shape "chrome mirror"#1:\+x/);
    renderer.dispose();
  });
});

/** Renders `scene`, colours decoded to instance ids, and compares every mirror pixel with the reference. */
function compareMirrors(scene: Scene, camera: PerspectiveCamera, unmirrored: readonly string[]) {
  const tracer = new ReferenceRayTracer(scene);
  for (const instance of tracer.triangles.instances) {
    const material = instance.shape.attributes.find((a): a is Material => a instanceof Material)!;
    material.emissive = paletteColor(instance.id).map((v) => v / 255) as [number, number, number];
  }
  const renderer = new Renderer(device);
  renderer.render(scene, camera);
  const glIds = decode(device.readPixels(), tracer.instanceCount);
  const image = tracer.render(camera, size, size);
  const kinds = new Map<number, 'planar' | 'environment'>();
  for (const i of tracer.triangles.instances) {
    if (!i.shape.name.endsWith('mirror')) continue;
    kinds.set(i.id, scene.children.some((n) => isEnvironmentGroup(n, i.shape)) ? 'environment' : 'planar');
  }
  const reference = mirrorImage(tracer, image, {
    isMirror: (i) => kinds.get(i) ?? false,
    visibleInMirror: (i, m) => i !== m && !unmirrored.includes(tracer.triangles.instances[i]!.shape.name),
  });
  // The cube-map model: the same reflected rays, traced from the reflector's centre.
  const cubeModel = Int32Array.from(reference);
  image.hits.forEach((hit, p) => {
    if (!hit || kinds.get(hit.instance) !== 'environment') return;
    const instance = tracer.triangles.instances[hit.instance]!;
    const b = instance.shape.geometry.bounds;
    const w = instance.worldMatrix;
    const local = [(b.min[0] + b.max[0]) / 2, (b.min[1] + b.max[1]) / 2, (b.min[2] + b.max[2]) / 2];
    const centre: Vec3 = [0, 1, 2].map(
      (r) => w[r]! * local[0]! + w[4 + r]! * local[1]! + w[8 + r]! * local[2]! + w[12 + r]!,
    ) as Vec3;
    const d = image.rays.pixel(p % size, Math.floor(p / size)).direction;
    const n = hit.normal;
    const k = 2 * (d[0] * n[0] + d[1] * n[1] + d[2] * n[2]);
    const seen = tracer.traceFirst(centre, [d[0] - k * n[0], d[1] - k * n[1], d[2] - k * n[2]], {
      accept: (i) => i !== hit.instance && !unmirrored.includes(tracer.triangles.instances[i]!.shape.name),
    });
    cubeModel[p] = seen ? seen.instance : -1;
  });
  tracer.dispose();
  const actual = Int32Array.from(glIds, (id, p) => (reference[p] !== NOT_A_MIRROR ? id : NOT_A_MIRROR));
  const paint = (ids: Int32Array) => {
    const data = new Uint8Array(size * size * 4);
    ids.forEach((id, p) => {
      const c = id >= 0 ? paletteColor(id) : id === NOT_A_MIRROR ? [0, 0, 0] : [255, 255, 255];
      data.set([c[0]!, c[1]!, c[2]!, 255], 4 * p);
    });
    return { width: size, height: size, data };
  };
  writePng(join(outputDir, 'mirrors', 'environment-gl.png'), paint(actual));
  writePng(join(outputDir, 'mirrors', 'environment-reference.png'), paint(reference));
  const region = reference.filter((v) => v !== NOT_A_MIRROR).length;
  const exact = compareLabels(actual, reference, size, size, 1);
  const model = compareLabels(actual, cubeModel, size, size, 1);
  const explain = renderer.explain();
  renderer.dispose();
  return {
    region,
    exact: exact.outside.mismatched / Math.max(1, region),
    cubeModel: model.outside.mismatched / Math.max(1, region),
    seen: new Set(reference.filter((v) => v >= 0)).size,
    explain,
  };
}

/** Whether `node` is a group that puts `shape` under an EnvironmentMirror. */
function isEnvironmentGroup(node: SceneNode, shape: Shape): boolean {
  if (!(node instanceof Group)) return false;
  const mirror = node.children.find((c): c is Mirror => c instanceof EnvironmentMirror);
  return mirror !== undefined && node.children.some((c) => c instanceof Group && c.children.includes(shape));
}
