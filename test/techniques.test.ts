import assert from 'node:assert/strict';
import { after, describe, test } from 'node:test';
import { ShaderCompileError } from '../src/gl/errors.js';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { OrthographicCamera, PerspectiveCamera } from '../src/scene/camera.js';
import { linearToSrgb, srgbToLinear } from '../src/scene/color.js';
import { box, plane, sphere } from '../src/scene/generators.js';
import { GreyscaleFilter, SepiaFilter } from '../src/scene/global-effects.js';
import { Group } from '../src/scene/group.js';
import { AmbientLight, DirectionalLight, PointLight, type Light } from '../src/scene/light.js';
import { Material } from '../src/scene/material.js';
import { Scene } from '../src/scene/scene.js';
import { Shape } from '../src/scene/shape.js';
import { Silhouette } from '../src/scene/silhouette.js';
import { Transform } from '../src/scene/transform.js';
import { composeProgram } from '../src/shaders/composer.js';
import { compileComposed } from '../src/shaders/program-cache.js';
import { color, depth } from '../src/techniques/core/pass-declaration.js';
import { StencilBudgetError } from '../src/techniques/core/pass-planner.js';
import { Renderer } from '../src/renderer.js';
import { RenderTarget } from '../src/gl/framebuffer.js';
import { Technique, type TechniqueFrame } from '../src/techniques/core/technique.js';
import { compareImages } from './helpers/image-compare.js';
import { ReferenceRayTracer } from './reference/ray-tracer.js';

const size = 64;
const device = createHeadlessDevice(size, size);
after(() => device.dispose());
const ortho = new OrthographicCamera({
  left: -1,
  right: 1,
  bottom: -1,
  top: 1,
  near: 1,
  far: 20,
  position: [0, 0, 10],
  target: [0, 0, 0],
});
const encode = (linear: number) => Math.round(255 * linearToSrgb(Math.min(1, Math.max(0, linear))));
const pixel = (pixels: Uint8Array, i: number, j: number) => [
  ...pixels.subarray((j * size + i) * 4, (j * size + i) * 4 + 3),
];

/** An unlit quad in z = `z` of linear colour `emissive` (sRGB given) and `alpha`. */
function quad(z: number, emissive: [number, number, number], alpha = 1, width = 1.2): Group {
  return new Group([
    Transform.translate(0, 0, z),
    new Shape(plane({ width, height: width }), {
      material: { diffuse: [0, 0, 0], specular: [0, 0, 0], emissive, alpha },
    }),
  ]);
}

function litScene(extra: Array<Scene['children'][number]> = []): Scene {
  return new Scene(
    [
      new AmbientLight({ intensity: 0.1 }),
      new DirectionalLight({ name: 'sun', direction: [-0.5, -1, -0.6], intensity: 1.1 }),
      new PointLight({ name: 'lamp', position: [1.5, 1.5, 2], intensity: 4, color: [0.5, 0.7, 1] }),
      new Shape(sphere({ radius: 0.6, widthSegments: 40, heightSegments: 20 }), {
        material: { diffuse: [0.8, 0.3, 0.2], shininess: 40 },
      }),
      Transform.translate(0.9, -0.4, 0.2),
      new Shape(box({ size: 0.5 }), { material: { diffuse: [0.2, 0.6, 0.9] } }),
      new Shape(box({ size: 0.3 }), { material: new Material({ diffuse: [0.3, 0.8, 0.3], doubleSided: true }) }),
      ...extra,
    ],
    { background: [0.05, 0.05, 0.08, 1] },
  );
}

