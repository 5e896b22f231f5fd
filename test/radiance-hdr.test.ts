/**
 * Radiance HDR decoding: files written here by Ward's encoding (flat rows and the
 * per-channel run-length rows), decoded and compared with the radiance written; the
 * header's exposure; errors naming the file; and a decoded uniform white file as an
 * environment light (the white furnace).
 */
import assert from 'node:assert/strict';
import { describe, test } from 'node:test';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { EnvironmentLight } from '../src/scene/environment-light.js';
import { sphere } from '../src/scene/generators.js';
import { PBRShading } from '../src/scene/pbr-shading.js';
import { decodeRadianceHDR } from '../src/scene/radiance-hdr.js';
import { InvalidValueError } from '../src/scene/errors.js';
import { Scene } from '../src/scene/scene.js';
import { Shape } from '../src/scene/shape.js';
import { Renderer } from '../src/renderer.js';
import { hdrFile } from './helpers/hdr-file.js';

/** A sky with smooth gradients, a flat band (runs) and a bright spot of radiance 50. */
const sky = (x: number, y: number): [number, number, number] =>
  y < 4 ? [0.5, 0.5, 0.5] : x === 9 && y === 6 ? [50, 40, 30] : [0.01 + x * 0.05, 0.2 + y * 0.1, 1.5 - x * 0.02];

describe('Radiance HDR decoding', () => {
  for (const rle of [false, true]) {
    test(`a ${rle ? 'run-length encoded' : 'flat'} file decodes to the radiance written, within RGBE's precision`, () => {
      const [width, height] = [40, 12];
      const image = decodeRadianceHDR(hdrFile(width, height, sky, { rle }), 'sky.hdr');
      assert.equal(image.width, width);
      assert.equal(image.height, height);
      let worst = 0;
      for (let y = 0; y < height; y++)
        for (let x = 0; x < width; x++) {
          const expected = sky(x, y);
          const max = Math.max(...expected);
          for (let c = 0; c < 3; c++)
            worst = Math.max(worst, Math.abs(image.data[(y * width + x) * 3 + c]! - expected[c]!) / max);
        }
      console.log(
        `# ${rle ? 'RLE' : 'flat'} .hdr ${width}×${height}: worst error ${(worst * 256).toFixed(2)}/256 of the pixel's largest channel`,
      );
      // One mantissa step of the shared exponent, halved by Ward's rounding on decode.
      assert.ok(worst <= 1 / 256 + 1e-9, `worst error ${worst} of the largest channel`);
    });
  }

  test("the header's EXPOSURE is divided out", () => {
    const image = decodeRadianceHDR(
      hdrFile(8, 1, () => [2, 2, 2], { rle: true, header: ['EXPOSURE=4'] }),
      'lit.hdr',
    );
    assert.ok(Math.abs(image.data[0]! - 0.5) < 0.5 / 128, `got ${image.data[0]}`);
  });

  test('files that are not Radiance RGBE are refused naming the file and the problem', () => {
    // Rows 4 and 5 are gradients, long literal runs: cut short, the file still looks long enough until row 5.
    const good = hdrFile(16, 6, sky, { rle: true });
    assert.throws(
      () => decodeRadianceHDR(Buffer.from('\x89PNG\r\n'), 'a.png'),
      (e: unknown) => {
        assert.ok(e instanceof InvalidValueError);
        assert.match(e.message, /^HDR image "a\.png"\.bytes: starts with/);
        return true;
      },
    );
    assert.throws(
      () => decodeRadianceHDR(good.subarray(0, good.length - 5), 'cut.hdr'),
      /"cut\.hdr"\.bytes: ends in row 5/,
    );
    const xyz = Buffer.from('#?RADIANCE\nFORMAT=32-bit_rle_xyze\n\n-Y 1 +X 1\n\0\0\0\0', 'latin1');
    assert.throws(() => decodeRadianceHDR(xyz, 'xyz.hdr'), /only 32-bit_rle_rgbe/);
    const flipped = Buffer.from('#?RADIANCE\n\n+Y 1 +X 1\n\0\0\0\0', 'latin1');
    assert.throws(() => decodeRadianceHDR(flipped, 'up.hdr'), /top-down/);
  });

  test('hostile headers are refused before they are read or allocated for', () => {
    // A binary file without a newline: its first "line" is a megabyte long.
    const binary = new Uint8Array(1 << 20).fill(0x41);
    assert.throws(
      () => decodeRadianceHDR(binary, 'blob.bin'),
      /^InvalidValueError: HDR image "blob\.bin"\.bytes: starts with "A{16}"/,
    );
    const long = Buffer.concat([
      Buffer.from('#?RADIANCE\n# ', 'latin1'),
      Buffer.alloc(1 << 20, 0x41),
      Buffer.from('\n'),
    ]);
    assert.throws(
      () => decodeRadianceHDR(long, 'long.hdr'),
      (e: unknown) =>
        e instanceof InvalidValueError && /"long\.hdr"\.bytes: has a header line longer than 4096/.test(e.message),
    );
    // 10¹⁰ pixels claimed in a few bytes: 120 GB of floats if allocated first.
    const huge = Buffer.from('#?RADIANCE\n\n-Y 100000 +X 100000\n\0\0\0\0', 'latin1');
    assert.throws(
      () => decodeRadianceHDR(huge, 'huge.hdr'),
      (e: unknown) =>
        e instanceof InvalidValueError && /"huge\.hdr"\.bytes: is 100000×100000, more than/.test(e.message),
    );
    // Within the pixel limit but far more rows than the bytes can hold.
    const tall = Buffer.from('#?RADIANCE\n\n-Y 8000 +X 8000\n\0\0\0\0', 'latin1');
    assert.throws(
      () => decodeRadianceHDR(tall, 'tall.hdr'),
      (e: unknown) =>
        e instanceof InvalidValueError &&
        /"tall\.hdr"\.bytes: is 8000×8000 but 4 bytes of pixels cannot hold/.test(e.message),
    );
  });

  test('a decoded uniform white file lights a metal sphere white (the white furnace)', () => {
    const size = 48;
    const device = createHeadlessDevice(size, size);
    const renderer = new Renderer(device);
    try {
      const white = decodeRadianceHDR(
        hdrFile(32, 16, () => [1, 1, 1], { rle: true }),
        'white.hdr',
      );
      const scene = new Scene(
        [
          new EnvironmentLight({ equirectangular: white }),
          new PBRShading({ metallic: 1, roughness: 0.5 }),
          new Shape(sphere({ radius: 1, widthSegments: 64, heightSegments: 32 }), { material: { diffuse: [1, 1, 1] } }),
        ],
        { background: [0, 0, 0, 1] },
      );
      renderer.render(
        scene,
        new PerspectiveCamera({ position: [0, 0, 3], target: [0, 0, 0], fovY: 0.8, near: 0.1, far: 10 }),
      );
      const pixels = device.readPixels();
      const centre = (size / 2) * size + size / 2;
      const rgb = [0, 1, 2].map((c) => pixels[4 * centre + c]!);
      console.log(`# white .hdr furnace: centre pixel ${rgb.join(', ')}`);
      // Decoded white is 128.5 / 128 ≈ 1.004 (Ward's rounding): white, within the furnace test's 1/255.
      for (const v of rgb) assert.ok(v >= 254, `centre channel ${v}/255`);
    } finally {
      renderer.dispose();
      device.dispose();
    }
  });
});
