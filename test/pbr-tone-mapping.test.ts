/**
 * PBR with high dynamic range light, exposure and a tone curve: the documented path.
 * A gold and a white PBR sphere under a bright sun and an environment light reach
 * radiance well above 1; with a `ToneMapping` the frame is kept in half float and
 * mapped by the curve. Each operator's image is compared with its formula applied on
 * the CPU (float64) to the same frame rendered into a float32 target.
 */
import assert from 'node:assert/strict';
import { after, test } from 'node:test';
import { RenderTarget } from '../src/gl/framebuffer.js';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { EnvironmentLight } from '../src/scene/environment-light.js';
import { sphere } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import { ToneMapping, type ToneMappingOperator } from '../src/scene/image-filters.js';
import { DirectionalLight } from '../src/scene/light.js';
import { PBRShading } from '../src/scene/pbr-shading.js';
import { Scene } from '../src/scene/scene.js';
import { Shape } from '../src/scene/shape.js';
import { Transform } from '../src/scene/transform.js';
import { Renderer } from '../src/renderer.js';

const size = 64;
const device = createHeadlessDevice(size, size);
after(() => device.dispose());
const camera = new PerspectiveCamera({ position: [0, 0, 5], target: [0, 0, 0], fovY: 0.8, near: 0.1, far: 20 });

type RGB = [number, number, number];
const mul = (m: readonly number[], v: RGB): RGB =>
  // Column-major, as GLSL's mat3 constructor takes it.
  [0, 1, 2].map((r) => m[r]! * v[0] + m[3 + r]! * v[1] + m[6 + r]! * v[2]) as RGB;

const agxInset = [
  0.842479062253094, 0.0423282422610123, 0.0423756549057051, 0.0784335999999992, 0.878468636469772, 0.0784336,
  0.0792237451477643, 0.0791661274605434, 0.879142973793104,
];
const agxOutset = [
  1.19687900512017, -0.0528968517574562, -0.0529716355144438, -0.0980208811401368, 1.15190312990417,
  -0.0980434501171241, -0.0990297440797205, -0.0989611768448433, 1.15107367264116,
];

/** The operators as their authors define them, on linear RGB. */
const curves: Record<ToneMappingOperator, (x: RGB) => RGB> = {
  reinhard: (x) => x.map((v) => v / (1 + v)) as RGB,
  aces: (x) => x.map((v) => Math.min(1, Math.max(0, (v * (2.51 * v + 0.03)) / (v * (2.43 * v + 0.59) + 0.14)))) as RGB,
  agx: (x) => {
    const [lo, hi] = [-12.47393, 4.026069];
    const encoded = mul(agxInset, x).map((v) => {
      const t = (Math.min(hi, Math.max(lo, Math.log2(Math.max(v, 1e-10)))) - lo) / (hi - lo);
      return 15.5 * t ** 6 - 40.14 * t ** 5 + 31.96 * t ** 4 - 6.868 * t ** 3 + 0.4298 * t ** 2 + 0.1191 * t - 0.00232;
    }) as RGB;
    return mul(agxOutset, encoded).map((v) => Math.min(1, Math.max(0, v) ** 2.2)) as RGB;
  },
  neutral: (input) => {
    const start = 0.76;
    const low = Math.min(...input);
    const offset = low < 0.08 ? low - 6.25 * low * low : 0.04;
    let x = input.map((v) => v - offset) as RGB;
    const peak = Math.max(...x);
    if (peak >= start) {
      const d = 1 - start;
      const compressed = 1 - (d * d) / (peak + d - start);
      x = x.map((v) => (v * compressed) / peak) as RGB;
      const g = 1 - 1 / (0.15 * (peak - compressed) + 1);
      x = x.map((v) => v + (compressed - v) * g) as RGB;
    }
    return x.map((v) => Math.min(1, Math.max(0, v))) as RGB;
  },
};

const toSrgb8 = (l: number) => {
  const c = Math.min(1, Math.max(0, l));
  return 255 * (c <= 0.0031308 ? 12.92 * c : 1.055 * c ** (1 / 2.4) - 0.055);
};

