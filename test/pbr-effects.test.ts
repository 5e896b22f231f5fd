/**
 * PBR shading combined with the other photorealistic effects, each compared with a
 * reference: shadows (map merged into the shading, map in a light pass of its own,
 * volume) with the CPU BRDF times the ray-traced shadow mask; stencil and texture
 * mirrors with the reflected camera's view of the scene without the mirror; sorted and
 * peeled glass with the composite of the opaque images with and without the glass;
 * a CSG solid with the BRDF at the ray-traced CSG surface.
 */
import assert from 'node:assert/strict';
import { mkdirSync } from 'node:fs';
import { join } from 'node:path';
import { after, describe, test } from 'node:test';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { linearToSrgb, srgbToLinear } from '../src/scene/color.js';
import { CSGPrimitive, CSGSubtraction } from '../src/scene/csg.js';
import { box, plane, sphere } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import { AmbientLight, DirectionalLight } from '../src/scene/light.js';
import { Mirrored, PlanarMirror } from '../src/scene/mirror.js';
import type { SceneNode } from '../src/scene/node.js';
import { PBRShading } from '../src/scene/pbr-shading.js';
import { Scene } from '../src/scene/scene.js';
import type { ShadowTechniqueName } from '../src/scene/shadow-settings.js';
import { ShadowCasting, Shadowed } from '../src/scene/shadow.js';
import { Shape } from '../src/scene/shape.js';
import { Transform } from '../src/scene/transform.js';
import { Renderer } from '../src/renderer.js';
import { outputDir, writePng } from './helpers/image-compare.js';
import { pbrDirect, srgbByte } from './helpers/pbr-reference.js';
import { differing, mirroredLeftToRight, regionOf } from './helpers/reflection-reference.js';
import { CameraRays, type Vec3 } from './reference/camera-rays.js';
import { csgRayEntry, type CsgExpression } from './reference/csg-visibility.js';
import { ReferenceRayTracer } from './reference/ray-tracer.js';
import { shadowMask } from './reference/shadow-mask.js';

const size = 160;
const device = createHeadlessDevice(size, size);
after(() => device.dispose());
const dir = join(outputDir, 'pbr-effects');
mkdirSync(dir, { recursive: true });
const background = [0.05, 0.05, 0.08, 1] as const;
const sunDirection: Vec3 = [0.8, -0.7, -0.6];
const camera = new PerspectiveCamera({ fovY: 0.8, near: 0.1, far: 50, position: [2, 1.8, 6], target: [0, 1, -1] });
/** The camera reflected about the mirror plane z = −2. */
const reflectedCamera = new PerspectiveCamera({
  fovY: 0.8,
  near: 0.1,
  far: 50,
  position: [2, 1.8, -10],
  target: [0, 1, -3],
});
const floorColor = [0.75, 0.7, 0.6] as const;
const floorSurface = { metallic: 0, roughness: 0.35 };

function render(s: Scene, view: PerspectiveCamera, options: { mergeShadowLookups?: boolean } = {}): Uint8Array {
  const renderer = new Renderer(device, options);
  renderer.render(s, view);
  const pixels = Uint8Array.from(device.readPixels());
  renderer.dispose();
  return pixels;
}

