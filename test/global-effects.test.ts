/**
 * Global effects (§3.5, §3.6, §5.6, §6.2): depth of field by accumulation and from the
 * depth buffer, supersampling, stereo, motion blur, the post filters and their order,
 * progressive refinement, and the scene file. Each image is checked against an
 * independent reference — the same accumulation with many samples, renders with hand-
 * built cameras, CPU filters applied to a plain render — and the error is printed.
 */
import assert from 'node:assert/strict';
import { after, test } from 'node:test';
import { mat4 } from 'gl-matrix';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { RenderTarget } from '../src/gl/framebuffer.js';
import { DepthOfField, MotionBlur, Stereo, Supersampling } from '../src/scene/accumulation-effects.js';
import { Camera, PerspectiveCamera, type DepthMapping } from '../src/scene/camera.js';
import { srgbToLinear } from '../src/scene/color.js';
import { InvalidValueError } from '../src/scene/errors.js';
import { box, cylinder, plane, sphere } from '../src/scene/generators.js';
import { GreyscaleFilter, SepiaFilter, type GlobalEffect } from '../src/scene/global-effects.js';
import { Group } from '../src/scene/group.js';
import { BlurFilter, DepthEdgesFilter, SharpenFilter, ToneMapping } from '../src/scene/image-filters.js';
import { AmbientLight, DirectionalLight } from '../src/scene/light.js';
import { EnvironmentMirror, Mirrored, PlanarMirror } from '../src/scene/mirror.js';
import { Scene } from '../src/scene/scene.js';
import { loadScene, saveScene } from '../src/scene/scene-file.js';
import { ShadowCasting, Shadowed } from '../src/scene/shadow.js';
import { Shape } from '../src/scene/shape.js';
import { Silhouette } from '../src/scene/silhouette.js';
import { Texture } from '../src/scene/texture.js';
import { Transform } from '../src/scene/transform.js';
import { OffsetCamera } from '../src/techniques/global/offset-camera.js';
import { PassPlanningError } from '../src/techniques/core/pass-planner.js';
import { Renderer } from '../src/renderer.js';
import { expectMatchesGolden, type Image } from './helpers/image-compare.js';

const size = 128;
const device = createHeadlessDevice(size, size);
after(() => device.dispose());

/** A checker texture: sharp edges everywhere, so any blur or shift shows. */
function checker(
  n = 64,
  cell = 4,
  colors: readonly [number[], number[]] = [
    [230, 210, 60, 255],
    [30, 40, 150, 255],
  ],
): Texture {
  const data = new Uint8Array(n * n * 4);
  for (let y = 0; y < n; y++) {
    for (let x = 0; x < n; x++) {
      const on = ((Math.floor(x / cell) + Math.floor(y / cell)) & 1) === 1;
      data.set(on ? colors[0] : colors[1], 4 * (y * n + x));
    }
  }
  return new Texture({ width: n, height: n, data }, { name: 'checker', mipmaps: false });
}

const focus = 6;
/** A textured wall at the focus distance and three spheres before and behind it. */
function focusScene(): Scene {
  return new Scene(
    [
      new AmbientLight({ intensity: 0.35 }),
      new DirectionalLight({ direction: [-0.3, -0.6, -1] }),
      // Diffuse only: a lens offset changes the view direction, which moves highlights.
      new Group([
        Transform.translate(0, 0, 5 - focus),
        checker(),
        new Shape(plane({ width: 12, height: 12 }), { name: 'wall', material: { specular: [0, 0, 0] } }),
      ]),
      new Group([
        Transform.translate(-1.1, -0.6, 2.5),
        new Shape(sphere({ radius: 0.55 }), { name: 'near ball', material: { diffuse: [0.9, 0.3, 0.2] } }),
      ]),
      new Group([
        Transform.translate(1.4, 0.9, -4),
        new Shape(sphere({ radius: 0.9 }), { name: 'far ball', material: { diffuse: [0.2, 0.8, 0.4] } }),
      ]),
    ],
    { background: [0.08, 0.08, 0.1, 1] },
  );
}
const camera = new PerspectiveCamera({ fovY: 0.8, near: 0.1, far: 60, position: [0, 0, 5], target: [0, 0, 0] });

function render(renderer: Renderer, scene: Scene, view: Camera, effects: readonly GlobalEffect[]): Image {
  scene.effects = effects;
  renderer.render(scene, view);
  return { width: size, height: size, data: device.readPixels() };
}

/** RMSE over RGB in 0..255 units, optionally only where `mask` is set. */
function rmse(a: Image, b: Image, mask?: (x: number, y: number) => boolean): number {
  let sum = 0,
    count = 0;
  for (let y = 0; y < a.height; y++) {
    for (let x = 0; x < a.width; x++) {
      if (mask && !mask(x, y)) continue;
      const i = 4 * (y * a.width + x);
      for (let c = 0; c < 3; c++) sum += (a.data[i + c]! - b.data[i + c]!) ** 2;
      count += 3;
    }
  }
  return Math.sqrt(sum / count);
}

function maxDiff(a: Image, b: Image, mask?: (x: number, y: number) => boolean): number {
  let max = 0;
  for (let y = 0; y < a.height; y++) {
    for (let x = 0; x < a.width; x++) {
      if (mask && !mask(x, y)) continue;
      const i = 4 * (y * a.width + x);
      for (let c = 0; c < 3; c++) max = Math.max(max, Math.abs(a.data[i + c]! - b.data[i + c]!));
    }
  }
  return max;
}

const toLinear = (v: number) => srgbToLinear(v / 255);
const toSrgb = (l: number) => {
  const c = Math.min(1, Math.max(0, l));
  return Math.round(255 * (c <= 0.0031308 ? 12.92 * c : 1.055 * c ** (1 / 2.4) - 0.055));
};

/** Applies `f` to each pixel's linear RGB and encodes the result. */
function mapLinear(image: Image, f: (rgb: [number, number, number]) => [number, number, number]): Image {
  const data = new Uint8Array(image.data.length);
  for (let i = 0; i < data.length; i += 4) {
    const out = f([toLinear(image.data[i]!), toLinear(image.data[i + 1]!), toLinear(image.data[i + 2]!)]);
    data.set([toSrgb(out[0]), toSrgb(out[1]), toSrgb(out[2]), image.data[i + 3]!], i);
  }
  return { ...image, data };
}

