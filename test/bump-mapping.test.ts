/**
 * Bump mapping (§3.1, §6.4.4) against hand-computed shading: a flat plane under an
 * orthographic camera, one normal-map texel per pixel, so every pixel's bumped normal
 * is known on the CPU and its diffuse light is kd · max(0, n · l). Then the §6.4.5
 * brightness check, generated tangents, shadows falling on the bumps (every shadow
 * path), and mirrors reflecting along the bumped normal.
 */
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { after, describe, test } from 'node:test';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { OrthographicCamera, PerspectiveCamera } from '../src/scene/camera.js';
import { linearToSrgb, srgbToLinear } from '../src/scene/color.js';
import { InvalidValueError } from '../src/scene/errors.js';
import { box, cylinder, plane, sphere, torus } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import { AmbientLight, DirectionalLight } from '../src/scene/light.js';
import { Material } from '../src/scene/material.js';
import { Mesh } from '../src/scene/mesh.js';
import { EnvironmentMirror, Mirrored, PlanarMirror } from '../src/scene/mirror.js';
import type { SceneNode } from '../src/scene/node.js';
import { Scene } from '../src/scene/scene.js';
import { ShadowCasting, Shadowed } from '../src/scene/shadow.js';
import { Shape } from '../src/scene/shape.js';
import { Bumpmap } from '../src/scene/surface-shading.js';
import { Texture } from '../src/scene/texture.js';
import { Transform } from '../src/scene/transform.js';
import { PassPlanningError } from '../src/techniques/core/pass-planner.js';
import { SceneFileError } from '../src/scene/errors.js';
import { loadScene, saveScene } from '../src/scene/scene-file.js';
import { Renderer } from '../src/renderer.js';
import { decodePaletteIds, paletteColor } from './helpers/id-palette.js';
import { outputDir, writePng } from './helpers/image-compare.js';
import { compareLabels } from './reference/metrics.js';
import { mirrorImage, NOT_A_MIRROR } from './reference/mirror-image.js';
import { ReferenceRayTracer } from './reference/ray-tracer.js';
import { headlessRenderer } from './helpers/headless-renderer.js';

type Vec3 = [number, number, number];

const size = 32;
const { device, renderer } = headlessRenderer(size);
const camera = new OrthographicCamera({
  left: -1,
  right: 1,
  bottom: -1,
  top: 1,
  near: 1,
  far: 20,
  position: [0, 0, 10],
  target: [0, 0, 0],
});
const dir = join(outputDir, 'bump-mapping');

const encode = (linear: number) => Math.round(255 * linearToSrgb(Math.min(1, Math.max(0, linear))));
const normalize = (v: Vec3): Vec3 => {
  const l = Math.hypot(...v);
  return [v[0] / l, v[1] / l, v[2] / l];
};
const dot = (a: Vec3, b: Vec3) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];

/** A bumpy tangent-space normal at texel (i, j): ridges along both axes. */
function bumpNormal(i: number, j: number): Vec3 {
  return normalize([0.45 * Math.sin((2 * Math.PI * i) / 8), 0.35 * Math.cos((2 * Math.PI * j) / 11), 1]);
}

/** The 8-bit normal map of `normal` (row j = v at (j + 0.5) / size) and the normals its bytes decode to. */
function normalMap(normal: (i: number, j: number) => Vec3): {
  texture: Texture;
  decoded: (i: number, j: number) => Vec3;
} {
  const data = new Uint8Array(size * size * 4);
  for (let j = 0; j < size; j++)
    for (let i = 0; i < size; i++) {
      const n = normal(i, j);
      data.set([...n.map((c) => Math.round(((c + 1) / 2) * 255)), 255], (j * size + i) * 4);
    }
  const texture = new Texture(
    { width: size, height: size, data },
    { colorSpace: 'linear', filter: 'nearest', mipmaps: false, wrap: 'clamp' },
  );
  const decoded = (i: number, j: number): Vec3 => {
    const o = (j * size + i) * 4;
    return [(data[o]! / 255) * 2 - 1, (data[o + 1]! / 255) * 2 - 1, (data[o + 2]! / 255) * 2 - 1];
  };
  return { texture, decoded };
}

/** The shaded normal for a decoded map value in the frame (t, b, n), strength s. */
function shadedNormal(m: Vec3, s: number, t: Vec3, b: Vec3, n: Vec3): Vec3 {
  const x = m[0] * s,
    y = m[1] * s,
    z = m[2];
  return normalize([t[0] * x + b[0] * y + n[0] * z, t[1] * x + b[1] * y + n[1] * z, t[2] * x + b[2] * y + n[2] * z]);
}

