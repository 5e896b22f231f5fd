/**
 * An `EnvironmentLight` captured from the scene: a sphere inside a room of six
 * coloured, self-lit walls, lit by the room as captured from the sphere's centre,
 * against the same sphere lit by the room's analytic equirectangular image (each
 * direction's radiance is the colour of the wall it meets) through the image path.
 * Both go through the same prefilter, so what differs is the capture: its faces'
 * orientation, its resolution, its precision. Also: the capture is made once while
 * the scene is unchanged, and again after the room changes.
 */
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { describe, test } from 'node:test';
import { DeviceLimitError } from '../src/gl/errors.js';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { srgbToLinear } from '../src/scene/color.js';
import { CSGPrimitive, CSGSubtraction } from '../src/scene/csg.js';
import { EnvironmentLight } from '../src/scene/environment-light.js';
import { InvalidValueError } from '../src/scene/errors.js';
import { box, plane, sphere } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import { Material } from '../src/scene/material.js';
import { EnvironmentMirror, Mirrored } from '../src/scene/mirror.js';
import { PBRShading } from '../src/scene/pbr-shading.js';
import { Scene } from '../src/scene/scene.js';
import { Shape } from '../src/scene/shape.js';
import { Transform } from '../src/scene/transform.js';
import { DirectionalLight } from '../src/scene/light.js';
import { ShadowCasting, Shadowed } from '../src/scene/shadow.js';
import { Renderer } from '../src/renderer.js';
import { outputDir, writePng, differingPixels } from './helpers/image-compare.js';
import { headlessRenderer } from './helpers/headless-renderer.js';

const size = 96;
const { device, renderer } = headlessRenderer(size);
const camera = new PerspectiveCamera({ position: [0, 0, 1.8], target: [0, 0, 0], fovY: 0.8, near: 0.05, far: 10 });
const HALF = 2;

type V3 = [number, number, number];
/** The walls' sRGB colours by the axis and sign of their outward direction: +X, −X, +Y, −Y, +Z, −Z. */
const WALLS: V3[] = [
  [0.9, 0.2, 0.2],
  [0.2, 0.8, 0.3],
  [0.95, 0.95, 0.9],
  [0.35, 0.25, 0.15],
  [0.2, 0.3, 0.9],
  [0.9, 0.8, 0.2],
];

/** Six inward walls of a cube of half-size HALF, each emitting its colour (no lights: what they show is their emission). */
function room(colors: readonly V3[]): { walls: Group; materials: Material[] } {
  const placements: Transform[][] = [
    [Transform.translate(HALF, 0, 0), Transform.rotate(-Math.PI / 2, [0, 1, 0])],
    [Transform.translate(-HALF, 0, 0), Transform.rotate(Math.PI / 2, [0, 1, 0])],
    [Transform.translate(0, HALF, 0), Transform.rotate(Math.PI / 2, [1, 0, 0])],
    [Transform.translate(0, -HALF, 0), Transform.rotate(-Math.PI / 2, [1, 0, 0])],
    [Transform.translate(0, 0, HALF), Transform.rotate(Math.PI, [0, 1, 0])],
    [Transform.translate(0, 0, -HALF)],
  ];
  const materials = colors.map(
    (emissive) => new Material({ diffuse: [0, 0, 0], specular: [0, 0, 0], emissive, doubleSided: true }),
  );
  const walls = new Group(
    placements.map(
      (transforms, i) =>
        new Group([
          ...transforms,
          new Shape(plane({ width: 2 * HALF, height: 2 * HALF }), { name: `wall ${i}`, material: materials[i]! }),
        ]),
    ),
  );
  return { walls, materials };
}

/** The room's radiance toward d from its centre: the linear colour of the wall met. */
function roomRadiance(d: V3): V3 {
  const a = d.map(Math.abs);
  const axis = a[0] >= a[1] && a[0] >= a[2] ? 0 : a[1] >= a[2] ? 1 : 2;
  const wall = WALLS[2 * axis + (d[axis]! > 0 ? 0 : 1)]!;
  return wall.map(srgbToLinear) as V3;
}