test('depth of field by accumulation converges to the many-sample image as samples grow', () => {
  const renderer = new Renderer(device);
  const scene = focusScene();
  const dof = (samples: number) => [new DepthOfField({ aperture: 0.5, focusDistance: focus, samples })];
  const reference = render(renderer, scene, camera, dof(256));
  const plain = render(renderer, scene, camera, []);
  const errors: number[] = [];
  for (const samples of [1, 4, 16, 64]) {
    const start = performance.now();
    const image = render(renderer, scene, camera, dof(samples));
    const ms = performance.now() - start;
    assert.equal(renderer.stats.sceneEvaluations, samples);
    errors.push(rmse(image, reference));
    console.log(
      `DOF ${samples} samples: RMSE ${errors.at(-1)!.toFixed(2)}/255 against 256 samples, ${ms.toFixed(0)} ms`,
    );
  }
  console.log(`plain render against 256 samples: RMSE ${rmse(plain, reference).toFixed(2)}/255`);
  for (let i = 1; i < errors.length; i++)
    assert.ok(errors[i]! < errors[i - 1]!, `error must fall with samples: ${errors.join(', ')}`);
  assert.ok(errors.at(-1)! < 0.35 * errors[0]!, `64 samples should be far closer than 1: ${errors.join(', ')}`);
  assert.ok(rmse(plain, reference) > 4, 'the reference must actually be blurred');
});

test('the plane in focus stays pixel-exact under depth of field; what is not in focus is blurred', () => {
  const renderer = new Renderer(device);
  const scene = focusScene();
  const plain = render(renderer, scene, camera, []);
  const blurred = render(renderer, scene, camera, [
    new DepthOfField({ aperture: 0.5, focusDistance: focus, samples: 32 }),
  ]);
  // The wall pixels farther than the largest blur radius (~9 px here) from either ball.
  const project = (p: [number, number, number]) => {
    const clip = mat4.multiply(mat4.create(), camera.projectionMatrix(1), camera.viewMatrix());
    const x = clip[0]! * p[0] + clip[4]! * p[1] + clip[8]! * p[2] + clip[12]!;
    const y = clip[1]! * p[0] + clip[5]! * p[1] + clip[9]! * p[2] + clip[13]!;
    const w = clip[3]! * p[0] + clip[7]! * p[1] + clip[11]! * p[2] + clip[15]!;
    return [((x / w + 1) / 2) * size, ((y / w + 1) / 2) * size] as const;
  };
  // Projected radius and circle of confusion (lens radius · |1/F − 1/d| · pixels per unit at distance 1).
  const pixelsPerUnit = size / (2 * Math.tan(camera.fovY / 2));
  const ball = (centre: [number, number, number], radius: number) => {
    const distance = 5 - centre[2];
    return {
      c: project(centre),
      r: (radius / distance) * pixelsPerUnit * 1.1,
      coc: 0.25 * Math.abs(1 / focus - 1 / distance) * pixelsPerUnit,
    };
  };
  const balls = [ball([-1.1, -0.6, 2.5], 0.55), ball([1.4, 0.9, -4], 0.9)];
  const onWall = (x: number, y: number) => balls.every(({ c, r, coc }) => Math.hypot(x - c[0], y - c[1]) > r + coc + 3);
  const nearBall = (x: number, y: number) =>
    Math.abs(Math.hypot(x - balls[0]!.c[0], y - balls[0]!.c[1]) - balls[0]!.r / 1.1) < 4;
  const wallError = maxDiff(blurred, plain, onWall);
  const ballChange = rmse(blurred, plain, nearBall);
  console.log(
    `in-focus wall: max difference ${wallError}/255 against the plain render; near ball region RMSE ${ballChange.toFixed(1)}/255`,
  );
  assert.ok(wallError <= 1, `the focus plane must match the plain render within 1/255, got ${wallError}`);
  assert.ok(ballChange > 10, 'the ball out of focus must be blurred');
});

test('a 16-sample depth of field renders each shadow map and environment cube once, not once per sample', () => {
  const renderer = new Renderer(device);
  const sun = new DirectionalLight({ direction: [-0.4, -1, -0.5], shadow: { technique: 'shadow-map', mapSize: 512 } });
  const chrome = new EnvironmentMirror({ name: 'chrome', size: 32 });
  const scene = new Scene([
    new AmbientLight({ intensity: 0.2 }),
    sun,
    new Shadowed({ light: sun }),
    new Mirrored({ mirror: chrome }),
    new Group([
      Transform.rotate(-Math.PI / 2, [1, 0, 0]),
      new Shape(plane({ width: 8, height: 8 }), { name: 'floor' }),
    ]),
    new ShadowCasting({ light: sun }),
    new Group([Transform.translate(-0.8, 0.5, 0), new Shape(box(), { name: 'box' })]),
    new Group([Transform.translate(1, 0.6, 0.5), chrome, new Shape(sphere({ radius: 0.6 }), { name: 'ball' })]),
  ]);
  const view = new PerspectiveCamera({ fovY: 0.8, position: [1, 3, 6], target: [0, 0.5, 0] });
  scene.effects = [new DepthOfField({ aperture: 0.2, focusDistance: 6, samples: 16 })];
  renderer.render(scene, view);
  console.log(
    `first frame: ${renderer.stats.sceneEvaluations} scene evaluations, ${renderer.stats.dynamicTextureRenders} dynamic textures rendered`,
  );
  assert.equal(renderer.stats.sceneEvaluations, 16);
  assert.equal(renderer.stats.dynamicTextureRenders, 2, 'one shadow map and one environment cube');
  renderer.render(scene, view);
  assert.equal(renderer.stats.dynamicTextureRenders, 0, 'an unchanged scene renders no dynamic texture');
});

test('an OffsetCamera shift of 2/width in device coordinates moves the image by exactly one pixel', () => {
  const renderer = new Renderer(device);
  const scene = focusScene();
  const plain = render(renderer, scene, camera, []);
  const shifted = render(renderer, scene, new OffsetCamera(camera, { shift: [2 / size, 0] }), []);
  let worst = 0;
  for (let y = 0; y < size; y++) {
    for (let x = 1; x < size; x++) {
      for (let c = 0; c < 3; c++)
        worst = Math.max(
          worst,
          Math.abs(shifted.data[4 * (y * size + x) + c]! - plain.data[4 * (y * size + x - 1) + c]!),
        );
    }
  }
  console.log(`one-pixel shift: max ${worst}/255 against the plain image moved right by one column`);
  assert.ok(worst <= 2, 'the shifted image is the plain one moved by a pixel');
  assert.ok(rmse(shifted, plain) > 3, 'and it did move');
});