const kd = srgbToLinear(0.8);
const material = () => new Material({ diffuse: [0.8, 0.8, 0.8], specular: [0, 0, 0] });
const lightDirection: Vec3 = [-0.6, -0.3, -1];
const toLight = normalize([-lightDirection[0], -lightDirection[1], -lightDirection[2]]);

function render(nodes: SceneNode[]): Uint8Array {
  renderer.render(new Scene(nodes), camera);
  return device.readPixels();
}

/** Worst byte error of the red channel against `expected(i, j)` (linear), over the pixels `include` accepts. */
function worstError(
  pixels: Uint8Array,
  expected: (i: number, j: number) => number,
  include: (i: number, j: number) => boolean = () => true,
): { worst: number; where: string; count: number } {
  let worst = 0,
    where = '',
    count = 0;
  for (let j = 0; j < size; j++)
    for (let i = 0; i < size; i++) {
      if (!include(i, j)) continue;
      count++;
      const got = pixels[(j * size + i) * 4]!,
        want = encode(expected(i, j));
      if (Math.abs(got - want) > worst) {
        worst = Math.abs(got - want);
        where = `pixel (${i}, ${j}): got ${got}, want ${want}`;
      }
    }
  return { worst, where, count };
}

/** The plane's own frame: tangent +x (u), bitangent +y (v), normal +z. */
const X: Vec3 = [1, 0, 0],
  Y: Vec3 = [0, 1, 0],
  Z: Vec3 = [0, 0, 1];

