/**
 * Input a careless or hostile user may give: prototype names where the loader looks
 * names up, tiny files asking for huge meshes, and large embedded glTF buffers. Each
 * case is refused with a typed error naming its JSON path, or loaded within a memory
 * bound, instead of a raw JavaScript error, minutes of work or gigabytes.
 */
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { test } from 'node:test';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { decodePngImage, loadGLTF } from '../src/gltf-node.js';
import { encodePng } from '../src/png.js';
import { imageHeaderSize } from '../src/scene/gltf-images.js';
import { sampleGLTF } from './helpers/fuzz-inputs.js';
import { Renderer } from '../src/renderer.js';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { Group } from '../src/scene/group.js';
import { DirectionalLight } from '../src/scene/light.js';
import type { SceneNode } from '../src/scene/node.js';
import { Scene } from '../src/scene/scene.js';
import { Shape } from '../src/scene/shape.js';
import { SceneError, SceneFileError } from '../src/scene/errors.js';
import {
  box,
  cone,
  cylinder,
  MAX_GENERATED_VERTICES,
  plane,
  sphere,
  torus,
  withVertexBudget,
} from '../src/scene/generators.js';
import { HighlightStyles } from '../src/scene/highlight.js';
import { Material } from '../src/scene/material.js';
import { type JsonObject, loadScene, saveScene } from '../src/scene/scene-file.js';

const here = dirname(fileURLToPath(import.meta.url));
const PROTOTYPE_KEYS = ['constructor', '__proto__', 'toString', 'hasOwnProperty', 'valueOf', 'isPrototypeOf'];

/** Parses, so that `__proto__` is an own key as in a file, not the literal's prototype. */
const file = (text: string): unknown => JSON.parse(text);

test('prototype names as types, keys and values are refused with SceneFileError naming the path', () => {
  for (const key of PROTOTYPE_KEYS) {
    const k = JSON.stringify(key);
    const cases: [string, string][] = [
      [`{"effects":[{"type":${k}}]}`, 'scene.effects[0].type'],
      [`{"children":[{"type":${k}}]}`, 'scene.children[0].type'],
      [`{"children":[{"type":"shape","geometry":{"type":${k}}}]}`, 'scene.children[0].geometry.type'],
      [`{"children":[{"type":"group",${k}:1}]}`, `scene.children[0].${key}`],
      [`{"camera":{"type":${k}}}`, 'scene.camera.type'],
      [`{"children":[{"type":"use","ref":${k}}]}`, 'scene.children[0].ref'],
      [`{"transparency":${k}}`, 'scene.transparency'],
    ];
    for (const [text, path] of cases) {
      assert.throws(
        () => loadScene(file(text)),
        (e: unknown) => e instanceof SceneFileError && e.path.startsWith(path),
        `${text} is refused at ${path}`,
      );
    }
  }
});

test('a style named like a prototype key is a style, not a prototype', () => {
  const loaded = loadScene(file('{"highlightStyles":{"__proto__":[{"type":"halo"}],"constructor":[]}}'));
  const sheet = loaded.scene.highlightStyles;
  assert.ok(sheet instanceof HighlightStyles);
  assert.deepEqual([...sheet.styles].sort(), ['__proto__', 'constructor']);
});

test('an option named like a prototype key gets no hint from Object.prototype', () => {
  assert.throws(
    () => new Material(file('{"constructor":1}') as never),
    (e: unknown) => e instanceof SceneError && !/native code|function/.test(e.message) && /constructor/.test(e.message),
  );
});