/** The same camera at a 4× larger image, averaged down in linear light: the supersampling reference. */
function downsampledReference(scene: Scene, view: Camera, factor: number): Image {
  const big = createHeadlessDevice(size * factor, size * factor);
  try {
    scene.effects = [];
    new Renderer(big).render(scene, view);
    const pixels = big.readPixels();
    const data = new Uint8Array(size * size * 4);
    for (let y = 0; y < size; y++) {
      for (let x = 0; x < size; x++) {
        for (let c = 0; c < 4; c++) {
          let sum = 0;
          for (let j = 0; j < factor; j++) {
            for (let i = 0; i < factor; i++) {
              const v = pixels[4 * ((y * factor + j) * size * factor + x * factor + i) + c]!;
              sum += c === 3 ? v / 255 : toLinear(v);
            }
          }
          const mean = sum / (factor * factor);
          data[4 * (y * size + x) + c] = c === 3 ? Math.round(mean * 255) : toSrgb(mean);
        }
      }
    }
    return { width: size, height: size, data };
  } finally {
    big.dispose();
  }
}

test('supersampling approaches the image rendered at 4x the resolution and averaged down', () => {
  const renderer = new Renderer(device);
  const scene = focusScene();
  const view = new PerspectiveCamera({ fovY: 0.8, near: 0.1, far: 60, position: [1, 0.4, 5], target: [0, 0, 0] });
  const reference = downsampledReference(scene, view, 4);
  const plain = render(renderer, scene, view, []);
  const errors = [4, 16].map((samples) =>
    rmse(render(renderer, scene, view, [new Supersampling({ samples })]), reference),
  );
  console.log(
    `against 4x4 downsampling: plain RMSE ${rmse(plain, reference).toFixed(2)}, 4 samples ${errors[0]!.toFixed(2)}, 16 samples ${errors[1]!.toFixed(2)}`,
  );
  assert.ok(errors[1]! < errors[0]! && errors[0]! < rmse(plain, reference), 'error must fall with samples');
  // Measured: 2.40 plain, 1.11 at 4 samples, 0.46 at 16 (the sample pattern centred on the pixel).
  assert.ok(
    errors[0]! < 0.6 * rmse(plain, reference) && errors[1]! < 0.3 * rmse(plain, reference),
    'supersampling must cut the aliasing error',
  );
});

/**
 * A camera built by hand for one eye: the eye moved along the camera's right axis and
 * an asymmetric frustum whose window is shifted so it meets the other eye's at the
 * convergence distance (glFrustum's left/right form).
 */
class ManualEyeCamera extends Camera {
  constructor(
    private readonly base: PerspectiveCamera,
    private readonly offset: number,
    private readonly convergence: number,
  ) {
    const forward = [
      base.target[0] - base.position[0],
      base.target[1] - base.position[1],
      base.target[2] - base.position[2],
    ];
    const right = [
      forward[1]! * base.up[2] - forward[2]! * base.up[1],
      forward[2]! * base.up[0] - forward[0]! * base.up[2],
      forward[0]! * base.up[1] - forward[1]! * base.up[0],
    ];
    const length = Math.hypot(...right);
    const move = (p: readonly number[]) =>
      [
        p[0]! + (right[0]! / length) * offset,
        p[1]! + (right[1]! / length) * offset,
        p[2]! + (right[2]! / length) * offset,
      ] as const;
    super({ position: move(base.position), target: move(base.target), up: base.up, near: base.near, far: base.far });
  }

  get kind(): string {
    return 'ManualEyeCamera';
  }

  get orthographic(): boolean {
    return false;
  }

  projectionMatrix(aspect: number, depth?: DepthMapping): mat4 {
    const out = this.base.projectionMatrix(aspect, depth);
    const n = this.near,
      top = n * Math.tan(this.base.fovY / 2),
      halfWidth = top * aspect;
    // The window moves against the eye by offset · near / convergence.
    const shift = (-this.offset * n) / this.convergence;
    const left = -halfWidth + shift,
      right = halfWidth + shift;
    out[8] = (right + left) / (right - left);
    return out;
  }
}

test('stereo eyes differ exactly by the eye offset: each eye matches a hand-built off-axis camera', () => {
  // A technique of one's own (taking no part) keeps the effect-free eyes in the sRGB frame target too, so the
  // bit-exact comparison with the anaglyph compares views, not output paths.
  const renderer = new Renderer(device, { techniques: [() => null] });
  const scene = focusScene();
  const separation = 0.4,
    convergence = 6;
  const left = render(renderer, scene, new ManualEyeCamera(camera, -separation / 2, convergence), []);
  const right = render(renderer, scene, new ManualEyeCamera(camera, separation / 2, convergence), []);
  const anaglyph = render(renderer, scene, camera, [new Stereo({ eyeSeparation: separation, convergence })]);
  let worst = 0;
  for (let i = 0; i < anaglyph.data.length; i += 4) {
    worst = Math.max(
      worst,
      Math.abs(anaglyph.data[i]! - left.data[i]!),
      Math.abs(anaglyph.data[i + 1]! - right.data[i + 1]!),
      Math.abs(anaglyph.data[i + 2]! - right.data[i + 2]!),
    );
  }
  const parallax = rmse(left, right);
  console.log(
    `anaglyph: red against the left eye, green/blue against the right: max difference ${worst}/255; the eyes differ by RMSE ${parallax.toFixed(1)}`,
  );
  assert.equal(worst, 0);
  assert.ok(parallax > 5, 'the two eyes must see different images');

  // Side by side: each half is one eye at half the width.
  const half = createHeadlessDevice(size / 2, size);
  try {
    const halfRenderer = new Renderer(half, { techniques: [() => null] });
    scene.effects = [];
    halfRenderer.render(scene, new ManualEyeCamera(camera, -separation / 2, convergence));
    const leftHalf = half.readPixels();
    halfRenderer.render(scene, new ManualEyeCamera(camera, separation / 2, convergence));
    const rightHalf = half.readPixels();
    const pair = render(renderer, scene, camera, [
      new Stereo({ mode: 'side-by-side', eyeSeparation: separation, convergence }),
    ]);
    let sideWorst = 0;
    for (let y = 0; y < size; y++) {
      for (let x = 0; x < size; x++) {
        const eye = x < size / 2 ? leftHalf : rightHalf;
        const j = 4 * (y * (size / 2) + (x % (size / 2)));
        for (let c = 0; c < 3; c++)
          sideWorst = Math.max(sideWorst, Math.abs(pair.data[4 * (y * size + x) + c]! - eye[j + c]!));
      }
    }
    console.log(`side by side: max difference ${sideWorst}/255 against each eye rendered alone at half width`);
    assert.equal(sideWorst, 0);
  } finally {
    half.dispose();
  }
});