describe('Bumpmap on a flat plane against the analytic bumped shading', () => {
  const map = normalMap(bumpNormal);

  for (const strength of [1, 2]) {
    test(`strength ${strength}: every pixel is kd · max(0, n_bumped · l) within 2/255`, () => {
      const pixels = render([
        new DirectionalLight({ direction: lightDirection }),
        new Shape(plane({ width: 2, height: 2 }), {
          attributes: [material(), new Bumpmap({ normalMap: map.texture, strength })],
        }),
      ]);
      writePng(join(dir, `analytic-strength-${strength}.png`), { width: size, height: size, data: pixels });
      const expected = (i: number, j: number) =>
        kd * Math.max(0, dot(shadedNormal(map.decoded(i, j), strength, X, Y, Z), toLight));
      const e = worstError(pixels, expected);
      assert.match(renderer.explain(), /BumpShader for Bumpmap/);
      const flat = worstError(
        render([
          new DirectionalLight({ direction: lightDirection }),
          new Shape(plane({ width: 2, height: 2 }), { attributes: [material()] }),
        ]),
        expected,
      );
      console.log(
        `bump strength ${strength}: max error ${e.worst}/255 over ${e.count} px${e.worst ? ` (${e.where})` : ''}; the unbumped plane is off by ${flat.worst}/255`,
      );
      assert.ok(flat.worst > 20, 'the bump pattern is too weak to tell bumped from flat');
      assert.ok(e.worst <= 2, `max error ${e.worst}/255 at ${e.where}`);
    });
  }

  test('§6.4.5: the bumps keep the mean brightness: as the normals predict, and within 5 % of the flat surface at strength 0.5', () => {
    const direction: Vec3 = [-0.5, 0, -1];
    const l = normalize([0.5, 0, 1]);
    const mean = (pixels: Uint8Array) => {
      let sum = 0;
      for (let p = 0; p < size * size; p++) sum += srgbToLinear(pixels[4 * p]! / 255);
      return sum / (size * size);
    };
    const flat = mean(
      render([
        new DirectionalLight({ direction }),
        new Shape(plane({ width: 2, height: 2 }), { attributes: [material()] }),
      ]),
    );
    for (const strength of [0.5, 1]) {
      const bumped = mean(
        render([
          new DirectionalLight({ direction }),
          new Shape(plane({ width: 2, height: 2 }), {
            attributes: [material(), new Bumpmap({ normalMap: map.texture, strength })],
          }),
        ]),
      );
      // What the normals themselves predict: tilted normals see the light at other angles, and lose some on average.
      let predicted = 0;
      for (let j = 0; j < size; j++)
        for (let i = 0; i < size; i++)
          predicted += kd * Math.max(0, dot(shadedNormal(map.decoded(i, j), strength, X, Y, Z), l));
      predicted /= size * size;
      console.log(
        `strength ${strength}: mean linear brightness ${bumped.toFixed(4)}, predicted by the normals ${predicted.toFixed(4)}, flat ${flat.toFixed(4)} (bumped / flat ${(bumped / flat).toFixed(4)})`,
      );
      assert.ok(
        Math.abs(bumped / predicted - 1) <= 0.01,
        `the shading adds ${((bumped / predicted - 1) * 100).toFixed(2)} % to what the normals predict`,
      );
      if (strength === 0.5)
        assert.ok(
          Math.abs(bumped / flat - 1) <= 0.05,
          `the bumped surface is ${((bumped / flat - 1) * 100).toFixed(2)} % off the flat one`,
        );
    }
  });

  test("a mesh without tangents gets generated ones: the same image as with the mesh's own", () => {
    const own = plane({ width: 2, height: 2 });
    const bare = new Mesh({ positions: own.positions, normals: own.normals, uvs: own.uvs, indices: own.indices });
    const bump = () => new Bumpmap({ normalMap: map.texture });
    const a = render([
      new DirectionalLight({ direction: lightDirection }),
      new Shape(own, { attributes: [material(), bump()] }),
    ]);
    const b = render([
      new DirectionalLight({ direction: lightDirection }),
      new Shape(bare, { attributes: [material(), bump()] }),
    ]);
    // Tangents but no normals: the normals are generated, the mesh's tangents kept.
    const noNormals = new Mesh({
      positions: own.positions,
      uvs: own.uvs,
      tangents: own.tangents,
      indices: own.indices,
    });
    const c = render([
      new DirectionalLight({ direction: lightDirection }),
      new Shape(noNormals, { attributes: [material(), bump()] }),
    ]);
    let worstNoNormals = 0;
    for (let k = 0; k < a.length; k++) worstNoNormals = Math.max(worstNoNormals, Math.abs(a[k]! - c[k]!));
    assert.ok(worstNoNormals <= 1, `a mesh with tangents and no normals is off by ${worstNoNormals}/255`);
    let worst = 0;
    for (let k = 0; k < a.length; k++) worst = Math.max(worst, Math.abs(a[k]! - b[k]!));
    console.log(
      `generated vs. given tangents: max difference ${worst}/255; the application's mesh still has ${bare.tangents ? 'tangents' : 'no tangents'}`,
    );
    assert.ok(worst <= 1);
    assert.equal(bare.tangents, undefined, "the renderer must not add streams to the application's mesh");
  });

  test('generated tangents follow the uvs: a quarter-turned uv layout turns the bump frame with it', () => {
    const own = plane({ width: 2, height: 2 });
    // u runs along +y and v along -x: the tangent is +y, the bitangent -x.
    const uvs = new Float32Array(own.vertexCount * 2);
    for (let v = 0; v < own.vertexCount; v++) {
      const x = own.positions[3 * v]!,
        y = own.positions[3 * v + 1]!;
      uvs.set([(y + 1) / 2, 1 - (x + 1) / 2], 2 * v);
    }
    const turned = new Mesh({ positions: own.positions, normals: own.normals, uvs, indices: own.indices });
    const pixels = render([
      new DirectionalLight({ direction: lightDirection }),
      new Shape(turned, { attributes: [material(), new Bumpmap({ normalMap: map.texture })] }),
    ]);
    // Pixel (i, j) samples texel (j, size - 1 - i).
    const e = worstError(
      pixels,
      (i, j) => kd * Math.max(0, dot(shadedNormal(map.decoded(j, size - 1 - i), 1, Y, [-1, 0, 0], Z), toLight)),
    );
    console.log(`quarter-turned uvs: max error ${e.worst}/255${e.worst ? ` (${e.where})` : ''}`);
    assert.ok(e.worst <= 2, `max error ${e.worst}/255 at ${e.where}`);
  });

  test('bad input: an sRGB normal map and a mesh without uvs are refused by name; the renderer stays usable', () => {
    const srgb = new Texture({ width: 1, height: 1, data: new Uint8Array([128, 128, 255, 255]) }, { name: 'photo' });
    assert.throws(
      () => new Bumpmap({ normalMap: srgb }),
      (e: unknown) =>
        e instanceof InvalidValueError && /normalMap: Texture "photo" has colorSpace "srgb"/.test(e.message),
    );
    const own = plane({ width: 2, height: 2 });
    const noUvs = new Mesh({ positions: own.positions, normals: own.normals, indices: own.indices, name: 'bare' });
    const shape = new Shape(noUvs, { name: 'wall', attributes: [material(), new Bumpmap({ normalMap: map.texture })] });
    assert.throws(
      () => render([new DirectionalLight({ direction: lightDirection }), shape]),
      (e: unknown) => e instanceof InvalidValueError && /Shape "wall"\.geometry: is under Bumpmap/.test(e.message),
    );
    const pixels = render([
      new DirectionalLight({ direction: lightDirection }),
      new Shape(plane({ width: 2, height: 2 }), { attributes: [material(), new Bumpmap({ normalMap: map.texture })] }),
    ]);
    const e = worstError(pixels, (i, j) => kd * Math.max(0, dot(shadedNormal(map.decoded(i, j), 1, X, Y, Z), toLight)));
    assert.ok(e.worst <= 2, `after the refusal the next frame is off by ${e.worst}/255`);
  });
});

