/**
 * Shadow volumes inside planar reflections. A mirror of brightness 1 shows the scene
 * as the reflected camera sees it, so the reference is the mirrored (virtual) scene built
 * by hand: the same scene without the mirror, drawn from the camera reflected about the
 * mirror's plane with the same shadow volumes, flipped left to right. Each mirror kind
 * must show the volume shadow there; the reference's own shadow is checked against the
 * ray-traced shadow mask first.
 */
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { after, describe, test } from 'node:test';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { box, plane } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import { AmbientLight, DirectionalLight, PointLight } from '../src/scene/light.js';
import { Mirrored, PlanarMirror } from '../src/scene/mirror.js';
import { Silhouette } from '../src/scene/silhouette.js';
import type { SceneNode } from '../src/scene/node.js';
import { Scene } from '../src/scene/scene.js';
import { ShadowCasting, Shadowed } from '../src/scene/shadow.js';
import { Shape } from '../src/scene/shape.js';
import { Transform } from '../src/scene/transform.js';
import { Renderer } from '../src/renderer.js';
import { outputDir, writePng } from './helpers/image-compare.js';
import { differing, mirroredLeftToRight, regionOf } from './helpers/reflection-reference.js';
import { ReferenceRayTracer } from './reference/ray-tracer.js';
import { type ReferenceLight, shadowMask } from './reference/shadow-mask.js';

const size = 192;
const device = createHeadlessDevice(size, size);
after(() => device.dispose());
const dir = join(outputDir, 'reflected-shadow-volumes');
const background = [0.05, 0.05, 0.08, 1] as const;
const sunDirection = [0.5, -0.7, -0.8] as const;
const lampPosition = [-0.3, 1.6, 0.5] as const;
const eye = [2, 3.6, 6] as const;
const aim = [0, 0.6, -1] as const;
const camera = new PerspectiveCamera({ fovY: 0.8, near: 0.1, far: 50, position: [...eye], target: [...aim] });
/** The camera reflected about the mirror plane z = −2 (its up, y, lies in the plane). */
const reflectedCamera = new PerspectiveCamera({
  fovY: 0.8,
  near: 0.1,
  far: 50,
  position: [eye[0], eye[1], -4 - eye[2]],
  target: [aim[0], aim[1], -4 - aim[2]],
});
/** A channel may differ by this much (of 255) before a mirror pixel counts as different. */
const CHANNEL_TOLERANCE = 8;
/** At most this fraction of the mirror's pixels may differ from the reference. */
const MAX_MISMATCH = 0.005;

type LightKind = 'directional' | 'point';

/** What a scene declares besides its mirror and light: shadows, an outline on the box, the light's shadow technique. */
interface SceneOptions {
  readonly shadows?: boolean;
  readonly outlined?: boolean;
  readonly technique?: 'shadow-volume' | 'shadow-map';
}

/**
 * A box on a floor, its shadow of shadow volumes falling between it and the mirror,
 * where only the mirror shows it; the mirror stands outside the shadow roles. The box
 * alone casts (volumes need closed casters), box and floor receive.
 */
function scene(
  mirror: PlanarMirror | null,
  kind: LightKind,
  { shadows = true, outlined = false, technique = 'shadow-volume' }: SceneOptions = {},
): Scene {
  const light =
    kind === 'directional'
      ? new DirectionalLight({ name: 'sun', direction: [...sunDirection], shadow: { technique } })
      : new PointLight({
          name: 'lamp',
          position: [...lampPosition],
          intensity: 12,
          shadow: { technique },
        });
  const nodes: SceneNode[] = [
    ...(mirror ? [new Mirrored({ mirror })] : []),
    new AmbientLight({ intensity: 0.2 }),
    light,
    new Group([
      ...(shadows ? [new Shadowed({ light })] : []),
      new Group([
        ...(shadows ? [new ShadowCasting({ light })] : []),
        ...(outlined ? [new Silhouette({ color: [0.1, 1, 0.2], width: 3 })] : []),
        Transform.translate(-0.2, 0.6, -0.6),
        Transform.rotate(0.4, [0, 1, 0]),
        new Shape(box({ size: 1 }), { name: 'box', material: { diffuse: [0.9, 0.4, 0.2] } }),
      ]),
      new Group([
        Transform.rotate(-Math.PI / 2, [1, 0, 0]),
        new Shape(plane({ width: 4, height: 3.9 }), { name: 'floor' }),
      ]),
    ]),
  ];
  if (mirror) {
    nodes.push(
      new Group([
        Transform.translate(0, 1.5, -2),
        mirror,
        new Shape(plane({ width: 6, height: 3 }), {
          name: 'mirror',
          material: { diffuse: [0, 0, 0], specular: [0, 0, 0] },
        }),
      ]),
    );
  }
  return new Scene(nodes, { background: [...background] });
}