test('post-filter order matters, and each order matches the filters applied on the CPU', () => {
  const renderer = new Renderer(device);
  const scene = focusScene();
  const plain = render(renderer, scene, camera, []);
  const grey = ([r, g, b]: [number, number, number]): [number, number, number] => {
    const y = 0.2126 * r + 0.7152 * g + 0.0722 * b;
    return [y, y, y];
  };
  const sepia = ([r, g, b]: [number, number, number]): [number, number, number] => [
    Math.min(1, 0.393 * r + 0.769 * g + 0.189 * b),
    Math.min(1, 0.349 * r + 0.686 * g + 0.168 * b),
    Math.min(1, 0.272 * r + 0.534 * g + 0.131 * b),
  ];
  const greyThenSepia = render(renderer, scene, camera, [new GreyscaleFilter(), new SepiaFilter()]);
  const sepiaThenGrey = render(renderer, scene, camera, [new SepiaFilter(), new GreyscaleFilter()]);
  const expectedGS = mapLinear(mapLinear(plain, grey), sepia);
  const expectedSG = mapLinear(mapLinear(plain, sepia), grey);
  const orderDifference = rmse(greyThenSepia, sepiaThenGrey);
  console.log(
    `grey→sepia vs sepia→grey: RMSE ${orderDifference.toFixed(1)}/255; against CPU: ${maxDiff(greyThenSepia, expectedGS)}, ${maxDiff(sepiaThenGrey, expectedSG)} max`,
  );
  assert.ok(orderDifference > 5, 'the two orders must differ');
  // The GPU filters once from 8-bit sRGB and encodes once; the CPU path rounds in between.
  assert.ok(
    maxDiff(greyThenSepia, expectedGS) <= 2 && maxDiff(sepiaThenGrey, expectedSG) <= 2,
    'each order must match its CPU composition within 2/255',
  );

  const blurThenEdges = render(renderer, scene, camera, [
    new BlurFilter({ radius: 3 }),
    new DepthEdgesFilter({ color: [1, 0, 0, 1] }),
  ]);
  const edgesThenBlur = render(renderer, scene, camera, [
    new DepthEdgesFilter({ color: [1, 0, 0, 1] }),
    new BlurFilter({ radius: 3 }),
  ]);
  const edgeOrder = rmse(blurThenEdges, edgesThenBlur);
  console.log(`blur→edges vs edges→blur: RMSE ${edgeOrder.toFixed(1)}/255`);
  assert.ok(edgeOrder > 2, 'crisp edges over a blurred image differ from blurred edges');
});

/** Gaussian blur of a linear image on the CPU, with clamped borders, as the filter defines it. */
function cpuBlur(image: Image, radius: number): Image {
  const sigma = radius / 2,
    r = Math.ceil(radius);
  const weights = Array.from({ length: 2 * r + 1 }, (_, i) => Math.exp(-((i - r) ** 2) / (2 * sigma * sigma)));
  const total = weights.reduce((a, b) => a + b, 0);
  const { width, height } = image;
  const linear = Float64Array.from(image.data, (v, i) => (i % 4 === 3 ? v / 255 : toLinear(v)));
  const pass = (src: Float64Array, dx: number, dy: number) => {
    const out = new Float64Array(src.length);
    for (let y = 0; y < height; y++) {
      for (let x = 0; x < width; x++) {
        for (let k = -r; k <= r; k++) {
          const sx = Math.min(width - 1, Math.max(0, x + k * dx)),
            sy = Math.min(height - 1, Math.max(0, y + k * dy));
          for (let c = 0; c < 4; c++)
            out[4 * (y * width + x) + c]! += (weights[k + r]! / total) * src[4 * (sy * width + sx) + c]!;
        }
      }
    }
    return out;
  };
  const blurred = pass(pass(linear, 1, 0), 0, 1);
  return { width, height, data: Uint8Array.from(blurred, (v, i) => (i % 4 === 3 ? Math.round(v * 255) : toSrgb(v))) };
}

test('blur, sharpen and tone mapping match their definitions computed on the CPU', () => {
  const renderer = new Renderer(device);
  const scene = focusScene();
  const plain = render(renderer, scene, camera, []);
  const blurred = render(renderer, scene, camera, [new BlurFilter({ radius: 4 })]);
  const blurError = maxDiff(blurred, cpuBlur(plain, 4));
  // The GPU keeps the horizontal pass in an 8-bit sRGB image: one rounding more than the CPU.
  console.log(
    `blur radius 4: max ${blurError}/255 against the CPU Gaussian; RMSE ${rmse(blurred, plain).toFixed(1)} against the sharp image`,
  );
  assert.ok(blurError <= 2, 'blur must match the CPU Gaussian within 2/255');
  assert.ok(rmse(blurred, plain) > 5, 'the blur must change the image');

  const sharpened = render(renderer, scene, camera, [new SharpenFilter({ amount: 1 })]);
  const soft = cpuBlur(plain, 1); // not the 3x3 binomial, only to see the sharpened image moves away from a blur
  console.log(`sharpen: RMSE ${rmse(sharpened, plain).toFixed(1)} against the plain image`);
  assert.ok(rmse(sharpened, soft) > rmse(plain, soft), 'sharpening moves the image away from its blur');

  // Tone mapping sees radiance above 1: a bright light rendered into a float target is the input.
  const bright = new Scene([
    new AmbientLight({ intensity: 0.2 }),
    new DirectionalLight({ direction: [0, 0, -1], intensity: 3 }),
    new Shape(sphere({ radius: 1.5 }), { material: { diffuse: [0.8, 0.6, 0.3], specular: [0, 0, 0] } }),
  ]);
  const hdr = new RenderTarget(device, { width: size, height: size, color: ['rgba32f'], depth: null });
  try {
    new Renderer(device).render(bright, camera, { target: hdr });
    const { gl } = device;
    gl.bindFramebuffer(gl.FRAMEBUFFER, hdr.handle);
    const radiance = new Float32Array(size * size * 4);
    gl.readPixels(0, 0, size, size, gl.RGBA, gl.FLOAT, radiance);
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    let above = 0;
    for (let i = 0; i < radiance.length; i += 4) if (radiance[i]! > 1) above++;
    for (const operator of ['reinhard', 'aces'] as const) {
      const curve =
        operator === 'reinhard'
          ? (x: number) => x / (1 + x)
          : (x: number) => Math.min(1, Math.max(0, (x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14)));
      const mapped = render(renderer, bright, camera, [new ToneMapping({ operator, exposure: 1.5 })]);
      const expected = Uint8Array.from(radiance, (v, i) =>
        i % 4 === 3 ? Math.round(v * 255) : toSrgb(curve(1.5 * v)),
      );
      // The scene before the curve is kept in half float: 11 bits of mantissa.
      const error = maxDiff(mapped, { width: size, height: size, data: expected });
      console.log(
        `tone mapping ${operator}: ${above} pixels above 1 before the curve; max ${error}/255 against the CPU curve`,
      );
      assert.ok(above > 100, 'the test scene must exceed display range');
      assert.ok(error <= 1, 'tone mapping must match the CPU curve within 1/255');
    }
  } finally {
    hdr.dispose();
  }
});