/** A PBR box (brass) on a PBR floor under a sun, optionally with shadows, a mirror wall and a glass pane. */
function scene(options: {
  shadow?: ShadowTechniqueName;
  ambient?: number;
  mirror?: PlanarMirror;
  glass?: number;
  transparency?: 'sorted' | 'depth-peeling';
}): Scene {
  const sun = new DirectionalLight({
    name: 'sun',
    direction: [...sunDirection],
    ...(options.shadow ? { shadow: { technique: options.shadow } } : {}),
  });
  const nodes: SceneNode[] = [
    ...(options.mirror ? [new Mirrored({ mirror: options.mirror })] : []),
    ...(options.ambient ? [new AmbientLight({ intensity: options.ambient })] : []),
    sun,
    new Group([
      ...(options.shadow ? [new Shadowed({ light: sun })] : []),
      new Group([
        ...(options.shadow ? [new ShadowCasting({ light: sun })] : []),
        Transform.translate(-0.2, 0.6, -0.6),
        Transform.rotate(0.4, [0, 1, 0]),
        new PBRShading({ metallic: 1, roughness: 0.3 }),
        new Shape(box({ size: 1 }), { name: 'box', material: { diffuse: [0.95, 0.75, 0.35] } }),
      ]),
      new Group([
        Transform.rotate(-Math.PI / 2, [1, 0, 0]),
        new PBRShading(floorSurface),
        new Shape(plane({ width: 4, height: 3.9 }), { name: 'floor', material: { diffuse: [...floorColor] } }),
      ]),
    ]),
  ];
  if (options.glass !== undefined) {
    nodes.push(
      new Group([
        Transform.translate(0.7, 0.8, 1.2),
        Transform.rotate(-0.3, [0, 1, 0]),
        new PBRShading({ metallic: 0, roughness: 0.2 }),
        new Shape(plane({ width: 1.4, height: 1.4 }), {
          name: 'glass',
          material: { diffuse: [0.3, 0.6, 0.9], alpha: options.glass },
        }),
      ]),
    );
  }
  if (options.mirror) {
    nodes.push(
      new Group([
        Transform.translate(0, 1.5, -2),
        options.mirror,
        new Shape(plane({ width: 6, height: 3 }), {
          name: 'mirror',
          material: { diffuse: [0, 0, 0], specular: [0, 0, 0] },
        }),
      ]),
    );
  }
  return new Scene(nodes, {
    background: [...background],
    ...(options.transparency ? { transparency: { technique: options.transparency } } : {}),
  });
}

describe('PBR shading with shadows: the floor is the CPU BRDF times the ray-traced shadow mask', () => {
  const plain = scene({ shadow: 'shadow-map' });
  const tracer = new ReferenceRayTracer(plain);
  const image = tracer.render(camera, size, size);
  const boxId = tracer.triangles.instances.find((i) => i.shape.name === 'box')!.id;
  const mask = shadowMask(
    tracer,
    image,
    { direction: sunDirection },
    { casts: (i) => i === boxId, receives: () => true },
  );
  const floor = regionOf(plain, camera, 'floor', size);
  tracer.dispose();
  const l = (() => {
    const n = Math.hypot(...sunDirection);
    return [-sunDirection[0] / n, -sunDirection[1] / n, -sunDirection[2] / n] as Vec3;
  })();
  const base = floorColor.map(srgbToLinear) as [number, number, number];
  /** The expected floor bytes. */
  const expected = new Uint8Array(4 * size * size);
  for (let p = 0; p < size * size; p++) {
    const hit = image.hits[p];
    if (!floor[p] || !hit) continue;
    const eye = camera.position;
    const v: Vec3 = [eye[0] - hit.point[0], eye[1] - hit.point[1], eye[2] - hit.point[2]];
    const e = Math.hypot(...v);
    const lit = mask[p]
      ? [0, 0, 0]
      : pbrDirect({ base, ...floorSurface }, [0, 1, 0], [v[0] / e, v[1] / e, v[2] / e], l, [1, 1, 1]);
    for (let c = 0; c < 3; c++) expected[4 * p + c] = srgbByte(lit[c]!);
  }
  /** Pixels within `radius` px of a shadow edge, where a filtered map may differ from the hard mask. */
  const edgeBand = (radius: number) => {
    const edge = new Uint8Array(size * size);
    for (let p = 0; p < size * size; p++) {
      const i = p % size;
      const j = Math.floor(p / size);
      for (let dj = -radius; dj <= radius; dj++)
        for (let di = -radius; di <= radius; di++) {
          const q = (j + dj) * size + i + di;
          if (i + di >= 0 && i + di < size && j + dj >= 0 && j + dj < size && mask[q] !== mask[p]) edge[p] = 1;
        }
    }
    return edge;
  };
  const inShadow = [...mask].filter((m, p) => m && floor[p]).length;

  const cases: { technique: ShadowTechniqueName; merge: boolean; label: string; band: number }[] = [
    { technique: 'shadow-map', merge: true, label: 'shadow map merged into the shading', band: 2 },
    { technique: 'shadow-map', merge: false, label: 'shadow map in a light pass of its own', band: 2 },
    { technique: 'shadow-volume', merge: true, label: 'shadow volume (stencil light pass)', band: 2 },
  ];
  for (const { technique, merge, label, band: radius } of cases) {
    test(`${label}: floor pixels within 3/255 of the reference outside a ${radius}-px band at shadow edges`, () => {
      const edge = edgeBand(radius);
      const got = render(scene({ shadow: technique }), camera, { mergeShadowLookups: merge });
      const name = `${technique}-${merge ? 'merged' : 'light-pass'}`;
      writePng(join(dir, `${name}.png`), { width: size, height: size, data: got });
      writePng(join(dir, 'shadow-reference.png'), { width: size, height: size, data: expected });
      const away = floor.map((f, p) => (f && !edge[p] ? 1 : 0));
      const shadowCore = [...mask].filter((m, p) => m && away[p]).length;
      const { pixels, off, worst } = differing(got, expected, away, 3);
      const band = differing(
        got,
        expected,
        floor.map((f, p) => (f && edge[p] ? 1 : 0)),
        8,
      );
      console.log(
        `PBR + ${label}: ${off} of ${pixels} floor px off by more than 3/255 (worst ${worst}/255) away from shadow edges; in the ${radius}-px edge band ${band.off} of ${band.pixels} off by more than 8/255; ${inShadow} floor px in the ray-traced shadow, ${shadowCore} of them outside the band`,
      );
      assert.ok(shadowCore > 50, 'the shadow outside the band is too small to prove anything');
      assert.ok(off <= pixels * 0.002, `${off} of ${pixels} floor px differ`);
    });
  }
});