describe('leaving out what the scene does not need', () => {
  test('a scene without effect attributes runs exactly one main pass and one program per material feature set', () => {
    const renderer = new Renderer(device);
    renderer.render(litScene(), ortho);
    console.log(renderer.explain());
    assert.equal(renderer.stats.passes, 1, 'only the main pass');
    assert.equal(renderer.stats.globalPasses, 0, 'drawn into the canvas directly: no frame target to copy');
    // Two standard feature sets (single- and double-sided), no copy program.
    assert.equal(renderer.stats.programs, 2);
    assert.equal(renderer.stats.drawCalls, 3);
    assert.match(renderer.explain(), /frame: draws into the canvas directly/);
    assert.match(renderer.explain(), /^1\. main \[full-shading\] by MainTechnique/m);
    assert.match(renderer.explain(), /left out: TransparencyTechnique \(no shape has material alpha < 1\)/);
    assert.match(renderer.explain(), /left out: SilhouetteTechnique/);
    renderer.dispose();
    assert.equal(device.resources.count(), 0, 'dispose frees every program, buffer and target');
  });

  test('adding a Silhouette adds exactly its two passes and one program', () => {
    const renderer = new Renderer(device);
    renderer.render(litScene([new Silhouette({ color: [1, 0.5, 0] }), new Shape(box({ size: 0.2 }))]), ortho);
    const names = [...renderer.explain().matchAll(/^\d+\. (\S+) /gm)].map((m) => m[1]);
    assert.deepEqual(names, ['main', 'silhouette:mark', 'silhouette:outline']);
    assert.equal(renderer.stats.passes, 3);
    assert.equal(renderer.stats.programs, 3, 'the outline program joins the two standard ones');
    renderer.dispose();
  });
});

describe('sorted transparency (§3.3.1)', () => {
  test('transparent quads blend back to front in linear light, whatever their order in the scene', () => {
    const renderer = new Renderer(device);
    const red: [number, number, number] = [0.9, 0.1, 0.1];
    const green: [number, number, number] = [0.1, 0.8, 0.2];
    const blue: [number, number, number] = [0.2, 0.3, 0.9];
    // Near quad listed first: drawing in scene order would blend it under the far one.
    const scene = new Scene([quad(2, blue, 0.5), quad(1, green, 0.4), quad(0, red, 1, 2.5)], {
      background: [0, 0, 0, 1],
    });
    renderer.render(scene, ortho);
    const pixels = device.readPixels();
    const expected = [0, 1, 2].map((c) => {
      let v = srgbToLinear(red[c]!);
      v = 0.4 * srgbToLinear(green[c]!) + 0.6 * v;
      v = 0.5 * srgbToLinear(blue[c]!) + 0.5 * v;
      return encode(v);
    });
    const got = pixel(pixels, size / 2, size / 2);
    console.log(`transparency: centre ${got.join(',')}, expected ${expected.join(',')}`);
    for (let c = 0; c < 3; c++)
      assert.ok(Math.abs(got[c]! - expected[c]!) <= 1, `channel ${c}: ${got[c]} vs ${expected[c]}`);
    assert.match(
      renderer.explain(),
      /transparency \[full-shading\] by TransparencyTechnique for Material alpha < 1: 2 shape instances have material alpha < 1/,
    );
    assert.match(renderer.explain(), /1\. main .*\n.*drew 1 shape, filtered 2/);
    renderer.dispose();
  });
});