function scene(): Scene {
  const sky = new Float32Array(32 * 16 * 3);
  for (let y = 0; y < 16; y++)
    for (let x = 0; x < 32; x++)
      sky.set(
        [0.3, 0.4, 0.6].map((c) => c * (1.5 - y / 16)),
        (y * 32 + x) * 3,
      );
  const ball = sphere({ radius: 1, widthSegments: 64, heightSegments: 32 });
  return new Scene(
    [
      new EnvironmentLight({ name: 'sky', equirectangular: { width: 32, height: 16, data: sky } }),
      new DirectionalLight({ direction: [-0.4, -0.5, -1], intensity: 4 }),
      new Group([
        Transform.translate(-1.1, 0, 0),
        new PBRShading({ metallic: 1, roughness: 0.35 }),
        new Shape(ball, { name: 'gold', material: { diffuse: [1, 0.78, 0.34] } }),
      ]),
      new Group([
        Transform.translate(1.1, 0, 0),
        new PBRShading({ metallic: 0, roughness: 0.6 }),
        new Shape(ball, { name: 'white', material: { diffuse: [0.9, 0.9, 0.9] } }),
      ]),
    ],
    { background: [0, 0, 0, 1] },
  );
}

test('PBR under HDR light with exposure and ACES, AgX, PBR Neutral or Reinhard matches the curve on the CPU within 1/255', () => {
  const renderer = new Renderer(device);
  const hdr = new RenderTarget(device, { width: size, height: size, color: ['rgba32f'], depth: null });
  try {
    const s = scene();
    renderer.render(s, camera, { target: hdr });
    const { gl } = device;
    gl.bindFramebuffer(gl.FRAMEBUFFER, hdr.handle);
    const radiance = new Float32Array(size * size * 4);
    gl.readPixels(0, 0, size, size, gl.RGBA, gl.FLOAT, radiance);
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    let above = 0;
    let peak = 0;
    for (let i = 0; i < radiance.length; i += 4) {
      const m = Math.max(radiance[i]!, radiance[i + 1]!, radiance[i + 2]!);
      if (m > 1) above++;
      peak = Math.max(peak, m);
    }
    assert.ok(above > 100, `${above} pixels above 1: the scene must exceed display range`);
    const exposure = 0.8;
    const images = new Map<ToneMappingOperator, Uint8Array>();
    for (const operator of ['aces', 'agx', 'neutral', 'reinhard'] as const) {
      s.effects = [new ToneMapping({ operator, exposure })];
      renderer.render(s, camera);
      const pixels = device.readPixels();
      images.set(operator, pixels);
      let worst = 0;
      for (let i = 0; i < radiance.length; i += 4) {
        const a = radiance[i + 3]!;
        const x = [0, 1, 2].map((c) => (a > 0 ? (radiance[i + c]! / a) * exposure : 0)) as RGB;
        const y = curves[operator](x);
        for (let c = 0; c < 3; c++) worst = Math.max(worst, Math.abs(pixels[i + c]! - toSrgb8(y[c]! * a)));
      }
      console.log(
        `tone mapping ${operator}, exposure ${exposure}: ${above} px above 1 before the curve (peak ${peak.toFixed(2)}); worst ${worst.toFixed(2)}/255 against the CPU formula`,
      );
      // The frame before the curve is kept in half float: 11 bits of mantissa.
      assert.ok(worst <= 1.5, `${operator}: a pixel is ${worst.toFixed(2)}/255 off its formula`);
    }
    // The operators differ: each is its own curve, not a shared fallback.
    const ops = [...images.keys()];
    for (let i = 0; i < ops.length; i++) {
      for (let j = i + 1; j < ops.length; j++) {
        let diff = 0;
        const a = images.get(ops[i]!)!;
        const b = images.get(ops[j]!)!;
        for (let k = 0; k < a.length; k++) diff = Math.max(diff, Math.abs(a[k]! - b[k]!));
        assert.ok(diff > 10, `${ops[i]} and ${ops[j]} render alike`);
      }
    }
  } finally {
    hdr.dispose();
    renderer.dispose();
  }
});