test('image-based depth of field approximates the accumulated one from one view', () => {
  const renderer = new Renderer(device);
  const scene = focusScene();
  const reference = render(renderer, scene, camera, [
    new DepthOfField({ aperture: 0.5, focusDistance: focus, samples: 128 }),
  ]);
  const plain = render(renderer, scene, camera, []);
  const image = render(renderer, scene, camera, [
    new DepthOfField({ aperture: 0.5, focusDistance: focus, mode: 'image' }),
  ]);
  assert.equal(renderer.stats.sceneEvaluations, 1);
  const error = rmse(image, reference),
    plainError = rmse(plain, reference);
  console.log(
    `image-based DOF: RMSE ${error.toFixed(2)}/255 against 128 accumulated samples (the unblurred image: ${plainError.toFixed(2)})`,
  );
  assert.ok(
    error < 0.6 * plainError,
    'the image-based blur must come much closer to the accumulated one than the sharp image',
  );
  assert.match(
    renderer.explain(),
    /filter:DepthOfField by DepthOfField #\d+: reads the image before it and the scene's depth/,
  );
});

test('motion blur averages the scene posed at the shutter times, and leaves it posed at t = 0', () => {
  const renderer = new Renderer(device);
  const mover = Transform.translate(-1, 0, 0);
  const scene = new Scene([
    new AmbientLight({ intensity: 0.4 }),
    new DirectionalLight({ direction: [0, -0.5, -1] }),
    new Group([mover, new Shape(box({ size: 0.8 }), { material: { diffuse: [0.9, 0.8, 0.2] } })]),
  ]);
  const pose = (t: number) => {
    mover.matrix = mat4.fromTranslation(new Float64Array(16) as unknown as mat4, [-1 + 2 * t, 0, 0]);
  };
  const samples = 6,
    shutter = 0.8;
  const frames: Image[] = [];
  for (let i = 0; i < samples; i++) {
    pose((shutter * (i + 0.5)) / samples);
    frames.push(render(renderer, scene, camera, []));
  }
  const expected = new Uint8Array(size * size * 4);
  for (let i = 0; i < expected.length; i++) {
    const values = frames.map((f) => f.data[i]!);
    expected[i] =
      i % 4 === 3
        ? Math.round(values.reduce((a, b) => a + b, 0) / samples)
        : toSrgb(values.reduce((a, v) => a + toLinear(v), 0) / samples);
  }
  pose(0);
  const blurred = render(renderer, scene, camera, [new MotionBlur({ samples, shutter, at: pose })]);
  const error = maxDiff(blurred, { width: size, height: size, data: expected });
  console.log(`motion blur over ${samples} times: max ${error}/255 against the mean of the posed frames`);
  assert.ok(error <= 1, 'motion blur must match the mean of the posed frames within 1/255');
  assert.equal(renderer.stats.sceneEvaluations, samples);
  assert.equal(mover.matrix[12], -1, 'at(0) restores the pose of the frame');
  // Without a posing callback there is nothing to blur: one evaluation.
  render(renderer, scene, camera, [new MotionBlur({ samples })]);
  assert.equal(renderer.stats.sceneEvaluations, 1);
  assert.match(renderer.explain(), /once: no at\(t\) callback poses the scene/);
});

test('two-pass motion blur: one evaluation and stretched trails come closer to the accumulated blur than the still frame', () => {
  // A technique of one's own (taking no part) keeps the still frame in the sRGB frame target too, so it can be
  // compared bit for bit with a motion-blurred frame in which nothing moves.
  const renderer = new Renderer(device, { techniques: [() => null] });
  const mover = Transform.translate(-0.8, 0, 0);
  const scene = new Scene([
    new AmbientLight({ intensity: 0.4 }),
    new DirectionalLight({ direction: [0, -0.5, -1] }),
    new Group([
      Transform.translate(0, 0, -3),
      new Shape(plane({ width: 20, height: 20 }), { name: 'backdrop', material: { diffuse: [0.2, 0.25, 0.35] } }),
    ]),
    new Group([mover, new Shape(box({ size: 0.8 }), { name: 'mover', material: { diffuse: [0.95, 0.8, 0.2] } })]),
  ]);
  const pose = (t: number) => {
    mover.matrix = mat4.fromTranslation(new Float64Array(16) as unknown as mat4, [-0.8 + 3 * t, 0, 0]);
  };
  pose(0);
  const still = render(renderer, scene, camera, []);
  const reference = render(renderer, scene, camera, [new MotionBlur({ samples: 32, shutter: 0.5, at: pose })]);
  const trails = render(renderer, scene, camera, [new MotionBlur({ mode: 'geometry', shutter: 0.5, at: pose })]);
  assert.equal(renderer.stats.sceneEvaluations, 1);
  assert.match(
    renderer.explain(),
    /motion-trails:MotionBlur by MotionBlur #\d+: reads the scene once at t = 0 and the poses at t = 0\.5: 1 shape instance moved/,
  );
  assert.equal(mover.matrix[12], -0.8, 'the pose of the frame is restored');
  const stillError = rmse(still, reference),
    trailError = rmse(trails, reference);
  console.log(
    `two-pass motion blur: RMSE ${trailError.toFixed(2)}/255 against 32 accumulated time samples (the still frame: ${stillError.toFixed(2)})`,
  );
  assert.ok(trailError < 0.8 * stillError, 'the trails must approach the accumulated blur');
  const nothingMoves = render(renderer, scene, camera, [new MotionBlur({ mode: 'geometry' })]);
  assert.equal(maxDiff(nothingMoves, still), 0, 'without at(t) nothing moves and the frame is the still one');
  scene.effects = [
    new GreyscaleFilter({ name: 'grey' }),
    new MotionBlur({ name: 'trails', mode: 'geometry', at: pose }),
  ];
  assert.throws(
    () => renderer.render(scene, camera),
    /MotionBlur "trails" in geometry mode draws its trails into the scene's image and depth, but GreyscaleFilter "grey" stands before it/,
  );
});