/** Renders `scene`, then compares the outline-coloured pixels with the band of `width` px around the ray-traced silhouette. */
function outlineAgainstReference(
  name: string,
  scene: Scene,
  camera: OrthographicCamera | PerspectiveCamera,
  width: number,
): void {
  const renderer = new Renderer(device);
  renderer.render(scene, camera);
  const pixels = device.readPixels();
  const ids = new ReferenceRayTracer(scene).render(camera, size, size).ids;
  const covered: Array<[number, number]> = [];
  for (let j = 0; j < size; j++) for (let i = 0; i < size; i++) if (ids[j * size + i]! >= 0) covered.push([i, j]);
  let outlinePixels = 0,
    expectedPixels = 0,
    mismatched = 0,
    band = 0;
  for (let j = 0; j < size; j++) {
    for (let i = 0; i < size; i++) {
      let d = Infinity;
      for (const [x, y] of covered) d = Math.min(d, Math.hypot(x - i, y - j));
      const expected = d > 0 && d <= width;
      const [r, g, b] = pixel(pixels, i, j);
      const isOutline = r! > 200 && g! > 100 && g! < 220 && b! < 40;
      if (isOutline) outlinePixels++;
      if (expected) expectedPixels++;
      // Rasterised and ray-traced edges may differ by a pixel on both sides of the band.
      if (d <= 1.5 || Math.abs(d - width) <= 1) {
        band++;
        continue;
      }
      if (expected !== isOutline) mismatched++;
    }
  }
  const fraction = mismatched / (size * size - band);
  console.log(
    `${name}: ${outlinePixels} outline pixels (${expectedPixels} expected); ${mismatched} mismatched outside a ±1 px band (${(100 * fraction).toFixed(2)} % of ${size * size - band})`,
  );
  assert.ok(outlinePixels > 0.6 * expectedPixels, 'an outline of about the expected area is drawn');
  assert.ok(fraction <= 0.005, `outline mismatch ${(100 * fraction).toFixed(2)} %`);
  renderer.dispose();
}

describe('double-sided transparency', () => {
  test('a double-sided transparent shape shows its back faces through its front faces', () => {
    const renderer = new Renderer(device);
    const glass: [number, number, number] = [0.2, 0.3, 0.9];
    const kd: [number, number, number] = [0.9, 0.8, 0.1];
    // A lamp at the sphere's centre lights the inside: at the image centre the back face
    // (normal turned to the viewer, facing the lamp) is lit, the front face is not. So
    // back-then-front and front-then-back give different colours.
    const scene = new Scene(
      [
        new PointLight({ position: [0, 0, 0], intensity: 0.64 }),
        quad(-2, [0.9, 0.1, 0.1], 1, 2.5),
        // Turned so that its triangles at the image centre come front first: drawing both
        // faces in one go would blend them in the wrong order here.
        Transform.rotate(Math.PI, [0, 1, 0]),
        new Shape(sphere({ radius: 0.8, widthSegments: 48, heightSegments: 24 }), {
          material: { diffuse: kd, specular: [0, 0, 0], emissive: glass, alpha: 0.4, doubleSided: true },
        }),
      ],
      { background: [0, 0, 0, 1] },
    );
    renderer.render(scene, ortho);
    const centre = pixel(device.readPixels(), size / 2, size / 2);
    const over = (front: number[], behind: number[]) => front.map((f, c) => 0.4 * f + 0.6 * behind[c]!);
    const bg = [0.9, 0.1, 0.1].map(srgbToLinear);
    const front = glass.map(srgbToLinear);
    const back = glass.map((g, c) => srgbToLinear(g) + srgbToLinear(kd[c]!));
    const expected = over(front, over(back, bg)).map(encode);
    const wrongOrder = over(back, over(front, bg)).map(encode);
    console.log(
      `double-sided glass: centre ${centre.join(',')}, expected ${expected.join(',')} (back then front; front then back would give ${wrongOrder.join(',')})`,
    );
    for (let c = 0; c < 3; c++) assert.ok(Math.abs(centre[c]! - expected[c]!) <= 1, `channel ${c}`);
    renderer.dispose();
  });
});

describe('alpha against a transparent background', () => {
  test('a half-transparent quad over a clear background gives premultiplied canvas pixels', () => {
    const renderer = new Renderer(device);
    const red: [number, number, number] = [0.9, 0.2, 0.1];
    renderer.render(new Scene([quad(0, red, 0.5, 2.5)], { background: [0, 0, 0, 0] }), ortho);
    const p = [...device.readPixels().subarray(0, 4)];
    // The canvas takes premultiplied sRGB: the encoded colour times its alpha.
    const expected = [...red.map((c) => Math.round(255 * c * 0.5)), 128];
    console.log(`premultiplied: ${p.join(',')} expected ${expected.join(',')}`);
    for (let c = 0; c < 4; c++)
      assert.ok(Math.abs(p[c]! - expected[c]!) <= 1, `channel ${c}: ${p[c]} vs ${expected[c]}`);
    renderer.dispose();
  });
});