function render(s: Scene, view: PerspectiveCamera): Uint8Array {
  const renderer = new Renderer(device);
  renderer.render(s, view);
  const pixels = device.readPixels();
  renderer.dispose();
  return pixels;
}

const mirrored = (pixels: Uint8Array) => mirroredLeftToRight(pixels, size);

/** The ray-traced shadow mask of the floor in the reflected view, flipped like the reference (1 = shadowed). */
function reflectedShadowMask(kind: LightKind): Uint8Array {
  const plain = scene(null, kind);
  const tracer = new ReferenceRayTracer(plain);
  const image = tracer.render(reflectedCamera, size, size);
  const light: ReferenceLight =
    kind === 'directional' ? { direction: [...sunDirection] } : { position: [...lampPosition] };
  const id = (name: string) => tracer.triangles.instances.find((i) => i.shape.name === name)!.id;
  const [box, floor] = [id('box'), id('floor')];
  // The floor faces the light everywhere; the box's own faces turned away are unlit with or without shadows.
  const mask = shadowMask(tracer, image, light, {
    casts: (instance) => instance === box,
    receives: (instance) => instance === floor,
  });
  tracer.dispose();
  const flipped = new Uint8Array(size * size);
  for (let y = 0; y < size; y++) for (let x = 0; x < size; x++) flipped[y * size + x] = mask[y * size + size - 1 - x]!;
  return flipped;
}

for (const kind of ['directional', 'point'] as const) {
  describe(`shadow volumes of a ${kind} light in planar mirrors`, () => {
    const reference = mirrored(render(scene(null, kind), reflectedCamera));
    const unshadowed = mirrored(render(scene(null, kind, { shadows: false }), reflectedCamera));
    const shadowed = reflectedShadowMask(kind);

    test('the reference (the mirrored scene drawn by hand) has the ray-traced shadow', () => {
      // The pixels the shadow darkens in the reference against those the ray tracer finds shadowed.
      let darkened = 0;
      let masked = 0;
      let both = 0;
      for (let p = 0; p < size * size; p++) {
        const darker = unshadowed[4 * p]! - reference[4 * p]! > CHANNEL_TOLERANCE;
        if (darker) darkened++;
        if (shadowed[p]) masked++;
        if (darker && shadowed[p]) both++;
      }
      console.log(
        `${kind} reference: the shadow darkens ${darkened} px, the ray tracer shadows ${masked}, ${both} are both (at least 95 % of each)`,
      );
      assert.ok(masked > 300, 'the ray-traced shadow is too small to prove anything');
      assert.ok(both >= 0.95 * darkened && both >= 0.95 * masked, `${both} of ${darkened} / ${masked} px agree`);
    });

    for (const technique of ['texture', 'stencil'] as const) {
      test(`${technique} mirror: the reflection shows the volume shadow of the reflected view`, () => {
        const s = scene(new PlanarMirror({ brightness: 1, technique }), kind);
        const region = regionOf(s, camera, 'mirror', size);
        const got = render(s, camera);
        const name = `${technique}-${kind}`;
        writePng(join(dir, `${name}.png`), { width: size, height: size, data: got });
        writePng(join(dir, `reference-${kind}.png`), { width: size, height: size, data: reference });
        const { pixels, off, worst } = differing(got, reference, region, CHANNEL_TOLERANCE);
        const shown = differing(reference, unshadowed, region, CHANNEL_TOLERANCE).off;
        console.log(
          `${name}: ${off} of ${pixels} mirror px differ from the mirrored scene by more than ${CHANNEL_TOLERANCE}/255 (worst ${worst}/255; tolerance ${MAX_MISMATCH * 100} %); the shadow darkens ${shown} mirror px of the reference`,
        );
        // Without the shadow in the reflection the comparison would fail by far.
        assert.ok(shown > 4 * pixels * MAX_MISMATCH, 'the mirror shows too little shadow to prove anything');
        assert.ok(off <= pixels * MAX_MISMATCH, `${off} of ${pixels} mirror px differ from the mirrored scene`);
      });
    }
  });
}