test('the 83-byte file asking for a 100,000-segment sphere is refused before it allocates', () => {
  const text = '{"children":[{"type":"shape","geometry":{"type":"sphere","widthSegments":100000}}]}';
  assert.equal(text.length, 83);
  const start = performance.now();
  assert.throws(
    () => loadScene(file(text)),
    (e: unknown) =>
      e instanceof SceneFileError &&
      e.path === 'scene.children[0].geometry.widthSegments' &&
      /1,048,576 vertices \(the maxVertices option\), not 1,700,015 vertices/.test(e.message),
  );
  console.log(`refused in ${(performance.now() - start).toFixed(1)} ms`);
  // The budget is the whole file's: two meshes within it one by one can exceed it together.
  const two = {
    children: [0, 1].map(() => ({ type: 'shape', geometry: { type: 'plane', widthSegments: 20, heightSegments: 20 } })),
  };
  assert.throws(
    () => loadScene(two, { maxVertices: 600 }),
    /scene\.children\[1\]\.geometry\.widthSegments: .*budget of 600 vertices.*after 441 already loaded/,
  );
  assert.doesNotThrow(() => loadScene(two, { maxVertices: 882 }));
  const listed = { children: [{ type: 'shape', geometry: { type: 'mesh', positions: new Array(30).fill(0) } }] };
  assert.throws(
    () => loadScene(listed, { maxVertices: 9 }),
    (e: unknown) => e instanceof SceneFileError && e.path === 'scene.children[0].geometry.positions',
  );
});

test('each generator charges exactly the vertices it makes', () => {
  const makers: [string, () => { positions: Float32Array }][] = [
    ['box', () => box()],
    ['sphere', () => sphere({ widthSegments: 7, heightSegments: 5 })],
    ['cylinder', () => cylinder({ radialSegments: 9 })],
    ['open cylinder', () => cylinder({ radialSegments: 9, capped: false })],
    ['cone', () => cone({ radialSegments: 11 })],
    ['torus', () => torus({ radialSegments: 5, tubularSegments: 13 })],
    ['plane', () => plane({ widthSegments: 4, heightSegments: 3 })],
  ];
  for (const [name, make] of makers) {
    const count = make().positions.length / 3;
    assert.doesNotThrow(() => withVertexBudget(count, make), `${name} fits a budget of its ${count} vertices`);
    assert.throws(() => withVertexBudget(count - 1, make), /maxVertices/, `${name} does not fit ${count - 1}`);
  }
  // Outside a load only the per-mesh limit applies.
  assert.throws(
    () => sphere({ widthSegments: 1 << 20, heightSegments: 1 << 10 }),
    (e: unknown) => {
      return e instanceof SceneError && e.message.includes(MAX_GENERATED_VERTICES.toLocaleString('en'));
    },
  );
});

/** A triangle's positions at `offset` in a buffer of `offset + 36 + tail` bytes, embedded as base64. */
function triangleGLTF(offset: number, tail: number, unpadded = false): { json: string; positions: number[] } {
  const positions = [0.25, 0, -1, 1, 0.5, 0, 0, 1, 0.75];
  const n = offset + 36 + tail;
  const bytes = new Uint8Array(n);
  for (let i = 0; i < n; i++) bytes[i] = (i * 151 + 7) & 255;
  bytes.set(new Uint8Array(new Float32Array(positions).buffer), offset);
  let base64 = Buffer.from(bytes).toString('base64');
  if (unpadded) base64 = base64.replace(/=+$/, '');
  const gltf = {
    asset: { version: '2.0' },
    buffers: [{ byteLength: n, uri: `data:application/octet-stream;base64,${base64}` }],
    bufferViews: [{ buffer: 0, byteOffset: offset, byteLength: 36 }],
    accessors: [{ bufferView: 0, componentType: 5126, count: 3, type: 'VEC3', min: [0, 0, -1], max: [1, 1, 0.75] }],
    meshes: [{ primitives: [{ attributes: { POSITION: 0 } }] }],
    nodes: [{ mesh: 0 }],
    scenes: [{ nodes: [0] }],
    scene: 0,
  };
  return { json: JSON.stringify(gltf), positions };
}