describe('silhouette highlighting (§5.3)', () => {
  const outlined = (mesh: Shape['geometry'], width: number, ...place: Transform[]) =>
    new Scene(
      [
        new AmbientLight({ intensity: 0.3 }),
        new Silhouette({ color: [1, 0.5, 0], width }),
        ...place,
        new Shape(mesh, { material: { diffuse: [0.2, 0.2, 0.8], doubleSided: true } }),
      ],
      { background: [0, 0, 0, 1] },
    );

  test('a sphere: the outline covers the band of its width around the ray-traced silhouette', () => {
    outlineAgainstReference(
      'silhouette sphere',
      outlined(sphere({ radius: 0.45, widthSegments: 64, heightSegments: 32 }), 3),
      ortho,
      3,
    );
  });

  test('a flat facet facing the camera, in perspective: the outline still surrounds it', () => {
    const camera = new PerspectiveCamera({ fovY: 0.9, near: 0.5, far: 20, position: [0, 0, 3], target: [0, 0, 0] });
    outlineAgainstReference('silhouette facet', outlined(plane({ width: 1.2, height: 0.8 }), 2.5), camera, 2.5);
  });

  test('a box seen at an angle, in perspective', () => {
    const camera = new PerspectiveCamera({ fovY: 0.9, near: 0.5, far: 20, position: [1.5, 1.2, 3], target: [0, 0, 0] });
    outlineAgainstReference('silhouette box', outlined(box({ size: 0.9 }), 2), camera, 2);
  });

  test('into a target without stencil the Silhouette is refused, naming it, not drawn wrong', () => {
    const renderer = new Renderer(device);
    const target = new RenderTarget(device, {
      width: size,
      height: size,
      color: ['srgba8'],
      depth: { format: 'depth32f' },
    });
    assert.throws(
      () => renderer.render(outlined(box(), 2), ortho, { target }),
      (e: Error) =>
        e instanceof StencilBudgetError && /SilhouetteTechnique for Silhouette needs 1 stencil bit/.test(e.message),
    );
    assert.equal(device.state.depth, 0, 'the refusal leaves no render state pushed');
    renderer.render(litScene(), ortho, { target });
    target.dispose();
    renderer.dispose();
  });
});

describe('post-processing filters (§3.6)', () => {
  const renderer = new Renderer(device);
  after(() => renderer.dispose());

  for (const [Filter, matrix] of [
    [
      GreyscaleFilter,
      [
        [0.2126, 0.7152, 0.0722],
        [0.2126, 0.7152, 0.0722],
        [0.2126, 0.7152, 0.0722],
      ],
    ],
    [
      SepiaFilter,
      [
        [0.393, 0.769, 0.189],
        [0.349, 0.686, 0.168],
        [0.272, 0.534, 0.131],
      ],
    ],
  ] as const) {
    test(`${Filter.name} equals its colour matrix applied to the unfiltered frame in linear light`, () => {
      const scene = litScene();
      renderer.render(scene, ortho);
      const plain = device.readPixels();
      scene.effects = [new Filter({ amount: 0.8 })];
      renderer.render(scene, ortho);
      const filtered = device.readPixels();
      const expected = new Uint8Array(plain.length);
      for (let p = 0; p < plain.length; p += 4) {
        const lin = [0, 1, 2].map((c) => srgbToLinear(plain[p + c]! / 255));
        for (let c = 0; c < 3; c++) {
          const m = matrix[c]!;
          const f = Math.min(1, m[0]! * lin[0]! + m[1]! * lin[1]! + m[2]! * lin[2]!);
          expected[p + c] = encode(lin[c]! + 0.8 * (f - lin[c]!));
        }
        expected[p + 3] = 255;
      }
      compareImages(
        { width: size, height: size, data: filtered },
        { width: size, height: size, data: expected },
        { name: `${Filter.name}-vs-cpu`, threshold: 0.02, includeAA: true, maxRmse: 0.6 },
      );
      assert.equal(renderer.stats.globalPasses, 2, 'the filter and the copy to the canvas');
    });
  }
});