test('two DepthOfField in one chain are refused by name; the next frame with one renders', () => {
  const renderer = new Renderer(device);
  const scene = focusScene();
  const near = new DepthOfField({ name: 'near focus', focusDistance: 2.5, samples: 4 });
  const far = new DepthOfField({ name: 'far focus', focusDistance: 9, samples: 4, mode: 'image' });
  for (const effects of [
    [near, far],
    [near, new Supersampling({ samples: 2 }), far],
  ]) {
    scene.effects = effects;
    assert.throws(
      () => renderer.render(scene, camera),
      (e: unknown) =>
        e instanceof PassPlanningError &&
        /DepthOfField "near focus" and DepthOfField "far focus" are both in scene\.effects/.test(e.message),
    );
  }
  const one = render(renderer, scene, camera, [near]);
  const fresh = new Renderer(device);
  const reference = render(fresh, focusScene(), camera, [new DepthOfField({ focusDistance: 2.5, samples: 4 })]);
  fresh.dispose();
  renderer.dispose();
  const error = maxDiff(one, reference);
  console.log(`after the refusal, one DepthOfField renders: max error ${error}/255 against a fresh renderer's frame`);
  assert.equal(error, 0, 'the refused frame leaves nothing behind');
});

test('accumulating effects nest, and a filter after one works on its result', () => {
  const renderer = new Renderer(device);
  const scene = focusScene();
  const dof = new DepthOfField({ aperture: 0.5, focusDistance: focus, samples: 8 });
  const nested = render(renderer, scene, camera, [dof, new Supersampling({ samples: 4 })]);
  assert.equal(renderer.stats.sceneEvaluations, 32, '8 lens samples for each of 4 pixel samples');
  assert.match(renderer.explain(), /accumulate:DepthOfField.*ran 4 times/);
  const dofOnly = render(renderer, scene, camera, [dof]);
  const greyAfter = render(renderer, scene, camera, [dof, new GreyscaleFilter()]);
  const greyed = mapLinear(dofOnly, ([r, g, b]) => {
    const y = 0.2126 * r + 0.7152 * g + 0.0722 * b;
    return [y, y, y];
  });
  console.log(
    `DOF inside supersampling vs DOF alone: RMSE ${rmse(nested, dofOnly).toFixed(2)}; grey after DOF vs CPU grey of DOF: max ${maxDiff(greyAfter, greyed)}`,
  );
  assert.ok(
    rmse(nested, dofOnly) > 0.3 && rmse(nested, dofOnly) < 6,
    'supersampling refines the blurred image a little',
  );
  assert.ok(maxDiff(greyAfter, greyed) <= 2, 'grey after DOF must match the CPU grey of the DOF image');
});

test('progressive depth of field refines while nothing changes and restarts on a change', () => {
  const renderer = new Renderer(device);
  const scene = focusScene();
  const view = new PerspectiveCamera({ fovY: 0.8, near: 0.1, far: 60, position: [0, 0, 5], target: [0, 0, 0] });
  const dof = new DepthOfField({ aperture: 0.5, focusDistance: focus, samples: 4, progressive: true, maxSamples: 12 });
  scene.effects = [dof];
  const counts: number[] = [];
  const frame = () => {
    renderer.render(scene, view);
    counts.push(renderer.stats.accumulatedSamples);
    return renderer.stats.sceneEvaluations;
  };
  frame();
  frame();
  const third = frame();
  const complete = { width: size, height: size, data: device.readPixels() };
  assert.equal(third, 4);
  assert.equal(frame(), 0, 'a finished image is shown without evaluating the scene');
  const still = { width: size, height: size, data: device.readPixels() };
  assert.equal(maxDiff(still, complete), 0);
  view.position = [0.2, 0, 5];
  frame();
  dof.focusDistance = focus + 1;
  frame();
  console.log(`accumulated samples per frame: ${counts.join(', ')}`);
  assert.deepEqual(counts, [4, 8, 12, 12, 4, 4]);
  assert.match(renderer.explain(), /progressive: 4 of 12 sub-frames so far/);
  // The finished progressive image is the 12-sample accumulation.
  view.position = [0, 0, 5];
  dof.focusDistance = focus;
  const direct = render(new Renderer(device), scene.effects ? scene : scene, view, [
    new DepthOfField({ aperture: 0.5, focusDistance: focus, samples: 12 }),
  ]);
  console.log(`progressive 3×4 samples vs 12 at once: max ${maxDiff(complete, direct)}/255`);
  assert.ok(maxDiff(complete, direct) <= 1, 'progressive refinement must end at the 12-sample image');
});

test('with zero aperture, separation and no posing, every sub-frame path reproduces the plain frame exactly, whatever the techniques', () => {
  const renderer = new Renderer(device);
  const sun = new DirectionalLight({ name: 'sun', direction: [-0.4, -1, -0.6] });
  const wall = new PlanarMirror({ name: 'wall', brightness: 0.85 });
  const chrome = new EnvironmentMirror({ name: 'chrome', size: 32 });
  const scene = new Scene(
    [
      new AmbientLight({ intensity: 0.2 }),
      sun,
      new Shadowed({ light: sun }),
      new Mirrored({ mirror: wall }),
      new Mirrored({ mirror: chrome }),
      new Group([
        Transform.rotate(-Math.PI / 2, [1, 0, 0]),
        new Shape(plane({ width: 10, height: 10 }), { name: 'floor' }),
      ]),
      new ShadowCasting({ light: sun }),
      new Group([
        Transform.translate(-0.3, 0.6, 0),
        new Silhouette({ color: [1, 0.5, 0], width: 3 }),
        new Shape(cylinder({ radius: 0.35, height: 1.2 }), { name: 'piece' }),
      ]),
      new Group([
        Transform.translate(0.6, 0.6, 1.6),
        new Shape(sphere({ radius: 0.5 }), { name: 'glass', material: { diffuse: [0.6, 0.8, 1], alpha: 0.4 } }),
      ]),
      new Group([
        Transform.translate(-1.6, 0.6, 1),
        chrome,
        new Shape(sphere({ radius: 0.6 }), { name: 'chrome ball' }),
      ]),
      new Group([
        Transform.translate(0, 1.5, -2),
        wall,
        new Shape(plane({ width: 6, height: 3 }), { name: 'wall mirror' }),
      ]),
    ],
    { background: [0.1, 0.1, 0.12, 1] },
  );
  const view = new PerspectiveCamera({ fovY: 0.8, near: 0.1, far: 50, position: [2.5, 2.8, 6], target: [0, 1, 0] });
  const plain = render(renderer, scene, view, []);
  const passes = renderer
    .explain()
    .split('\n')
    .filter((l) => /^\d+\. /.test(l)).length;
  const variants: [string, GlobalEffect[]][] = [
    ['DepthOfField aperture 0', [new DepthOfField({ aperture: 0, samples: 3 })]],
    ['Stereo separation 0', [new Stereo({ eyeSeparation: 0 })]],
    ['MotionBlur without at', [new MotionBlur({ samples: 4 })]],
    ['nested', [new DepthOfField({ aperture: 0, samples: 2 }), new Stereo({ eyeSeparation: 0 })]],
  ];
  for (const [name, effects] of variants) {
    const image = render(renderer, scene, view, effects);
    const ran = renderer
      .explain()
      .split('\n')
      .filter((l) => /^\d+\. /.test(l)).length;
    console.log(
      `${name}: max ${maxDiff(image, plain)}/255 against the plain frame of ${passes} passes (${ran} in the last sub-frame)`,
    );
    assert.equal(maxDiff(image, plain), 0, name);
    assert.equal(ran, passes, `${name}: the sub-frame runs the same passes`);
  }
});