test('a Silhouette in a stencil mirror beside shadow volumes: the mirror ids sit above the volume counter, the outline is unchanged', () => {
  // The outline is unlit: it changes the same mirror pixels whichever technique draws the light's shadow.
  const outlinePixels = (technique: SceneOptions['technique']) => {
    const mirror = () => new PlanarMirror({ brightness: 1, technique: 'stencil' });
    const with_ = render(scene(mirror(), 'directional', { outlined: true, technique }), camera);
    const without = render(scene(mirror(), 'directional', { technique }), camera);
    const region = regionOf(scene(mirror(), 'directional'), camera, 'mirror', size);
    return Uint8Array.from(region, (inside, p) => {
      if (!inside) return 0;
      let d = 0;
      for (let c = 0; c < 3; c++) d = Math.max(d, Math.abs(with_[4 * p + c]! - without[4 * p + c]!));
      return d > CHANNEL_TOLERANCE ? 1 : 0;
    });
  };
  const volumes = outlinePixels('shadow-volume');
  const maps = outlinePixels('shadow-map');
  let outlined = 0;
  let differ = 0;
  for (let p = 0; p < size * size; p++) {
    outlined += maps[p]!;
    if (volumes[p] !== maps[p]) differ++;
  }
  console.log(
    `outline in the mirror: ${outlined} px with a shadow map, ${differ} px differ with shadow volumes (may be ${Math.ceil(outlined * 0.02)})`,
  );
  assert.ok(outlined > 100, 'the outline shows too little in the mirror to prove anything');
  assert.ok(differ <= outlined * 0.02, `${differ} of ${outlined} outline px differ`);
});