describe('global effects into offscreen targets', () => {
  test('a filter into a target of another size fills the whole target', () => {
    const renderer = new Renderer(device);
    const target = new RenderTarget(device, { width: 2 * size, height: size / 2, color: ['srgba8'] });
    const scene = litScene();
    scene.background = [0.4, 0.2, 0.1, 1];
    scene.effects = [new GreyscaleFilter()];
    renderer.render(scene, ortho, { target });
    const { gl } = device;
    gl.bindFramebuffer(gl.FRAMEBUFFER, target.handle);
    const corner = new Uint8Array(4);
    gl.readPixels(2 * size - 1, size / 2 - 1, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, corner);
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    const grey = encode(0.2126 * srgbToLinear(0.4) + 0.7152 * srgbToLinear(0.2) + 0.0722 * srgbToLinear(0.1));
    console.log(`far corner of a ${2 * size}x${size / 2} target: ${[...corner].join(',')}, expected grey ${grey}`);
    assert.ok(
      [0, 1, 2].every((c) => Math.abs(corner[c]! - grey) <= 1),
      'the far corner holds the grey background',
    );
    target.dispose();
    renderer.dispose();
  });

  test('a float target keeps linear light with and without a filter', () => {
    const renderer = new Renderer(device);
    const target = new RenderTarget(device, { width: size, height: size, color: ['rgba16f'] });
    const read = () => {
      const { gl } = device;
      gl.bindFramebuffer(gl.FRAMEBUFFER, target.handle);
      const out = new Float32Array(4);
      gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.FLOAT, out);
      gl.bindFramebuffer(gl.FRAMEBUFFER, null);
      return out[0]!;
    };
    const scene = new Scene([], { background: [0.5, 0.5, 0.5, 1] });
    renderer.render(scene, ortho, { target });
    const plain = read();
    scene.effects = [new GreyscaleFilter({ amount: 0 })];
    renderer.render(scene, ortho, { target });
    const filtered = read();
    console.log(
      `float target: ${plain.toFixed(4)} plain, ${filtered.toFixed(4)} through a filter, linear(0.5) = ${srgbToLinear(0.5).toFixed(4)}`,
    );
    assert.ok(Math.abs(plain - srgbToLinear(0.5)) < 2e-3);
    assert.ok(Math.abs(filtered - srgbToLinear(0.5)) < 4e-3, 'the filter chain ends in linear light too');
    target.dispose();
    renderer.dispose();
  });
});