test('a frame without global effects keeps no accumulation buffers', () => {
  const framebuffers = (effects: readonly GlobalEffect[][]) => {
    const small = createHeadlessDevice(32, 32);
    try {
      const renderer = new Renderer(small);
      const scene = focusScene();
      for (const list of effects) {
        scene.effects = list;
        renderer.render(scene, camera);
      }
      return { framebuffers: small.resources.count('framebuffer'), accumulated: renderer.stats.accumulatedSamples };
    } finally {
      small.dispose();
    }
  };
  const dof = () => [new DepthOfField({ samples: 2, progressive: true })];
  const plainOnly = framebuffers([[], [], []]);
  const afterDof = framebuffers([dof(), [], []]);
  const withDof = framebuffers([dof(), dof()]);
  console.log(
    `framebuffers: plain ${plainOnly.framebuffers}, DOF then plain ${afterDof.framebuffers}, DOF ${withDof.framebuffers}`,
  );
  assert.equal(afterDof.framebuffers, plainOnly.framebuffers, 'the accumulation targets are freed');
  assert.equal(afterDof.accumulated, 0);
  assert.ok(withDof.framebuffers >= plainOnly.framebuffers + 2, 'while the effect is there it holds two float targets');
});

test('an accumulation survives a context loss: the next frame after the restore starts again', () => {
  const lossy = createHeadlessDevice(size, size);
  try {
    const renderer = new Renderer(lossy);
    const scene = focusScene();
    scene.effects = [
      new DepthOfField({ aperture: 0.5, focusDistance: focus, samples: 4, progressive: true, maxSamples: 16 }),
    ];
    renderer.render(scene, camera);
    renderer.render(scene, camera);
    assert.equal(renderer.stats.accumulatedSamples, 8);
    lossy.simulateContextLoss();
    renderer.render(scene, camera);
    lossy.simulateContextRestore();
    renderer.render(scene, camera);
    assert.equal(renderer.stats.accumulatedSamples, 4, 'the lost mean is not used');
    const after = { width: size, height: size, data: lossy.readPixels() };
    const fresh = render(new Renderer(device), scene, camera, [
      new DepthOfField({ aperture: 0.5, focusDistance: focus, samples: 4 }),
    ]);
    console.log(`after the restore: max ${maxDiff(after, fresh)}/255 against a fresh 4-sample render`);
    assert.ok(maxDiff(after, fresh) <= 1, 'the restored context renders the same image');
  } finally {
    lossy.dispose();
  }
});

test('depth of field with a shadow and a planar mirror matches its reviewed golden image', () => {
  const renderer = new Renderer(device);
  const sun = new DirectionalLight({ name: 'sun', direction: [-0.4, -1, -0.6] });
  const wall = new PlanarMirror({ name: 'wall', brightness: 0.85 });
  const scene = new Scene(
    [
      new AmbientLight({ intensity: 0.2 }),
      sun,
      new Shadowed({ light: sun }),
      new Mirrored({ mirror: wall }),
      new Group([
        Transform.rotate(-Math.PI / 2, [1, 0, 0]),
        checker(64, 8, [
          [235, 235, 225, 255],
          [150, 160, 175, 255],
        ]),
        new Shape(plane({ width: 10, height: 10 }), { name: 'floor', material: { specular: [0, 0, 0] } }),
      ]),
      new ShadowCasting({ light: sun }),
      new Group([
        Transform.translate(-1.2, 0.6, 1.5),
        new Shape(cylinder({ radius: 0.35, height: 1.2 }), {
          name: 'near post',
          material: { diffuse: [0.2, 0.7, 0.3] },
        }),
      ]),
      new Group([
        Transform.translate(0.4, 0.5, 0),
        new Shape(box(), { name: 'box', material: { diffuse: [0.9, 0.3, 0.2] } }),
      ]),
      new Group([
        Transform.translate(1.5, 0.6, -1.2),
        new Shape(sphere({ radius: 0.6 }), { name: 'far ball', material: { diffuse: [0.3, 0.5, 0.9] } }),
      ]),
      new Group([
        Transform.translate(0, 1.5, -2.5),
        wall,
        new Shape(plane({ width: 7, height: 3 }), { name: 'wall mirror', material: { diffuse: [0.8, 0.8, 0.9] } }),
      ]),
    ],
    {
      background: [0.1, 0.1, 0.12, 1],
      effects: [new DepthOfField({ aperture: 0.25, focusDistance: 6.4, samples: 24 })],
    },
  );
  const view = new PerspectiveCamera({ fovY: 0.8, near: 0.1, far: 50, position: [2.5, 2.8, 6], target: [0, 0.8, 0] });
  renderer.render(scene, view);
  const explain = renderer.explain();
  assert.match(explain, /mirror:Shape "wall mirror"/);
  assert.match(explain, /shadow-map:DirectionalLight "sun" .*reused/);
  assert.match(explain, /shadow: DirectionalLight "sun"/);
  assert.match(explain, /accumulate:DepthOfField/);
  const image = { width: size, height: size, data: device.readPixels() };
  const d = expectMatchesGolden(image, 'depth-of-field-shadow-mirror', { threshold: 0.1, maxMismatchFraction: 0.002 });
  if (d) console.log(`golden: RMSE ${d.rmse.toFixed(2)}/255, max ${d.maxError}`);
});