describe('Bumpmap({ lights }) bumps only for the lights it names', () => {
  const first = normalMap(bumpNormal);
  // Another pattern, so a light lit by the wrong map shows.
  const second = normalMap((i, j) =>
    normalize([0.4 * Math.cos((2 * Math.PI * j) / 7), 0.5 * Math.sin((2 * Math.PI * i) / 5), 1]),
  );
  const a: Vec3 = [-0.6, -0.3, -1],
    b: Vec3 = [0.5, 0.4, -1];
  const towards = (d: Vec3) => normalize([-d[0], -d[1], -d[2]]);
  const flat = (): Vec3 => [0, 0, 1];
  /** kd · Σ intensity · max(0, n · l), each light with the normal its map gives (null: the smooth one). */
  const expected =
    (mapOfA: typeof first | null, mapOfB: typeof first | null) =>
    (i: number, j: number): number => {
      const n = (m: typeof first | null) => (m ? shadedNormal(m.decoded(i, j), 1, X, Y, Z) : flat());
      return kd * (0.5 * Math.max(0, dot(n(mapOfA), towards(a))) + 0.5 * Math.max(0, dot(n(mapOfB), towards(b))));
    };
  // With a shadowed light, a small caster over the plate's corner (x, y > 0.5, left out of the comparison) gives it a light pass.
  const corner = (i: number, j: number) => i >= (size * 3) / 4 && j >= (size * 3) / 4;
  const scene = (lights: DirectionalLight[], shading: Bumpmap[], shadowed?: DirectionalLight) => [
    ...lights,
    new Group([
      ...(shadowed ? [new Shadowed({ light: shadowed })] : []),
      new Shape(plane({ width: 2, height: 2 }), { name: 'plate', attributes: [material(), ...shading] }),
    ]),
    ...(shadowed
      ? [
          new Group([
            new ShadowCasting({ light: shadowed }),
            Transform.translate(0.85, 0.85, 0.2),
            new Shape(box({ size: 0.1 })),
          ]),
        ]
      : []),
  ];
  const cases = [
    {
      name: 'one Bumpmap for light A: A lit by its bumps, B by the smooth plane',
      shading: (la: DirectionalLight) => [new Bumpmap({ normalMap: first.texture, lights: [la] })],
      want: expected(first, null),
    },
    {
      name: 'a Bumpmap for B inside one for A: each light sees its own bumps',
      shading: (la: DirectionalLight, lb: DirectionalLight) => [
        new Bumpmap({ name: 'for A', normalMap: first.texture, lights: [la] }),
        new Bumpmap({ name: 'for B', normalMap: second.texture, lights: [lb] }),
      ],
      want: expected(first, second),
    },
    {
      name: 'a Bumpmap for B inside one for every light: A sees the outer bumps',
      shading: (_la: DirectionalLight, lb: DirectionalLight) => [
        new Bumpmap({ normalMap: first.texture }),
        new Bumpmap({ normalMap: second.texture, lights: [lb] }),
      ],
      want: expected(first, second),
    },
  ];
  for (const c of cases)
    for (const path of ['merged into the main pass', 'A in a light pass of its own'] as const) {
      test(`${c.name} (${path}): every pixel within 2/255 of the per-light analytic shading`, () => {
        const own = path !== 'merged into the main pass';
        const la = new DirectionalLight({
          name: 'A',
          direction: a,
          intensity: 0.5,
          ...(own ? { shadow: { technique: 'shadow-map' as const } } : {}),
        });
        const lb = new DirectionalLight({ name: 'B', direction: b, intensity: 0.5 });
        const r = new Renderer(device, { mergeShadowLookups: !own });
        try {
          r.render(new Scene(scene([la, lb], c.shading(la, lb), own ? la : undefined)), camera);
          const pixels = device.readPixels();
          if (own) assert.match(r.explain(), /shadow-light:DirectionalLight "A" \[single-light\]/);
          const away = (i: number, j: number) => !own || !corner(i, j);
          const e = worstError(pixels, c.want, away);
          const wrong = worstError(pixels, expected(first, first), away);
          console.log(
            `${c.name} (${path}): max error ${e.worst}/255 over ${e.count} px${e.worst ? ` (${e.where})` : ''}; against both lights bumped by the first map ${wrong.worst}/255`,
          );
          assert.ok(wrong.worst > 10, 'the lights are not told apart');
          assert.ok(e.worst <= 2, `max error ${e.worst}/255 at ${e.where}`);
        } finally {
          r.dispose();
        }
      });
    }

  test('three nested Bumpmaps naming lights are refused naming the shape and all three; bad light lists are named', () => {
    const la = new DirectionalLight({ direction: a }),
      lb = new DirectionalLight({ direction: b });
    const shading = [
      new Bumpmap({ name: 'one', normalMap: first.texture, lights: [la] }),
      new Bumpmap({ name: 'two', normalMap: second.texture, lights: [lb] }),
      new Bumpmap({ name: 'three', normalMap: first.texture, lights: [la] }),
    ];
    assert.throws(
      () => renderer.render(new Scene(scene([la, lb], shading)), camera),
      (e: Error) =>
        e instanceof PassPlanningError &&
        /"plate"/.test(e.message) &&
        /"one"/.test(e.message) &&
        /"three"/.test(e.message),
    );
    renderer.render(new Scene(scene([la, lb], shading.slice(1))), camera);
    assert.throws(
      () => new Bumpmap({ normalMap: first.texture, lights: [] }),
      (e: Error) => e instanceof InvalidValueError && /lights/.test(e.message),
    );
    assert.throws(
      () => new Bumpmap({ normalMap: first.texture, lights: [new AmbientLight({ name: 'sky' })] as never }),
      (e: Error) => e instanceof InvalidValueError && /lights/.test(e.message) && /sky/.test(e.message),
    );
  });
});