describe('PBR shading in mirrors: the mirror shows the reflected view of the PBR scene', () => {
  const reference = mirroredLeftToRight(render(scene({ shadow: 'shadow-map', ambient: 0.2 }), reflectedCamera), size);
  for (const technique of ['stencil', 'texture'] as const) {
    test(`${technique} mirror: mirror pixels within 8/255 of the reflected view (≤ 0.5 % off)`, () => {
      const mirror = new PlanarMirror({ brightness: 1, technique });
      const s = scene({ shadow: 'shadow-map', ambient: 0.2, mirror });
      const region = regionOf(s, camera, 'mirror', size);
      const got = render(s, camera);
      writePng(join(dir, `${technique}-mirror.png`), { width: size, height: size, data: got });
      writePng(join(dir, 'mirror-reference.png'), { width: size, height: size, data: reference });
      const { pixels, off, worst } = differing(got, reference, region, 8);
      // The reference must show the PBR shapes' view-dependent light, not just background.
      const lit = [...region].filter((r, p) => r && reference[4 * p]! > 60).length;
      console.log(
        `PBR in a ${technique} mirror: ${off} of ${pixels} mirror px differ from the reflected view by more than 8/255 (worst ${worst}/255); ${lit} mirror px show lit shapes`,
      );
      assert.ok(lit > 500, 'the mirror shows too little of the PBR scene');
      assert.ok(off <= pixels * 0.005, `${off} of ${pixels} mirror px differ`);
    });
  }
});

describe('PBR glass: the blended image is alpha × the opaque glass + (1 − alpha) × the scene behind it', () => {
  const alpha = 0.45;
  const behind = render(scene({ ambient: 0.2 }), camera);
  const opaque = render(scene({ ambient: 0.2, glass: 1 }), camera);
  const region = regionOf(scene({ ambient: 0.2, glass: 1 }), camera, 'glass', size);
  const expected = new Uint8Array(behind.length);
  for (let p = 0; p < size * size; p++)
    for (let c = 0; c < 4; c++) {
      const g = srgbToLinear(opaque[4 * p + c]! / 255);
      const b = srgbToLinear(behind[4 * p + c]! / 255);
      expected[4 * p + c] = c === 3 ? 255 : Math.round(255 * linearToSrgb(alpha * g + (1 - alpha) * b));
    }
  for (const technique of ['sorted', 'depth-peeling'] as const) {
    test(`${technique}: glass pixels within 3/255 of the composite`, () => {
      const got = render(scene({ ambient: 0.2, glass: alpha, transparency: technique }), camera);
      writePng(join(dir, `glass-${technique}.png`), { width: size, height: size, data: got });
      writePng(join(dir, 'glass-reference.png'), { width: size, height: size, data: expected });
      const { pixels, off, worst } = differing(got, expected, region, 3);
      const changed = differing(got, behind, region, 8).off;
      console.log(
        `PBR glass, ${technique}: ${off} of ${pixels} glass px off the composite by more than 3/255 (worst ${worst}/255); the glass changes ${changed} px by more than 8/255`,
      );
      assert.ok(changed > pixels * 0.5, 'the glass is not visible enough to prove anything');
      assert.ok(off <= pixels * 0.002, `${off} of ${pixels} glass px differ`);
    });
  }
});