/** An equirectangular image of `radiance` at texel centres (top row up, centre column along −Z). */
function equirectangular(width: number, height: number, radiance: (d: V3) => V3 = roomRadiance): Float32Array {
  const data = new Float32Array(width * height * 3);
  for (let y = 0; y < height; y++) {
    const theta = (Math.PI * (y + 0.5)) / height;
    for (let x = 0; x < width; x++) {
      const azimuth = 2 * Math.PI * ((x + 0.5) / width - 0.5);
      const d: V3 = [Math.sin(theta) * Math.sin(azimuth), Math.cos(theta), -Math.sin(theta) * Math.cos(azimuth)];
      data.set(radiance(d), (y * width + x) * 3);
    }
  }
  return data;
}

function scene(light: EnvironmentLight, metallic: number, roughness: number, walls: Group): Scene {
  return new Scene([
    walls,
    new Group([
      light,
      new PBRShading({ metallic, roughness }),
      new Shape(sphere({ radius: 0.5, widthSegments: 96, heightSegments: 48 }), {
        name: 'ball',
        material: { diffuse: [1, 1, 1] },
      }),
    ]),
  ]);
}

/** Pixels whose centre ray meets the sphere well inside its outline. */
function ballPixels(): number[] {
  const out: number[] = [];
  const t = Math.tan(0.4);
  for (let py = 0; py < size; py++)
    for (let px = 0; px < size; px++) {
      const x = (((px + 0.5) / size) * 2 - 1) * t;
      const y = (((py + 0.5) / size) * 2 - 1) * t;
      const l = Math.hypot(x, y, 1);
      // Eye at z = 1.8 looking down −z at the unit-half sphere: the ray's closest approach.
      const along = 1.8 / l;
      const miss = Math.sqrt(Math.max(0, 1.8 * 1.8 - along * along));
      if (miss < 0.5 * 0.92) out.push(py * size + px);
    }
  return out;
}