describe('effects combine', () => {
  test('transparency + silhouette + grey-scale: the plan, and the image against its references', () => {
    const renderer = new Renderer(device);
    const scene = new Scene(
      [
        new AmbientLight({ intensity: 0.2 }),
        new DirectionalLight({ direction: [0, 0, -1] }),
        quad(-1, [0.9, 0.2, 0.1], 1, 2.5),
        new Group([
          new Silhouette({ color: [0, 1, 0], width: 2 }),
          Transform.translate(-0.4, 0.3, 0),
          new Shape(sphere({ radius: 0.3 })),
        ]),
        quad(1, [0.1, 0.2, 0.9], 0.5, 0.8),
      ],
      { background: [0, 0, 0, 1] },
    );
    renderer.render(scene, ortho);
    const coloured = device.readPixels();
    scene.effects = [new GreyscaleFilter()];
    renderer.render(scene, ortho);
    const grey = device.readPixels();
    const explain = renderer.explain();
    console.log(explain);
    const lines = explain
      .split('\n')
      .filter((l) => /^(\d+|G\d+)\. /.test(l))
      .map((l) => l.replace(/:.*$/, ''));
    assert.deepEqual(
      lines,
      [
        '1. main [full-shading] by MainTechnique with TransparencyTechnique for Material alpha < 1',
        '2. transparency [full-shading] by TransparencyTechnique for Material alpha < 1',
        '3. silhouette',
        '4. silhouette',
        'G1. filter',
        'G2. present by MultiSceneRenderer',
      ].map((l) => l.replace(/:.*$/, '')),
    );
    assert.match(
      explain,
      /^3\. silhouette:mark \[non-shading\] by SilhouetteTechnique for Silhouette: marks 1 shape instance under a Silhouette$/m,
    );
    assert.match(explain, /^4\. silhouette:outline \[non-shading\] by SilhouetteTechnique for Silhouette: outlines/m);
    assert.match(explain, /^stencil: "silhouette" bits 0x01$/m);
    // The coloured frame against hand values: at the centre the half-transparent blue quad over the unlit red one.
    const centre = pixel(coloured, size / 2, size / 2);
    const blend = [0, 1, 2].map((c) =>
      encode(0.5 * srgbToLinear([0.1, 0.2, 0.9][c]!) + 0.5 * srgbToLinear([0.9, 0.2, 0.1][c]!)),
    );
    console.log(`combined centre: ${centre.join(',')}, expected ${blend.join(',')}`);
    for (let c = 0; c < 3; c++) assert.ok(Math.abs(centre[c]! - blend[c]!) <= 1, `centre channel ${c}`);
    // The outline is drawn over the blended quad (overlay comes last): pure green in the coloured frame.
    let outline = 0;
    for (let p = 0; p < coloured.length; p += 4)
      if (coloured[p + 1]! > 250 && coloured[p]! < 5 && coloured[p + 2]! < 5) outline++;
    assert.ok(outline > 40, `outline pixels over everything: ${outline}`);
    // Grey-scale of the combined frame equals the CPU grey-scale of the coloured one.
    const expected = new Uint8Array(coloured.length);
    for (let p = 0; p < coloured.length; p += 4) {
      const y =
        0.2126 * srgbToLinear(coloured[p]! / 255) +
        0.7152 * srgbToLinear(coloured[p + 1]! / 255) +
        0.0722 * srgbToLinear(coloured[p + 2]! / 255);
      expected.fill(encode(y), p, p + 3);
      expected[p + 3] = 255;
    }
    compareImages(
      { width: size, height: size, data: grey },
      { width: size, height: size, data: expected },
      { name: 'combined-greyscale-vs-cpu', threshold: 0.02, includeAA: true, maxRmse: 0.6 },
    );
    renderer.dispose();
  });
});

describe('single-light passes', () => {
  test('a light taken out of the main pass and added in its own pass gives the same image', () => {
    const scene = litScene();
    const plain = new Renderer(device);
    plain.render(scene, ortho);
    const reference = device.readPixels();
    plain.dispose();
    let lamp: Light | undefined;
    for (const node of scene.children) if (node instanceof PointLight) lamp = node;
    /** Claims the lamp, as a shadow technique will, and adds its light additively. */
    class LampPass extends Technique {
      constructor(private readonly claimed: Set<Light>) {
        super();
      }
      get label() {
        return 'LampPass for PointLight "lamp"';
      }
      override start(frame: TechniqueFrame) {
        this.claimed.add(lamp!);
        frame.requestPass({
          name: 'light:lamp',
          type: 'single-light',
          light: lamp!,
          reads: [depth()],
          writes: [color('add')],
          reason: 'adds the lamp',
        });
      }
      override preparePass() {
        device.state.push({
          blend: { enabled: true, func: ['one', 'one', 'one', 'one'] },
          depth: { func: 'equal', write: false },
        });
        return true;
      }
      override finishPass() {
        device.state.pop();
      }
    }
    const split = new Renderer(device, { techniques: [(services) => new LampPass(services.claimedLights)] });
    split.render(scene, ortho);
    const image = device.readPixels();
    console.log(split.explain());
    assert.equal(split.stats.passes, 2);
    compareImages(
      { width: size, height: size, data: image },
      { width: size, height: size, data: reference },
      { name: 'single-light-split', threshold: 0.02, includeAA: true, maxRmse: 0.6 },
    );
    split.dispose();
  });
});