describe('PBR shading on a CSG solid: every pixel is the BRDF at the ray-traced CSG surface', () => {
  test('box minus sphere, both PBR: pixels within 3/255 of the BRDF away from the 1-px outlines of the parts', () => {
    const light: Vec3 = [-0.5, -0.8, -0.6];
    const surface = { metallic: 0, roughness: 0.45 };
    const color = [0.8, 0.45, 0.3] as const;
    const part = (shape: Shape) => new CSGPrimitive([new PBRShading(surface), shape]);
    const scene = new Scene(
      [
        new DirectionalLight({ direction: [...light], intensity: 1.2 }),
        new Group([
          Transform.translate(0, 1, -0.5),
          Transform.rotate(0.6, [0, 1, 0]),
          new CSGSubtraction(
            part(new Shape(box({ size: 1.6 }), { name: 'block', material: { diffuse: [...color] } })),
            new CSGPrimitive([
              Transform.translate(0.5, 0.5, 0.5),
              new PBRShading(surface),
              new Shape(sphere({ radius: 0.8, widthSegments: 64, heightSegments: 32 }), {
                name: 'ball',
                material: { diffuse: [...color] },
              }),
            ]),
          ),
        ]),
      ],
      { background: [...background] },
    );
    const got = render(scene, camera);
    const tracer = new ReferenceRayTracer(scene);
    const idOf = (name: string) => tracer.triangles.instances.find((i) => i.shape.name === name)!.id;
    const tree: CsgExpression = {
      operation: 'subtraction',
      operands: [{ instance: idOf('block') }, { instance: idOf('ball') }],
    };
    const rays = new CameraRays(camera, size, size);
    const ids = new Int32Array(size * size).fill(-1);
    const expected = new Uint8Array(4 * size * size);
    const base = color.map(srgbToLinear) as [number, number, number];
    const n = Math.hypot(...light);
    const l: Vec3 = [-light[0] / n, -light[1] / n, -light[2] / n];
    for (let j = 0; j < size; j++)
      for (let i = 0; i < size; i++) {
        const ray = rays.pixel(i, j);
        const entry = csgRayEntry(tracer, tree, ray.origin, ray.direction);
        if (!entry) continue;
        const hit = tracer.surface(entry, ray.origin, ray.direction);
        const p = j * size + i;
        ids[p] = entry.instance;
        const eye = camera.position;
        const v: Vec3 = [eye[0] - hit.point[0], eye[1] - hit.point[1], eye[2] - hit.point[2]];
        const e = Math.hypot(...v);
        const rgb = pbrDirect({ base, ...surface }, hit.normal, [v[0] / e, v[1] / e, v[2] / e], l, [1.2, 1.2, 1.2]);
        for (let c = 0; c < 3; c++) expected[4 * p + c] = srgbByte(rgb[c]!);
      }
    tracer.dispose();
    const inside = new Uint8Array(size * size);
    const cavity = [0, 0];
    for (let j = 1; j < size - 1; j++)
      for (let i = 1; i < size - 1; i++) {
        const p = j * size + i;
        let same = ids[p] !== -1;
        for (let dj = -1; dj <= 1 && same; dj++)
          for (let di = -1; di <= 1 && same; di++) same = ids[p + dj * size + di] === ids[p];
        inside[p] = same ? 1 : 0;
        if (same) cavity[ids[p] === idOf('ball') ? 1 : 0]!++;
      }
    writePng(join(dir, 'csg.png'), { width: size, height: size, data: got });
    writePng(join(dir, 'csg-reference.png'), { width: size, height: size, data: expected });
    const { pixels, off, worst } = differing(got, expected, inside, 3);
    console.log(
      `PBR CSG (box − sphere): ${off} of ${pixels} px off the BRDF by more than 3/255 (worst ${worst}/255); ${cavity[1]} px show the sphere's cavity, ${cavity[0]} the box`,
    );
    assert.ok(cavity[1]! > 300 && cavity[0]! > 300, 'both parts of the solid are visible');
    assert.ok(off <= pixels * 0.002, `${off} of ${pixels} px differ`);
  });
});