test('more stencil mirrors than leave bits beside the volume counter: volumes refused naming the light and a mirror, auto picks a shadow map', () => {
  const build = (shadowTechnique: 'shadow-volume' | 'auto') => {
    const sun = new DirectionalLight({
      name: 'sun',
      direction: [...sunDirection],
      shadow: { technique: shadowTechnique },
    });
    const mirrors = Array.from({ length: 4 }, () => new PlanarMirror({ brightness: 1, technique: 'stencil' }));
    return new Scene([
      ...mirrors.map((mirror) => new Mirrored({ mirror })),
      sun,
      new Shadowed({ light: sun }),
      new Group([
        new ShadowCasting({ light: sun }),
        Transform.translate(0, 0.6, 0),
        new Shape(box({ size: 1 }), { name: 'box' }),
      ]),
      new Group([
        Transform.rotate(-Math.PI / 2, [1, 0, 0]),
        new Shape(plane({ width: 4, height: 4 }), { name: 'floor' }),
      ]),
      ...mirrors.map(
        (mirror, k) =>
          new Group([
            Transform.translate(2 * k - 3, 1, -2),
            mirror,
            new Shape(plane({ width: 1.5, height: 1.5 }), { name: `mirror ${k + 1}` }),
          ]),
      ),
    ]);
  };
  const renderer = new Renderer(device);
  try {
    assert.throws(
      () => renderer.render(build('shadow-volume'), camera),
      (error: Error) => {
        console.log(error.message);
        return (
          error.name === 'ShadowTechniqueError' &&
          /DirectionalLight "sun"/.test(error.message) &&
          /PlanarMirror .* on Shape "mirror 1"/.test(error.message)
        );
      },
    );
    renderer.render(build('auto'), camera);
    const line =
      renderer
        .explain()
        .split('\n')
        .find((l) => l.includes('shadow: DirectionalLight "sun"')) ?? '';
    console.log(line);
    assert.match(line, /ShadowMapTechnique \(auto: shadow map because 4 planar mirrors/);
  } finally {
    renderer.dispose();
  }
});

test('a mirror that receives a volume shadow: refused naming the light and the mirror, auto picks a shadow map', () => {
  const build = (shadowTechnique: 'shadow-volume' | 'auto') => {
    const sun = new DirectionalLight({
      name: 'sun',
      direction: [...sunDirection],
      shadow: { technique: shadowTechnique },
    });
    const mirror = new PlanarMirror({ name: 'floor mirror', brightness: 0.3, technique: 'stencil' });
    return new Scene([
      new Mirrored({ mirror }),
      sun,
      new Shadowed({ light: sun }),
      new Group([
        new ShadowCasting({ light: sun }),
        Transform.translate(0, 0.6, 0),
        new Shape(box({ size: 1 }), { name: 'box' }),
      ]),
      new Group([
        Transform.rotate(-Math.PI / 2, [1, 0, 0]),
        mirror,
        new Shape(plane({ width: 4, height: 4 }), { name: 'floor' }),
      ]),
    ]);
  };
  const renderer = new Renderer(device);
  try {
    assert.throws(
      () => renderer.render(build('shadow-volume'), camera),
      (error: Error) => {
        console.log(error.message);
        return (
          error.name === 'ShadowTechniqueError' &&
          /DirectionalLight "sun"/.test(error.message) &&
          /Shape "floor" is the surface of PlanarMirror "floor mirror"/.test(error.message)
        );
      },
    );
    renderer.render(build('auto'), camera);
    const line =
      renderer
        .explain()
        .split('\n')
        .find((l) => l.includes('shadow: DirectionalLight "sun"')) ?? '';
    console.log(line);
    assert.match(line, /ShadowMapTechnique \(auto: shadow map because receiver Shape "floor" is the surface of/);
  } finally {
    renderer.dispose();
  }
});

test("a stencil mirror's surface lit by a light with light passes (volumes, an unmerged map) is lit as with a merged map", () => {
  // Light passes leave stencil mirrors out, so the surface pass lights them with every light; the mirror receives no shadow.
  const frame = (shadowTechnique: 'shadow-volume' | 'shadow-map', merge: boolean) => {
    const sun = new DirectionalLight({
      name: 'sun',
      direction: [...sunDirection],
      shadow: { technique: shadowTechnique },
    });
    const mirror = new PlanarMirror({ brightness: 0.5, technique: 'stencil' });
    const s = new Scene([
      new Mirrored({ mirror }),
      sun,
      new Group([
        Transform.translate(0, 1.5, -2),
        Transform.rotate(-0.6, [1, 0, 0]),
        mirror,
        new Shape(plane({ width: 6, height: 3 }), { name: 'mirror', material: { diffuse: [1, 1, 1] } }),
      ]),
      new Shadowed({ light: sun }),
      new Group([
        new ShadowCasting({ light: sun }),
        Transform.translate(0, 0.6, 0),
        new Shape(box({ size: 1 }), { name: 'box' }),
      ]),
      new Group([
        Transform.rotate(-Math.PI / 2, [1, 0, 0]),
        new Shape(plane({ width: 4, height: 4 }), { name: 'floor' }),
      ]),
    ]);
    const renderer = new Renderer(device, { mergeShadowLookups: merge });
    renderer.render(s, camera);
    const pixels = device.readPixels();
    renderer.dispose();
    return { s, pixels };
  };
  const merged = frame('shadow-map', true);
  const region = regionOf(merged.s, camera, 'mirror', size);
  for (const [what, got] of [
    ['shadow volumes', frame('shadow-volume', true).pixels],
    ['an unmerged shadow map', frame('shadow-map', false).pixels],
  ] as const) {
    const { pixels, off, worst } = differing(got, merged.pixels, region, CHANNEL_TOLERANCE);
    console.log(
      `mirror surface with ${what}: ${off} of ${pixels} mirror px differ from the merged map's (worst ${worst}/255)`,
    );
    assert.ok(pixels > 1000, 'the mirror covers too little of the view');
    assert.ok(off <= pixels * MAX_MISMATCH, `${off} of ${pixels} mirror px differ with ${what}`);
  }
});