test('scene file: a bumpmap with its normal map saves and loads to the same scene, and a missing map is named', () => {
  const json = {
    children: [
      {
        type: 'shape',
        geometry: { type: 'plane', width: 2 },
        attributes: [
          {
            type: 'bumpmap',
            strength: 1.5,
            normalMap: { width: 1, height: 1, data: [128, 200, 230, 255], colorSpace: 'linear', filter: 'nearest' },
          },
        ],
      },
    ],
  };
  const first = loadScene(json);
  const saved = saveScene(first.scene);
  assert.deepEqual(saveScene(loadScene(JSON.parse(JSON.stringify(saved))).scene), saved);
  const bump = (first.scene.children[0] as Shape).attributes[0];
  assert.ok(bump instanceof Bumpmap && bump.strength === 1.5 && bump.normalMap.colorSpace === 'linear');
  assert.throws(
    () => loadScene({ children: [{ type: 'bumpmap' }] }),
    (e: unknown) => e instanceof SceneFileError && /scene\.children\[0\]\.normalMap: missing/.test(e.message),
  );
  assert.throws(
    () => loadScene({ children: [{ type: 'bumpmap', normalMap: { width: 1, height: 1, data: [1, 2, 3, 4] } }] }),
    /colorSpace "srgb"; a normal map holds data/,
  );
  // A light list names lights by id, saves as ids and loads to the same lights.
  const lit = loadScene({
    children: [
      { type: 'directional-light', id: 'sun', direction: [0, -1, 0] },
      { type: 'ambient-light', id: 'sky' },
      {
        type: 'shape',
        geometry: { type: 'plane', width: 2 },
        attributes: [
          {
            type: 'bumpmap',
            lights: ['sun'],
            normalMap: { width: 1, height: 1, data: [128, 200, 230, 255], colorSpace: 'linear' },
          },
        ],
      },
    ],
  });
  const litBump = (lit.scene.children[2] as Shape).attributes[0] as Bumpmap;
  assert.deepEqual(litBump.lights, [lit.scene.children[0]]);
  const litSaved = saveScene(lit.scene);
  assert.deepEqual(saveScene(loadScene(JSON.parse(JSON.stringify(litSaved))).scene), litSaved);
  assert.match(JSON.stringify(litSaved), /"lights":\["[^"]+"\]/);
  assert.throws(
    () =>
      loadScene({
        children: [
          { type: 'ambient-light', id: 'sky' },
          {
            type: 'bumpmap',
            lights: ['sky'],
            normalMap: { width: 1, height: 1, data: [1, 2, 3, 4], colorSpace: 'linear' },
          },
        ],
      }),
    (e: unknown) => e instanceof SceneFileError && /children\[1\]\.lights\[0\]: expected a directional/.test(e.message),
  );
});

describe('shadows fall on bump-mapped geometry', () => {
  const map = normalMap(bumpNormal);
  // A slab at height 0.5–0.6 over x ∈ [-0.9, -0.4], |y| ≤ 0.4, lit along (1, 0, -1):
  // its shadow on z = 0 covers x ∈ [-0.4, 0.2], |y| ≤ 0.4 (a point at height h moves by h).
  // The perspective camera (for volumes) sees z = 0 exactly as the orthographic one does.
  const sun: Vec3 = [1, 0, -1];
  const worldOf = (k: number) => -1 + (k + 0.5) * (2 / size);
  const px = 2 / size;
  const inShadow = (x: number, y: number, margin: number) =>
    x > -0.4 + margin && x < 0.2 - margin && Math.abs(y) < 0.4 - margin;
  const onSlab = (x: number, y: number, margin: number) =>
    x > -0.9 - margin && x < -0.4 + margin && Math.abs(y) < 0.4 + margin;
  const cases = [
    { name: 'shadow map merged into the main pass', technique: 'shadow-map' as const, merge: true },
    { name: 'shadow map in a single-light pass', technique: 'shadow-map' as const, merge: false },
    { name: 'shadow volume in a single-light pass', technique: 'shadow-volume' as const, merge: true },
  ];
  for (const c of cases) {
    test(`${c.name}: dark in the shadow, bumped light outside it`, () => {
      const light = new DirectionalLight({ direction: sun, shadow: { technique: c.technique, mapSize: 1024 } });
      const r = new Renderer(device, { mergeShadowLookups: c.merge });
      const slab = new Group([
        Transform.translate(-0.65, 0, 0.55),
        new ShadowCasting({ light }),
        new Shape(box({ width: 0.5, height: 0.8, depth: 0.1 }), {
          attributes: [new Material({ diffuse: [0, 0, 0], specular: [0, 0, 0] })],
        }),
      ]);
      const floor = new Group([
        new Shadowed({ light }),
        new Shape(plane({ width: 2, height: 2 }), {
          attributes: [material(), new Bumpmap({ normalMap: map.texture })],
        }),
      ]);
      const perspective = new PerspectiveCamera({
        fovY: 2 * Math.atan(1 / 10),
        near: 1,
        far: 20,
        position: [0, 0, 10],
        target: [0, 0, 0],
      });
      r.render(
        new Scene([new AmbientLight({ intensity: 0.1 }), light, slab, floor]),
        c.technique === 'shadow-volume' ? perspective : camera,
      );
      const pixels = device.readPixels();
      writePng(join(dir, `shadow-${c.technique}-${c.merge ? 'merged' : 'separate'}.png`), {
        width: size,
        height: size,
        data: pixels,
      });
      const l = normalize([-sun[0], -sun[1], -sun[2]]);
      const shade = (i: number, j: number) =>
        kd * (0.1 + Math.max(0, dot(shadedNormal(map.decoded(i, j), 1, X, Y, Z), l)));
      // The slab looks a little larger in perspective: 3 px of margin around it there.
      const slabMargin = (c.technique === 'shadow-volume' ? 3 : 2) * px;
      const lit = worstError(
        pixels,
        shade,
        (i, j) => !inShadow(worldOf(i), worldOf(j), -2 * px) && !onSlab(worldOf(i), worldOf(j), slabMargin),
      );
      const shadowed = worstError(
        pixels,
        () => kd * 0.1,
        (i, j) => inShadow(worldOf(i), worldOf(j), 2 * px) && !onSlab(worldOf(i), worldOf(j), slabMargin),
      );
      console.log(
        `${c.name}: shadowed ${shadowed.count} px off by ≤ ${shadowed.worst}/255; lit ${lit.count} px off the bumped shading by ≤ ${lit.worst}/255`,
      );
      assert.ok(shadowed.count >= 30, 'the shadow covers too few pixels to prove anything');
      assert.ok(shadowed.worst <= 2, `in the shadow: ${shadowed.where}`);
      assert.ok(lit.count > 300 && lit.worst <= 2, `outside the shadow: ${lit.where}`);
      assert.match(r.explain(), /BumpShader for Bumpmap/);
      r.dispose();
    });
  }
});

describe('mirrors reflect along the bumped normal', () => {
  const mirrorSize = 192;
  const mirrorDevice = createHeadlessDevice(mirrorSize, mirrorSize);
  after(() => mirrorDevice.dispose());
  const background = [0.02, 0.02, 0.02, 1] as const;
  const decode = (pixels: Uint8Array, count: number): Int32Array => decodePaletteIds(pixels, count, background);
  const piece = (mesh: Mesh, name: string, ...place: SceneNode[]) =>
    new Group([
      ...place,
      new Shape(mesh, { name, attributes: [new Material({ diffuse: [0, 0, 0], specular: [0, 0, 0] })] }),
    ]);
  const pieces = () => [
    piece(plane({ width: 12, height: 12 }), 'floor', Transform.rotate(-Math.PI / 2, [1, 0, 0])),
    piece(box(), 'box', Transform.translate(0, 0.5, 0)),
    piece(sphere({ radius: 0.5 }), 'ball', Transform.translate(1.5, 1.2, 1)),
    piece(torus({ radius: 0.5, tube: 0.18 }), 'ring', Transform.translate(-1.6, 0.7, 0.8)),
    piece(cylinder({ radius: 0.2, height: 2 }), 'post', Transform.translate(-0.6, 1, 2)),
  ];
  const view = new PerspectiveCamera({ fovY: 0.8, near: 0.1, far: 50, position: [3, 3, 6], target: [0, 1, 0] });
  const tilt = 0.06;
  const uniformMap = (n: Vec3) => normalMap(() => n).texture;

  /** Renders the wall mirror (flat, bumped or really tilted) and returns its ids with the scene's tracer. */
  function mirrorScene(
    extra: SceneNode[],
    mirrorPlace: SceneNode[],
    technique: 'auto' | 'stencil' | 'texture' | 'environment',
  ): { ids: Int32Array; scene: Scene; explain: string; pixels: Uint8Array } {
    const mirror =
      technique === 'environment'
        ? new EnvironmentMirror({ brightness: 1, size: 256 })
        : new PlanarMirror({ brightness: 1, technique });
    const scene = new Scene(
      [
        new Mirrored({ mirror }),
        ...pieces(),
        new Group([
          Transform.translate(0, 1.5, -2),
          ...mirrorPlace,
          mirror,
          ...extra,
          piece(plane({ width: 6, height: 3 }), 'mirror'),
        ]),
      ],
      { background: [...background] },
    );
    const tracer = new ReferenceRayTracer(scene);
    for (const instance of tracer.triangles.instances) {
      const m = instance.shape.attributes.find((a): a is Material => a instanceof Material)!;
      m.emissive = paletteColor(instance.id).map((v) => v / 255) as Vec3;
    }
    const count = tracer.instanceCount;
    tracer.dispose();
    const r = new Renderer(mirrorDevice);
    r.render(scene, view);
    const pixels = mirrorDevice.readPixels();
    const explain = r.explain();
    r.dispose();
    return { ids: decode(pixels, count), scene, explain, pixels };
  }

  function reference(scene: Scene): Int32Array {
    const tracer = new ReferenceRayTracer(scene);
    const mirrorId = tracer.triangles.instances.find((i) => i.shape.name === 'mirror')!.id;
    const ids = mirrorImage(tracer, tracer.render(view, mirrorSize, mirrorSize), {
      isMirror: (i) => (i === mirrorId ? 'planar' : false),
      visibleInMirror: (i) => i !== mirrorId,
    });
    tracer.dispose();
    return ids;
  }

  test('strength 0 reflects exactly like the unbumped texture mirror', () => {
    const map = uniformMap(normalize([0, Math.sin(tilt), Math.cos(tilt)]));
    const flat = mirrorScene([], [], 'texture');
    const zero = mirrorScene([new Bumpmap({ normalMap: map, strength: 0 })], [], 'auto');
    let differ = 0;
    for (let p = 0; p < flat.ids.length; p++) if (flat.ids[p] !== zero.ids[p]) differ++;
    console.log(
      `bumped mirror, strength 0: ${differ} of ${flat.ids.length} px differ from the unbumped texture mirror`,
    );
    assert.match(zero.explain, /TextureMirrorTechnique/);
    assert.match(zero.explain, /bump-mapped, and only a texture reflection follows bumped normals/);
    assert.ok(differ <= flat.ids.length * 0.001, `${differ} px differ`);
  });

  test(`a uniformly tilted normal map reflects like a mirror tilted by ${tilt} rad`, () => {
    const map = uniformMap(normalize([0, Math.sin(tilt), Math.cos(tilt)]));
    // Tilting the normal +z towards +y is a turn about -x.
    const tilted = mirrorScene([], [Transform.rotate(-tilt, [1, 0, 0])], 'stencil');
    const truth = reference(tilted.scene);
    const flatTruth = reference(mirrorScene([], [], 'stencil').scene);
    const bumped = mirrorScene([new Bumpmap({ normalMap: map })], [], 'auto');
    const flat = mirrorScene([], [], 'texture');
    writePng(join(dir, 'mirror-bumped-tilt.png'), { width: mirrorSize, height: mirrorSize, data: bumped.pixels });
    writePng(join(dir, 'mirror-really-tilted.png'), { width: mirrorSize, height: mirrorSize, data: tilted.pixels });
    // Compared where both the flat and the tilted mirror are seen.
    const both = (p: number) => truth[p] !== NOT_A_MIRROR && flatTruth[p] !== NOT_A_MIRROR;
    const only = (ids: Int32Array) => Int32Array.from(ids, (id, p) => (both(p) ? id : NOT_A_MIRROR));
    const target = only(truth);
    const region = target.filter((v) => v !== NOT_A_MIRROR).length;
    const bumpedOff = compareLabels(only(bumped.ids), target, mirrorSize, mirrorSize, 1).outside.mismatched / region;
    const flatOff = compareLabels(only(flat.ids), target, mirrorSize, mirrorSize, 1).outside.mismatched / region;
    console.log(
      `against the really tilted mirror (${region} px): bumped flat mirror ${(bumpedOff * 100).toFixed(2)} % differ, unbumped ${(flatOff * 100).toFixed(2)} %`,
    );
    assert.ok(flatOff > 0.05, 'the tilt is too small to tell');
    assert.ok(bumpedOff < flatOff * 0.5, "the bumped reflection does not move towards the tilted mirror's");
  });

  test('an environment mirror looks its cube up along the bumped normal: a tilted map matches a tilted reflector', () => {
    const map = uniformMap(normalize([0, Math.sin(3 * tilt), Math.cos(3 * tilt)]));
    const tilted = mirrorScene([], [Transform.rotate(-3 * tilt, [1, 0, 0])], 'environment');
    const bumped = mirrorScene([new Bumpmap({ normalMap: map })], [], 'environment');
    const flat = mirrorScene([], [], 'environment');
    // Compared where both the flat and the tilted reflector are seen (ray-traced outlines).
    const truth = reference(tilted.scene),
      flatTruth = reference(flat.scene);
    let region = 0,
      bumpedOff = 0,
      flatOff = 0;
    for (let p = 0; p < truth.length; p++) {
      if (truth[p] === NOT_A_MIRROR || flatTruth[p] === NOT_A_MIRROR) continue;
      region++;
      if (bumped.ids[p] !== tilted.ids[p]) bumpedOff++;
      if (flat.ids[p] !== tilted.ids[p]) flatOff++;
    }
    console.log(
      `environment mirror vs. the tilted reflector (${region} px): bumped ${((100 * bumpedOff) / region).toFixed(2)} % differ, unbumped ${((100 * flatOff) / region).toFixed(2)} %`,
    );
    assert.match(bumped.explain, /EnvironmentMirrorTechnique/);
    assert.ok(flatOff / region > 0.05, 'the tilt is too small to tell');
    assert.ok(
      bumpedOff / region < 0.03,
      `${((100 * bumpedOff) / region).toFixed(2)} % of the reflector's pixels differ from the tilted one`,
    );
  });

  test('a stencil mirror asked to follow bumped normals is refused, naming both attributes', () => {
    const map = uniformMap([0, 0, 1]);
    assert.throws(
      () => mirrorScene([new Bumpmap({ normalMap: map })], [], 'stencil'),
      (e: unknown) =>
        e instanceof PassPlanningError && /PlanarMirror.*stencil technique.*under Bumpmap/.test(e.message),
    );
  });
});