test('data: URIs decode exactly, padded or not, at every length', async () => {
  // Three tails give the three lengths modulo 3, so every kind of final base64 group.
  for (const offset of [0, 4, 8]) {
    for (const tail of [0, 1, 2]) {
      for (const unpadded of [false, true]) {
        const { json, positions } = triangleGLTF(offset, tail, unpadded);
        const imported = await loadGLTF(new TextEncoder().encode(json));
        assert.deepEqual([...imported.meshes[0]!.positions], positions, `offset ${offset}, tail ${tail}`);
      }
    }
  }
  const broken = triangleGLTF(0, 0).json.replace(/base64,./, 'base64,*');
  await assert.rejects(loadGLTF(new TextEncoder().encode(broken)), /buffers\[0\].*does not decode \(character "\*"/);
});

test('a 64 MB data: URI loads with peak memory at most 3× its size', () => {
  // In a process of its own: its peak resident size (VmHWM) is the true peak of the decode.
  const { json } = triangleGLTF(0, 48 * 1024 * 1024);
  const dir = mkdtempSync(join(tmpdir(), 'effectgraph-data-uri-'));
  const file = join(dir, 'big.gltf');
  writeFileSync(file, json);
  const run = spawnSync(process.execPath, ['--expose-gc', join(here, 'helpers', 'import-peak-memory.mjs'), file], {
    encoding: 'utf8',
  });
  rmSync(dir, { recursive: true, force: true });
  assert.equal(run.status, 0, run.stderr);
  const { before, peak, fileBytes, shapes } = JSON.parse(run.stdout) as Record<string, number>;
  assert.equal(shapes, 1);
  const ratio = (peak! - before!) / fileBytes!;
  console.log(
    `${(fileBytes! / 2 ** 20).toFixed(1)} MB file: peak memory ${((peak! - before!) / 2 ** 20).toFixed(0)} MB above the process before the import, ${ratio.toFixed(2)}× the file (bound 3×)`,
  );
  assert.ok(ratio <= 3, `peak growth ${ratio.toFixed(2)}× the file, bound 3×`);
});

test('a 100,000-deep chain of groups builds, saves, loads and renders like the shape alone', () => {
  const depth = 100_000;
  let start = performance.now();
  let node: SceneNode = new Shape(box(), { name: 'deep box' });
  for (let i = 0; i < depth; i++) node = new Group([node]);
  const scene = new Scene([new DirectionalLight({ direction: [-0.3, -1, -0.6] }), node]);
  const built = performance.now() - start;
  start = performance.now();
  const saved = saveScene(scene);
  const savedMs = performance.now() - start;
  start = performance.now();
  // The saved object itself: JSON.stringify recurses, JSON.parse does not (a 100,000-deep text parses).
  const loaded = loadScene(saved).scene;
  const loadedMs = performance.now() - start;
  const camera = new PerspectiveCamera({ position: [1.6, 1.3, 2.4], target: [0, 0, 0], near: 0.5, far: 20 });
  const device = createHeadlessDevice(40, 40);
  const renderer = new Renderer(device);
  const image = (s: Scene): Uint8Array => {
    renderer.render(s, camera);
    return device.readPixels();
  };
  const flat = image(new Scene([new DirectionalLight({ direction: [-0.3, -1, -0.6] }), new Shape(box())]));
  start = performance.now();
  const deep = image(scene);
  const renderedMs = performance.now() - start;
  const reloaded = image(loaded);
  console.log(
    `${depth} deep: built in ${built.toFixed(0)} ms, saved ${savedMs.toFixed(0)} ms, loaded ${loadedMs.toFixed(0)} ms, rendered ${renderedMs.toFixed(0)} ms`,
  );
  assert.ok(
    flat.some((v, i) => i % 4 !== 3 && v > 0),
    'the box is drawn',
  );
  assert.deepEqual(deep, flat, 'the deep chain renders as the shape alone');
  assert.deepEqual(reloaded, flat, 'the saved and loaded chain renders as the shape alone');
  // Changes deep down still reach the top: the version tracking is a loop too.
  const before = scene.deepVersion();
  (node as Group).children[0]!.name = 'renamed';
  assert.notEqual(scene.deepVersion(), before);
  renderer.dispose();
  device.dispose();
});

test('loading deep files keeps a recursive reading’s checks: first problem first, cycles refused at once', () => {
  // A use of an ancestor from 20,000 levels below is a cycle, found without descending again.
  let text = '{"type":"use","ref":"top"}';
  for (let i = 0; i < 20_000; i++) text = `{"type":"group","children":[${text}]}`;
  text = text.replace('{"type":"group"', '{"type":"group","id":"top"');
  assert.throws(
    () => loadScene(file(`{"children":[${text}]}`)),
    (e: unknown) => e instanceof SceneFileError && /cycle/.test(e.message),
  );
  // Errors come in file order, a group's own before its children's.
  assert.throws(
    () => loadScene({ children: [{ type: 'bogus' }, { type: 'group', children: [{ type: 'nope' }] }] }),
    (e: unknown) => e instanceof SceneFileError && e.path === 'scene.children[0].type',
  );
  assert.throws(
    () => loadScene({ children: [{ type: 'group', bad: 1, children: [{ type: 'nope' }] }] }),
    (e: unknown) => e instanceof SceneFileError && e.path === 'scene.children[0].bad',
  );
  // A caller's object that contains itself is refused, not followed forever.
  const cyclic: { type: string; children: unknown[] } = { type: 'group', children: [] };
  cyclic.children.push(cyclic);
  assert.throws(
    () => loadScene({ children: [cyclic] }),
    (e: unknown) =>
      e instanceof SceneFileError && e.path === 'scene.children[0].children[0]' && /cyclic/.test(e.message),
  );
});

test('a group of 150,000 children saves (no argument-list spread)', () => {
  const wide = new Group(Array.from({ length: 150_000 }, () => new Shape(box())));
  const saved = saveScene(new Scene([wide]));
  assert.equal(((saved.children as JsonObject[])[0]!.children as unknown[]).length, 150_000);
});

test('data: URIs wrapped with whitespace decode; a texture without a source image is refused where it is used', async () => {
  const { json, positions } = triangleGLTF(4, 2);
  const wrapped = json.replace(
    /base64,([A-Za-z0-9+/=]+)/,
    (_, digits: string) => `base64,${digits.replace(/(.{8})/g, '$1\\n ')}`,
  );
  assert.notEqual(wrapped, json);
  const imported = await loadGLTF(new TextEncoder().encode(wrapped));
  assert.deepEqual([...imported.meshes[0]!.positions], positions);
  const gltf = JSON.parse(json) as Record<string, unknown>;
  gltf.textures = [{}];
  await assert.doesNotReject(
    loadGLTF(new TextEncoder().encode(JSON.stringify(gltf))),
    'an unused texture without source loads',
  );
  gltf.materials = [{ name: 'webp only', pbrMetallicRoughness: { baseColorTexture: { index: 0 } } }];
  (gltf.meshes as { primitives: { material?: number }[] }[])[0]!.primitives[0]!.material = 0;
  await assert.rejects(
    loadGLTF(new TextEncoder().encode(JSON.stringify(gltf))),
    /materials\[0\] "webp only"\.pbrMetallicRoughness\.baseColorTexture: uses textures\[0\], which has no source image/,
  );
});

test('an image larger than maxTextureSize is refused from its header, before its pixels are decoded', async () => {
  const png = (width: number, height: number): Uint8Array => {
    const bytes = new Uint8Array(33);
    const view = new DataView(bytes.buffer);
    bytes.set([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]);
    view.setUint32(8, 13);
    view.setUint32(12, 0x49484452); // IHDR
    view.setUint32(16, width);
    view.setUint32(20, height);
    return bytes;
  };
  assert.deepEqual(imageHeaderSize(png(40_000, 3)), { width: 40_000, height: 3 });
  const jpeg = Uint8Array.from([
    0xff, 0xd8, 0xff, 0xe0, 0, 4, 0, 0, 0xff, 0xc0, 0, 11, 8, 0x01, 0x2c, 0x02, 0x58, 3, 0,
  ]);
  assert.deepEqual(imageHeaderSize(jpeg), { width: 600, height: 300 });
  assert.equal(imageHeaderSize(Uint8Array.from([1, 2, 3])), undefined);
  const encoder = new TextEncoder();
  let decoded = 0;
  const decodeImage = (bytes: Uint8Array, mimeType: string, subject: string) => {
    decoded++;
    return decodePngImage(bytes, mimeType, subject);
  };
  const huge = JSON.stringify(sampleGLTF(png(40_000, 3)));
  await assert.rejects(
    loadGLTF(encoder.encode(huge), { decodeImage }),
    /images\[0\]: is 40000×3 pixels, more than maxTextureSize \(16384\)/,
  );
  assert.equal(decoded, 0, 'the decoder never saw the huge image');
  const small = JSON.stringify(sampleGLTF(encodePng(new Uint8Array(4 * 4 * 4).fill(200), 4, 4)));
  await assert.doesNotReject(loadGLTF(encoder.encode(small), { decodeImage }));
  await assert.rejects(
    loadGLTF(encoder.encode(small), { decodeImage, maxTextureSize: 2 }),
    /is 4×4 pixels, more than maxTextureSize \(2\)/,
  );
});

test('maxBytes bounds what an import brings in: buffers, images and their pixels, each refused before it is allocated', async () => {
  // A 3 MB embedded buffer against a 1 MB budget: refused from the base64's length, before decoding.
  const { json } = triangleGLTF(0, 3 * 2 ** 20);
  await assert.rejects(
    loadGLTF(json, { maxBytes: 2 ** 20 }),
    /^GLTFImportError: buffers\[0\]: decodes to 3145764 bytes, which would bring the import to 3145764, more than maxBytes \(1048576\)/,
  );
  await assert.doesNotReject(loadGLTF(json, { maxBytes: 4 * 2 ** 20 }));
  // The same bytes as an external resource.
  const external = JSON.parse(json) as { buffers: { uri: string }[] };
  const bytes = Buffer.from(external.buffers[0]!.uri.split(',')[1]!, 'base64');
  external.buffers[0]!.uri = 'big.bin';
  await assert.rejects(
    loadGLTF(JSON.stringify(external), { resources: { 'big.bin': bytes }, maxBytes: 2 ** 20 }),
    /buffers\[0\]: holds 3145764 bytes, which would bring the import to 3145764, more than maxBytes/,
  );
  // A 4 × 4 PNG is 64 bytes of pixels: the header's size is charged before the decoder runs.
  let decoded = 0;
  const decodeImage = (image: Uint8Array, mimeType: string, subject: string) => {
    decoded++;
    return decodePngImage(image, mimeType, subject);
  };
  const png = encodePng(new Uint8Array(4 * 4 * 4).fill(200), 4, 4);
  const sample = sampleGLTF(png) as { buffers: { byteLength: number }[] };
  const textured = new TextEncoder().encode(JSON.stringify(sample));
  // Room for the buffer and the PNG as stored (its base64 charged at ¾ of its length, rounded down), not for its pixels.
  const stored = sample.buffers[0]!.byteLength + Math.floor((Buffer.from(png).toString('base64').length * 3) / 4);
  await assert.doesNotReject(loadGLTF(textured, { decodeImage, maxBytes: stored + 64 }));
  await assert.rejects(
    loadGLTF(textured, { decodeImage, maxBytes: stored + 63 }),
    /images\[0\]: decodes to 64 bytes, which would bring the import to \d+, more than maxBytes/,
  );
  assert.equal(decoded, 1, 'only the import within the budget decoded its image');
  for (const value of [-1, Number.NaN, '1GB'])
    await assert.rejects(
      loadGLTF(json, { maxBytes: value as number }),
      /options\.maxBytes: expected a number of bytes ≥ 0/,
    );
});