describe('EnvironmentLight captured from the scene', () => {
  const image = new EnvironmentLight({
    name: 'room image',
    equirectangular: { width: 512, height: 256, data: equirectangular(512, 256) },
  });
  const pixels = ballPixels();

  for (const [metallic, roughness, worst, mean] of [
    // A mirror shows the walls' edges, resampled differently by the capture and the image.
    [1, 0, 64, 1],
    [1, 0.3, 3, 0.5],
    [1, 0.7, 3, 0.5],
    [0, 1, 3, 0.5],
  ] as const) {
    test(`a sphere of metallic ${metallic}, roughness ${roughness} lit by the captured room matches it lit by the room's image`, () => {
      const { walls } = room(WALLS);
      const captured = new EnvironmentLight({ name: 'room capture', capture: { position: [0, 0, 0] } });
      renderer.render(scene(captured, metallic, roughness, walls), camera);
      const actual = device.readPixels();
      renderer.render(scene(image, metallic, roughness, walls), camera);
      const expected = device.readPixels();
      const name = `pbr-capture-m${metallic}-r${roughness}`;
      writePng(join(outputDir, `${name}.png`), { width: size, height: size, data: actual });
      writePng(join(outputDir, `${name}-reference.png`), { width: size, height: size, data: expected });
      let max = 0;
      let sum = 0;
      for (const p of pixels)
        for (let c = 0; c < 3; c++) {
          const d = Math.abs(actual[4 * p + c]! - expected[4 * p + c]!);
          max = Math.max(max, d);
          sum += d;
        }
      const meanError = sum / (3 * pixels.length);
      console.log(
        `# captured room, metallic ${metallic} roughness ${roughness}: ${pixels.length} px, worst ${max}/255, mean ${meanError.toFixed(2)}/255 from the image path`,
      );
      assert.ok(
        max <= worst && meanError <= mean,
        `worst ${max}/255 (≤ ${worst}), mean ${meanError.toFixed(2)}/255 (≤ ${mean})`,
      );
    });
  }

  test('the capture is made once while the scene is unchanged, and again after the room changes', () => {
    const { walls, materials } = room(WALLS);
    const captured = new EnvironmentLight({ name: 'room capture', capture: { position: [0, 0, 0] } });
    const s = scene(captured, 1, 0.3, walls);
    renderer.render(s, camera);
    assert.equal(renderer.stats.dynamicTextureRenders, 1, 'the first frame captures and prefilters');
    const first = device.readPixels();
    renderer.render(
      s,
      new PerspectiveCamera({ position: [0.3, 0.2, 1.7], target: [0, 0, 0], fovY: 0.8, near: 0.05, far: 10 }),
    );
    assert.equal(renderer.stats.dynamicTextureRenders, 0, 'a moved camera captures nothing');
    renderer.render(s, camera);
    assert.equal(renderer.stats.dynamicTextureRenders, 0, 'an unchanged scene captures nothing');
    // The +Z wall behind the camera, which the sphere's front reflects, turns from blue to black.
    materials[4]!.emissive = [0, 0, 0];
    renderer.render(s, camera);
    assert.equal(renderer.stats.dynamicTextureRenders, 1, 'the changed room is captured again');
    const second = device.readPixels();
    let changed = 0;
    for (const p of pixels) if ([0, 1, 2].some((c) => Math.abs(first[4 * p + c]! - second[4 * p + c]!) > 8)) changed++;
    console.log(`# after the +Z wall went dark, ${changed} of ${pixels.length} sphere px changed by more than 8/255`);
    assert.ok(changed > pixels.length / 10, `only ${changed} sphere px changed`);
  });

  test('a captured room shows the glass pane in it: transparent shapes are drawn into the capture', () => {
    // A red emissive pane of alpha ½ in front of the +Z wall, behind the camera; the mirror sphere's front reflects it.
    const PANE_Z = 1.9;
    const alpha = 0.5;
    const { walls } = room(WALLS);
    const pane = new Group([
      Transform.translate(0, 0, PANE_Z),
      Transform.rotate(Math.PI, [0, 1, 0]),
      new Shape(plane({ width: 2 * HALF, height: 2 * HALF }), {
        name: 'glass pane',
        material: new Material({
          diffuse: [0, 0, 0],
          specular: [0, 0, 0],
          emissive: [1, 0, 0],
          alpha,
          doubleSided: true,
        }),
      }),
    ]);
    // The reference: each direction through the pane sees the wall behind it blended under the pane, in linear light.
    const behindPane = (d: V3): V3 => {
      const wall = roomRadiance(d);
      if (d[2] <= 0) return wall;
      const t = PANE_Z / d[2];
      if (Math.abs(d[0] * t) > HALF || Math.abs(d[1] * t) > HALF) return wall;
      return [alpha * 1 + (1 - alpha) * wall[0], (1 - alpha) * wall[1], (1 - alpha) * wall[2]];
    };
    const paneImage = new EnvironmentLight({
      name: 'room and pane image',
      equirectangular: { width: 512, height: 256, data: equirectangular(512, 256, behindPane) },
    });
    const captured = new EnvironmentLight({ name: 'room capture', capture: { position: [0, 0, 0] } });
    const withPane = new Group([walls, pane]);
    renderer.render(scene(captured, 1, 0.3, withPane), camera);
    const actual = device.readPixels();
    renderer.render(scene(paneImage, 1, 0.3, withPane), camera);
    const expected = device.readPixels();
    renderer.render(scene(image, 1, 0.3, withPane), camera);
    const withoutPane = device.readPixels();
    writePng(join(outputDir, 'pbr-capture-glass.png'), { width: size, height: size, data: actual });
    writePng(join(outputDir, 'pbr-capture-glass-reference.png'), { width: size, height: size, data: expected });
    let max = 0;
    let sum = 0;
    let paneShown = 0;
    for (const p of pixels) {
      for (let c = 0; c < 3; c++) {
        const d = Math.abs(actual[4 * p + c]! - expected[4 * p + c]!);
        max = Math.max(max, d);
        sum += d;
      }
      if (Math.abs(expected[4 * p]! - withoutPane[4 * p]!) > 16) paneShown++;
    }
    const meanError = sum / (3 * pixels.length);
    console.log(
      `# captured room with a glass pane: worst ${max}/255, mean ${meanError.toFixed(2)}/255 from the image of room and pane; the pane changes ${paneShown} of ${pixels.length} sphere px by more than 16/255`,
    );
    assert.ok(paneShown > pixels.length / 10, `the reference shows the pane in only ${paneShown} px`);
    assert.ok(max <= 3 && meanError <= 0.5, `worst ${max}/255 (≤ 3), mean ${meanError.toFixed(2)}/255 (≤ 0.5)`);
  });

  test('a captured room shows the CSG solid in it as it shows the same solid built of boxes', () => {
    // Above the sphere, out of the camera's view: only the sphere's upper half reflects it, dark against the white ceiling.
    const dark = { diffuse: [0, 0, 0], specular: [0, 0, 0], emissive: [0, 0, 0.3] } as const;
    const slotted = new CSGSubtraction(
      new CSGPrimitive([new Shape(box({ size: 1 }), { name: 'block', material: dark })]),
      new CSGPrimitive([
        Transform.translate(0, 0.2, 0),
        new Shape(box({ width: 0.4, height: 1, depth: 1.6 }), { name: 'slot', material: dark }),
      ]),
      { name: 'slotted box' },
    );
    const part = (name: string, x: number, y: number, width: number, height: number) =>
      new Group([Transform.translate(x, y, 0), new Shape(box({ width, height, depth: 1 }), { name, material: dark })]);
    const boxes = new Group([
      part('floor', 0, -0.4, 1, 0.2),
      part('left post', -0.35, 0.1, 0.3, 0.8),
      part('right post', 0.35, 0.1, 0.3, 0.8),
    ]);
    const images = [slotted, boxes, undefined].map((solid) => {
      const { walls } = room(WALLS);
      const captured = new EnvironmentLight({ name: 'room capture', capture: { position: [0, 0, 0] } });
      const content = solid ? new Group([walls, new Group([Transform.translate(0, 1.3, 0), solid])]) : walls;
      renderer.render(scene(captured, 1, 0, content), camera);
      return device.readPixels();
    });
    const [csg, meshes, empty] = images as [Uint8Array, Uint8Array, Uint8Array];
    writePng(join(outputDir, 'pbr-capture-csg.png'), { width: size, height: size, data: csg });
    writePng(join(outputDir, 'pbr-capture-csg-reference.png'), { width: size, height: size, data: meshes });
    let max = 0;
    let sum = 0;
    let solidShown = 0;
    for (const p of pixels) {
      for (let c = 0; c < 3; c++) {
        const d = Math.abs(csg[4 * p + c]! - meshes[4 * p + c]!);
        max = Math.max(max, d);
        sum += d;
      }
      if (Math.abs(meshes[4 * p]! - empty[4 * p]!) > 16) solidShown++;
    }
    const meanError = sum / (3 * pixels.length);
    console.log(
      `# captured CSG solid: worst ${max}/255, mean ${meanError.toFixed(2)}/255 from the same solid of boxes, which changes ${solidShown} of ${pixels.length} sphere px by more than 16/255`,
    );
    assert.ok(solidShown > pixels.length / 50, `the boxes show in only ${solidShown} px`);
    assert.ok(max <= 3 && meanError <= 0.5, `worst ${max}/255 (≤ 3), mean ${meanError.toFixed(2)}/255 (≤ 0.5)`);
  });

  test('an environment mirror shows a capture-lit sphere lit by its capture already in the first frame', () => {
    // The chrome sphere is under the captured light too, so the capture sees the walls alone: the image path is its reference.
    const make = (light: EnvironmentLight) => {
      const chrome = new EnvironmentMirror({ name: 'chrome', size: 64, brightness: 1 });
      return new Scene([
        new Mirrored({ mirror: chrome }),
        room(WALLS).walls,
        new Group([
          light,
          new Group([
            Transform.translate(0.45, 0, 0),
            new PBRShading({ metallic: 1, roughness: 0.3 }),
            new Shape(sphere({ radius: 0.35, widthSegments: 64, heightSegments: 32 }), {
              name: 'ball',
              material: { diffuse: [1, 1, 1] },
            }),
          ]),
          new Group([
            Transform.translate(-0.45, 0, 0),
            chrome,
            new Shape(sphere({ radius: 0.35, widthSegments: 64, heightSegments: 32 }), {
              name: 'chrome ball',
              material: { diffuse: [0, 0, 0], specular: [0, 0, 0] },
            }),
          ]),
        ]),
      ]);
    };
    const first = new Renderer(device);
    try {
      first.render(make(new EnvironmentLight({ name: 'room capture', capture: { position: [0, 0, 0] } })), camera);
      const actual = device.readPixels();
      first.render(make(image), camera);
      const expected = device.readPixels();
      writePng(join(outputDir, 'pbr-capture-in-mirror.png'), { width: size, height: size, data: actual });
      writePng(join(outputDir, 'pbr-capture-in-mirror-reference.png'), { width: size, height: size, data: expected });
      let max = 0;
      let sum = 0;
      for (let i = 0; i < actual.length; i++) {
        if (i % 4 === 3) continue;
        const d = Math.abs(actual[i]! - expected[i]!);
        max = Math.max(max, d);
        sum += d;
      }
      const meanError = sum / (size * size * 3);
      console.log(
        `# first frame of a mirror showing a capture-lit sphere: worst ${max}/255, mean ${meanError.toFixed(2)}/255 from the sphere lit by the room's image`,
      );
      assert.ok(max <= 3 && meanError <= 0.5, `worst ${max}/255 (≤ 3), mean ${meanError.toFixed(2)}/255 (≤ 0.5)`);
    } finally {
      first.dispose();
    }
  });

  test('two captures that see each other give the same image in either order: one bounce, whatever was captured before', () => {
    // Sphere a and b, each lit by the room captured at its own centre; each capture sees the other sphere.
    const ball = (name: string, x: number) => {
      const light = new EnvironmentLight({ name: `capture at ${name}`, capture: { position: [x, 0, 0] } });
      return new Group([
        light,
        new PBRShading({ metallic: 1, roughness: 0.2 }),
        new Group([
          Transform.translate(x, 0, 0),
          new Shape(sphere({ radius: 0.3, widthSegments: 64, heightSegments: 32 }), {
            name,
            material: { diffuse: [1, 1, 1] },
          }),
        ]),
      ]);
    };
    const frame = (order: 'ab' | 'ba') => {
      const [a, b] = [ball('a', -0.45), ball('b', 0.45)];
      renderer.render(new Scene([room(WALLS).walls, ...(order === 'ab' ? [a, b] : [b, a])]), camera);
      return device.readPixels();
    };
    const ab = frame('ab');
    const ba = frame('ba');
    writePng(join(outputDir, 'pbr-capture-pair-ab.png'), { width: size, height: size, data: ab });
    writePng(join(outputDir, 'pbr-capture-pair-ba.png'), { width: size, height: size, data: ba });
    let max = 0;
    let differing = 0;
    for (let i = 0; i < ab.length; i++) {
      if (i % 4 === 3) continue;
      const d = Math.abs(ab[i]! - ba[i]!);
      max = Math.max(max, d);
      if (d > 2) differing++;
    }
    console.log(
      `# two captures seeing each other, captured a then b against b then a: worst ${max}/255, ${differing} channels > 2/255`,
    );
    assert.ok(max <= 2, `worst ${max}/255 between the two capture orders`);
  });

  test('a captured room shows a shadow on a floor the camera does not see, as a capture made while the camera saw it', () => {
    // A sunlit floor just above the bottom wall, out of the camera's view; a box beside the sphere's view down casts its shadow under it.
    const make = (shadows: boolean) => {
      const sun = new DirectionalLight({ name: 'sun', direction: [1, -1, 0], shadow: { technique: 'shadow-map' } });
      return scene(
        new EnvironmentLight({ name: 'room capture', capture: { position: [0, 0, 0] } }),
        1,
        0.3,
        new Group([
          room(WALLS).walls,
          sun,
          new Group([
            ...(shadows ? [new ShadowCasting({ light: sun })] : []),
            Transform.translate(-0.8, -1.2, 0),
            new Shape(box({ size: 0.8 }), { name: 'box' }),
          ]),
          new Group([
            ...(shadows ? [new Shadowed({ light: sun })] : []),
            new Group([
              Transform.translate(0, -1.9, 0),
              Transform.rotate(-Math.PI / 2, [1, 0, 0]),
              new Shape(plane({ width: 4, height: 4 }), { name: 'floor' }),
            ]),
          ]),
        ]),
      );
    };
    const downward = new PerspectiveCamera({
      position: [0, 0, 1.8],
      target: [0, -1.9, 0],
      fovY: 0.8,
      near: 0.05,
      far: 10,
    });
    renderer.render(make(true), camera);
    const unseen = device.readPixels();
    const seenFirst = make(true);
    renderer.render(seenFirst, downward);
    renderer.render(seenFirst, camera);
    const reference = device.readPixels();
    renderer.render(make(false), camera);
    const unshadowed = device.readPixels();
    writePng(join(outputDir, 'pbr-capture-shadow.png'), { width: size, height: size, data: unseen });
    writePng(join(outputDir, 'pbr-capture-shadow-reference.png'), { width: size, height: size, data: reference });
    let max = 0;
    let shadowShown = 0;
    for (const p of pixels) {
      for (let c = 0; c < 3; c++) max = Math.max(max, Math.abs(unseen[4 * p + c]! - reference[4 * p + c]!));
      if (Math.abs(reference[4 * p + 1]! - unshadowed[4 * p + 1]!) > 8) shadowShown++;
    }
    console.log(
      `# captured shadow on an unseen floor: worst ${max}/255 from the capture made while the camera saw the floor; the shadow changes ${shadowShown} of ${pixels.length} sphere px by more than 8/255`,
    );
    assert.ok(shadowShown > pixels.length / 100, `the shadow shows in only ${shadowShown} px`);
    assert.ok(max <= 2, `worst ${max}/255`);
  });

  test('an environment mirror is a plain surface in a capture, whatever its cube showed before', () => {
    // A chrome sphere beside the capture-lit one, seen by the capture; the second frame captures again after a wall changes.
    const make = (mirror: boolean) => {
      const { walls, materials } = room(WALLS);
      const chrome = mirror ? new EnvironmentMirror({ name: 'chrome', size: 64, brightness: 1 }) : undefined;
      const s = scene(
        new EnvironmentLight({ name: 'room capture', capture: { position: [0, 0, 0] } }),
        1,
        0.3,
        new Group([
          ...(chrome ? [new Mirrored({ mirror: chrome })] : []),
          walls,
          new Group([
            Transform.translate(-1.2, 0.6, 0),
            ...(chrome ? [chrome] : []),
            new Shape(sphere({ radius: 0.5, widthSegments: 48, heightSegments: 24 }), {
              name: 'chrome ball',
              material: { diffuse: [0, 0, 0], specular: [0, 0, 0] },
            }),
          ]),
        ]),
      );
      return { s, materials };
    };
    const mirrored = make(true);
    renderer.render(mirrored.s, camera);
    mirrored.materials[0]!.emissive = [0.2, 0.2, 0.9];
    renderer.render(mirrored.s, camera);
    const actual = device.readPixels();
    const plain = make(false);
    plain.materials[0]!.emissive = [0.2, 0.2, 0.9];
    renderer.render(plain.s, camera);
    const expected = device.readPixels();
    let max = 0;
    for (const p of pixels)
      for (let c = 0; c < 3; c++) max = Math.max(max, Math.abs(actual[4 * p + c]! - expected[4 * p + c]!));
    console.log(
      `# a chrome sphere in a capture, second capture: worst ${max}/255 on the sphere from a plain black sphere in its place`,
    );
    assert.ok(max <= 2, `worst ${max}/255`);
  });

  test('an animated room is captured every frame into the same textures', () => {
    const { walls, materials } = room(WALLS);
    const captured = new EnvironmentLight({ name: 'room capture', capture: { position: [0, 0, 0] } });
    const s = scene(captured, 1, 0.3, walls);
    renderer.render(s, camera);
    const registry = device.resources;
    const register = registry.register;
    let made = 0;
    registry.register = (resource) => {
      made++;
      register.call(registry, resource);
    };
    const textures = registry.count('texture');
    let captures = 0;
    try {
      for (let frame = 1; frame <= 4; frame++) {
        materials[4]!.emissive = [0.2, 0.3, 0.9 - 0.1 * frame];
        renderer.render(s, camera);
        captures += renderer.stats.dynamicTextureRenders;
      }
    } finally {
      registry.register = register;
    }
    console.log(
      `# 4 frames of an animated room: ${captures} captures, ${made} GPU objects made, ${registry.count('texture') - textures} more live textures`,
    );
    assert.equal(captures, 4, 'every frame captures');
    assert.equal(made, 0, 'no GPU object is made after the first capture');
    assert.equal(registry.count('texture'), textures);
  });

  test('a context without float render targets refuses a captured light by name and stays usable', () => {
    const real = Object.getOwnPropertyDescriptor(Object.getPrototypeOf(device), 'capabilities')!;
    Object.defineProperty(device, 'capabilities', {
      configurable: true,
      get: () => ({ ...real.get!.call(device), floatRenderTargets: false }),
    });
    try {
      const { walls } = room(WALLS);
      const captured = new EnvironmentLight({ name: 'probe', capture: { position: [0, 0, 0] } });
      assert.throws(
        () => renderer.render(scene(captured, 1, 0.3, walls), camera),
        (e: unknown) =>
          e instanceof DeviceLimitError &&
          /^EnvironmentLight "probe": is captured from the scene .*\(EXT_color_buffer_float\)$/.test(e.message),
      );
    } finally {
      delete (device as { capabilities?: unknown }).capabilities;
    }
    const { walls } = room(WALLS);
    renderer.render(scene(image, 1, 0.3, walls), camera);
    assert.ok(
      device.readPixels().some((v, i) => i % 4 !== 3 && v > 0),
      'the next frame renders',
    );
  });

  test('an environment light is an image or a capture, not both and not neither', () => {
    assert.throws(() => new EnvironmentLight({ name: 'none' }), InvalidValueError);
    assert.throws(
      () =>
        new EnvironmentLight({
          name: 'both',
          capture: { position: [0, 0, 0] },
          equirectangular: { width: 1, height: 1, data: new Float32Array(3) },
        }),
      /both given/,
    );
    assert.throws(() => new EnvironmentLight({ capture: { position: [0, Number.NaN, 0] } }), /capture\.position/);
  });

  test('the capture point is in the frame where the light stands: it follows a Transform, and moves with it', () => {
    const { walls } = room(WALLS);
    const ball = () =>
      new Shape(sphere({ radius: 0.5, widthSegments: 96, heightSegments: 48 }), {
        name: 'ball',
        material: { diffuse: [1, 1, 1] },
      });
    const at = (offset: V3, light: EnvironmentLight, lightFirst: boolean): Scene => {
      const placed = Transform.translate(...offset);
      return new Scene([
        walls,
        new Group(
          lightFirst
            ? [light, placed, new PBRShading({ metallic: 1, roughness: 0 }), ball()]
            : [placed, light, new PBRShading({ metallic: 1, roughness: 0 }), ball()],
        ),
      ]);
    };
    const capture = (position: V3) => new EnvironmentLight({ name: 'room capture', capture: { position } });
    const frame = (s: Scene) => {
      renderer.render(s, camera);
      return device.readPixels();
    };
    const offset: V3 = [0.3, 0.15, -0.4];
    // Under the Transform, [0, 0, 0] is the ball's centre; before it, the world's origin.
    const followed = frame(at(offset, capture([0, 0, 0]), false));
    const reference = frame(at(offset, capture(offset), true));
    const fromOrigin = frame(at(offset, capture([0, 0, 0]), true));
    writePng(join(outputDir, 'pbr-capture-follows-transform.png'), { width: size, height: size, data: followed });
    const off = differingPixels(followed, reference);
    const unfollowed = differingPixels(fromOrigin, reference);
    console.log(
      `# capture under a Transform: ${off} px differ from the capture placed at the same world point (a capture at the origin: ${unfollowed} px)`,
    );
    assert.equal(off, 0);
    assert.ok(unfollowed > 100, `a capture from the origin differs in only ${unfollowed} px: the test cannot tell`);

    // Moving the Transform re-captures from the new point.
    const light = capture([0, 0, 0]);
    const placed = Transform.translate(...offset);
    const moving = new Scene([
      walls,
      new Group([placed, light, new PBRShading({ metallic: 1, roughness: 0 }), ball()]),
    ]);
    frame(moving);
    const moved: V3 = [-0.25, -0.1, 0.2];
    placed.matrix = Transform.translate(...moved).matrix;
    const afterMove = frame(moving);
    assert.equal(renderer.stats.dynamicTextureRenders, 1, 'the moved light is captured again');
    const movedOff = differingPixels(afterMove, frame(at(moved, capture(moved), true)));
    console.log(`# after the Transform moved: ${movedOff} px differ from a capture at the new point`);
    assert.equal(movedOff, 0);
  });

  test('a captured light reached at two places with different capture points is refused naming it', () => {
    const { walls } = room(WALLS);
    const light = new EnvironmentLight({ name: 'shared probe', capture: { position: [0, 0, 0] } });
    const shared = new Group([
      light,
      new PBRShading({ metallic: 1, roughness: 0.3 }),
      new Shape(sphere({ radius: 0.3 }), { name: 'ball' }),
    ]);
    const twice = new Scene([
      walls,
      new Group([Transform.translate(-0.5, 0, 0), shared]),
      new Group([Transform.translate(0.5, 0, 0), shared]),
    ]);
    assert.throws(
      () => renderer.render(twice, camera),
      (e: unknown) => {
        assert.ok(e instanceof InvalidValueError);
        console.log(`# refused: ${e.message}`);
        return /^EnvironmentLight "shared probe"\.capture\.position: the light is reached at 2 places/.test(e.message);
      },
    );
    renderer.render(
      scene(new EnvironmentLight({ name: 'room capture', capture: { position: [0, 0, 0] } }), 1, 0.3, walls),
      camera,
    );
    assert.ok(
      device.readPixels().some((v, i) => i % 4 !== 3 && v > 0),
      'the next frame renders',
    );
  });
});