test('bad global-effect input is refused with typed errors naming the effect and property; the renderer stays usable', () => {
  assert.throws(
    () => new DepthOfField({ name: 'lens', aperture: -1 }),
    (e: unknown) =>
      e instanceof InvalidValueError &&
      /DepthOfField "lens"\.aperture: expected finite number ≥ 0, got -1/.test(e.message),
  );
  assert.throws(
    () => new DepthOfField({ samples: 0 }),
    (e: unknown) =>
      e instanceof InvalidValueError &&
      /DepthOfField #\d+\.samples: expected integer in \[1,4096\], got 0/.test(e.message),
  );
  assert.throws(() => new Supersampling({ samples: 2.5 }), /Supersampling #\d+\.samples/);
  assert.throws(
    () => new DepthOfField({ radius: 1 } as never),
    (e: unknown) =>
      e instanceof InvalidValueError &&
      /DepthOfField #\d+\.radius: is not an option; give the lens diameter as aperture/.test(e.message),
  );
  assert.throws(
    () => new DepthOfField({ mode: 'bokeh' as never }),
    /DepthOfField #\d+\.mode: expected one of "accumulation", "image"/,
  );
  assert.throws(
    () => new Stereo({ convergence: 0 }),
    /Stereo #\d+\.convergence: expected positive finite number, got 0/,
  );
  assert.throws(() => new Stereo({ mode: 'top-bottom' as never }), /Stereo #\d+\.mode/);
  assert.throws(() => new MotionBlur({ shutter: 1.5 }), /MotionBlur #\d+\.shutter: expected number in \(0,1\]/);
  assert.throws(() => new MotionBlur({ at: 3 as never }), /MotionBlur #\d+\.at: expected a function/);
  assert.throws(() => new MotionBlur({ progressive: true }), /MotionBlur #\d+\.progressive/);
  assert.throws(() => new BlurFilter({ radius: 0 }), /BlurFilter #\d+\.radius/);
  assert.throws(() => new ToneMapping({ exposure: -2 }), /ToneMapping #\d+\.exposure/);
  assert.throws(() => new DepthEdgesFilter({ color: [1, 0, 0] as never }), /DepthEdgesFilter #\d+\.color/);
  const dof = new DepthOfField();
  assert.throws(() => {
    dof.focusDistance = Number.NaN;
  }, /DepthOfField #\d+\.focusDistance/);

  const renderer = new Renderer(device);
  const scene = focusScene();
  scene.effects = [new DepthOfField({ name: 'lens', samples: 2 }), new DepthEdgesFilter({ name: 'ink' })];
  assert.throws(
    () => renderer.render(scene, camera),
    (e: unknown) =>
      e instanceof PassPlanningError &&
      /DepthEdgesFilter "ink" reads the scene's depth, but DepthOfField "lens" before it combines several views/.test(
        e.message,
      ),
  );
  const plain = render(renderer, scene, camera, []);
  const again = render(new Renderer(device), scene, camera, []);
  assert.equal(maxDiff(plain, again), 0, 'the context renders as before');
});

test('the scene file carries every global effect and round-trips it', () => {
  const json = {
    effects: [
      { type: 'depth-of-field', name: 'lens', aperture: 0.2, focusDistance: 4, samples: 12, mode: 'image' },
      { type: 'supersampling', samples: 6, progressive: true, maxSamples: 60 },
      { type: 'stereo', mode: 'side-by-side', eyeSeparation: 0.1, convergence: 3 },
      { type: 'motion-blur', samples: 5, shutter: 0.25, mode: 'geometry' },
      { type: 'blur', radius: 3 },
      { type: 'sharpen', amount: 0.5 },
      { type: 'depth-edges', color: [1, 0, 0, 1], threshold: 0.1 },
      { type: 'tone-mapping', operator: 'reinhard', exposure: 2 },
      { type: 'greyscale', amount: 0.5 },
    ],
    children: [],
  };
  const { scene } = loadScene(json);
  assert.deepEqual(
    scene.effects.map((e) => e.kind),
    [
      'DepthOfField',
      'Supersampling',
      'Stereo',
      'MotionBlur',
      'BlurFilter',
      'SharpenFilter',
      'DepthEdgesFilter',
      'ToneMapping',
      'GreyscaleFilter',
    ],
  );
  const [lens, ss, stereo, motion, blur, sharpen, edges, tone] = scene.effects as [
    DepthOfField,
    Supersampling,
    Stereo,
    MotionBlur,
    BlurFilter,
    SharpenFilter,
    DepthEdgesFilter,
    ToneMapping,
  ];
  assert.deepEqual(
    [lens.name, lens.aperture, lens.focusDistance, lens.samples, lens.mode],
    ['lens', 0.2, 4, 12, 'image'],
  );
  assert.deepEqual([ss.samples, ss.progressive, ss.maxSamples], [6, true, 60]);
  assert.deepEqual([stereo.mode, stereo.eyeSeparation, stereo.convergence], ['side-by-side', 0.1, 3]);
  assert.deepEqual([motion.samples, motion.shutter, motion.at, motion.mode], [5, 0.25, undefined, 'geometry']);
  assert.deepEqual(
    [blur.radius, sharpen.amount, edges.color, edges.threshold, tone.operator, tone.exposure],
    [3, 0.5, [1, 0, 0, 1], 0.1, 'reinhard', 2],
  );
  const saved = saveScene(scene);
  assert.deepEqual(saveScene(loadScene(JSON.parse(JSON.stringify(saved))).scene), saved, 'save is a fixpoint');
  assert.deepEqual(saved.effects, [
    { type: 'depth-of-field', name: 'lens', aperture: 0.2, focusDistance: 4, samples: 12, mode: 'image' },
    { type: 'supersampling', samples: 6, progressive: true, maxSamples: 60 },
    { type: 'stereo', mode: 'side-by-side', eyeSeparation: 0.1, convergence: 3 },
    { type: 'motion-blur', samples: 5, shutter: 0.25, mode: 'geometry' },
    { type: 'blur', radius: 3 },
    { type: 'sharpen', amount: 0.5 },
    { type: 'depth-edges', color: [1, 0, 0, 1], threshold: 0.1 },
    { type: 'tone-mapping', operator: 'reinhard', exposure: 2 },
    { type: 'greyscale', amount: 0.5 },
  ]);
  assert.throws(
    () => loadScene({ effects: [{ type: 'depth-of-field', aperture: -1 }] }),
    /scene\.effects\[0\]\.aperture/,
  );
  assert.throws(() => loadScene({ effects: [{ type: 'stereo', separation: 1 }] }), /scene\.effects\[0\]\.separation/);
  assert.throws(
    () => loadScene({ effects: [{ type: 'bokeh' }] }),
    /unknown global effect "bokeh"; known types: .*depth-of-field/,
  );
});