describe('shader composition', () => {
  test('a compile error names the chunk and its line', () => {
    const composed = composeProgram(
      'broken',
      { chunks: [{ name: 'fullscreen', source: 'void main() { gl_Position = vec4(0.0); }' }] },
      {
        chunks: [
          { name: 'good', source: 'out vec4 c;' },
          { name: 'bad', source: 'void main() {\n  c = vec4(undefinedThing);\n}' },
        ],
      },
    );
    const programsBefore = device.resources.count('program');
    assert.throws(
      () => compileComposed(device, composed),
      (e: Error) => {
        console.log(e.message);
        return e instanceof ShaderCompileError && /line 7 is chunk "bad" line 2/.test(e.message);
      },
    );
    assert.equal(device.resources.count('program'), programsBefore, 'the failed program leaves nothing behind');
  });
});

describe('frame statistics', () => {
  test('the renderer reports passes, draw calls, state changes, programs, targets and bytes', () => {
    const own = createHeadlessDevice(size, size);
    const renderer = new Renderer(own);
    // far/near 500: the canvas's 24-bit depth serves it, so an effect-free frame needs no frame target.
    const camera = new PerspectiveCamera({ position: [0, 1, 4], target: [0, 0, 0], near: 0.1, far: 50 });
    renderer.render(litScene(), camera);
    const s = renderer.stats;
    console.log(`stats: ${JSON.stringify(s)}`);
    assert.equal(s.triangles, sphere({ radius: 0.6, widthSegments: 40, heightSegments: 20 }).triangleCount + 24);
    assert.ok(s.stateChanges > 0);
    assert.equal(s.renderTargets, 0, 'an effect-free frame draws into the canvas');
    // Glass blends in linear light: the frame goes through the sRGB frame target and its copy.
    const glass = new Shape(box({ size: 0.2 }), { material: { diffuse: [1, 1, 1], alpha: 0.5 } });
    renderer.render(litScene([glass]), camera);
    assert.equal(s.triangles, sphere({ radius: 0.6, widthSegments: 40, heightSegments: 20 }).triangleCount + 36 + 1);
    assert.equal(s.renderTargets, 1, 'one frame target');
    assert.ok(s.gpuBytes >= size * size * (4 + 8), 'the frame target colour and depth are counted');
    renderer.dispose();
    own.dispose();
  });
});

describe('GPU caches', () => {
  test('a mesh no frame has drawn for 120 frames is freed; one still drawn stays', () => {
    const own = createHeadlessDevice(8, 8);
    const renderer = new Renderer(own);
    const kept = new Shape(box({ size: 0.5 }));
    const dropped = new Shape(sphere({ radius: 0.3 }));
    const scene = new Scene([new AmbientLight(), kept, dropped]);
    renderer.render(scene, ortho);
    const buffersWithBoth = own.resources.count('buffer');
    scene.remove(dropped);
    for (let i = 0; i < 120; i++) renderer.render(scene, ortho);
    assert.equal(own.resources.count('buffer'), buffersWithBoth, 'kept until the age limit');
    renderer.render(scene, ortho);
    const after = own.resources.count('buffer');
    console.log(
      `vertex/index buffers: ${buffersWithBoth} with both shapes, ${after} after 121 frames without the sphere`,
    );
    // Tangents are uploaded for bump-mapped draws only.
    assert.equal(after, buffersWithBoth - 4, "the sphere's positions, normals, uvs and indices are gone");
    renderer.dispose();
    own.dispose();
  });
});
