/**
 * Seeded fuzzing of the scene-file loader, the glTF importer and the renderer. Each
 * run takes a fixed seed and the day's rotating seed (printed, so a failure can be
 * repeated with FUZZ_SEED). An input may be refused, but only with the library's
 * typed errors; no raw JavaScript error, no input that runs past its time budget, no
 * GL error left on the context, and after every refusal a known scene still renders
 * its reference image.
 */
import assert from 'node:assert/strict';
import { patient } from './helpers/patience.js';
import { readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { test } from 'node:test';
import { fileURLToPath } from 'node:url';
import { GLError } from '../src/gl/errors.js';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { decodePngImage, GLTFImportError, loadGLTF } from '../src/gltf-node.js';
import { encodePng } from '../src/png.js';
import { Renderer } from '../src/renderer.js';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { SceneError } from '../src/scene/errors.js';
import { Scene } from '../src/scene/scene.js';
import { effectFileTypes } from '../src/scene/global-effect-file-types.js';
import { loadScene, sceneFileVocabulary } from '../src/scene/scene-file.js';
import { PassPlanningError } from '../src/techniques/core/pass-planner.js';
import type { Camera } from '../src/scene/camera.js';
import { daySeed, mutate, pick, random, sampleGLTF } from './helpers/fuzz-inputs.js';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const corpus = [
  join(root, 'demos', 'scenes', 'basic.json'),
  join(root, 'demos', 'scenes', 'effects.json'),
  join(root, 'test', 'fuzz-corpus', 'rich-scene.json'),
].map((file) => JSON.parse(readFileSync(file, 'utf8')));

/** Every type name the loader knows, and choices of its options, from its own vocabulary. */
const SCENE_TYPES = [
  ...sceneFileVocabulary.nodeTypes,
  ...sceneFileVocabulary.geometryTypes,
  ...sceneFileVocabulary.cameraTypes,
  ...Object.keys(effectFileTypes),
  ...['shadow-map', 'shadow-volume', 'soft-shadow-map', 'auto', 'sorted', 'depth-peeling'],
];
/** Every key the loader knows. */
const SCENE_KEYS = [...new Set(Object.values(sceneFileVocabulary.keys).flat())];

const GLTF_TYPES = [
  'VEC2',
  'VEC3',
  'VEC4',
  'SCALAR',
  'MAT4',
  'perspective',
  'orthographic',
  'spot',
  'point',
  'directional',
  'BLEND',
  'MASK',
  'OPAQUE',
];
const GLTF_KEYS = [
  'buffer',
  'bufferView',
  'byteOffset',
  'byteLength',
  'byteStride',
  'componentType',
  'count',
  'normalized',
  'sparse',
  'min',
  'max',
  'indices',
  'material',
  'mode',
  'targets',
  'mesh',
  'skin',
  'camera',
  'children',
  'matrix',
  'rotation',
  'scale',
  'translation',
  'source',
  'sampler',
  'index',
  'texCoord',
  'uri',
  'mimeType',
  'extensions',
  'extensionsRequired',
  'alphaCutoff',
  'emissiveTexture',
  'normalTexture',
  'occlusionTexture',
  'nodes',
  'scene',
  'scenes',
  'weights',
];

/** Per-input budget: far beyond any input's normal cost, to catch runaways only. */
const INPUT_BUDGET_MS = 20_000;

const seeds = process.env.FUZZ_SEED ? [Number(process.env.FUZZ_SEED)] : [20261223, daySeed()];

/** The library's own errors: what a refusal may throw. */
function isTyped(error: unknown): boolean {
  return (
    error instanceof SceneError ||
    error instanceof GLError ||
    error instanceof PassPlanningError ||
    error instanceof GLTFImportError
  );
}

/** One fuzzed format: how to make an input and load it; `odd` names a typed refusal that still fails the run. */
interface FuzzTarget {
  readonly what: string;
  readonly seedOffset: number;
  readonly camera: Camera;
  input(rng: () => number): string;
  load(text: string): Promise<{ scene: Scene; camera?: Camera }>;
  odd?(error: unknown): boolean;
}

/**
 * Loads 2,000 inputs per seed, renders a quarter of what loads, and asserts: no raw
 * JavaScript error, no GL error left, no input past its budget, the known scene's
 * reference image after every refusal at render, and no `odd` refusal.
 */
async function fuzz(target: FuzzTarget): Promise<void> {
  const device = createHeadlessDevice(24, 24);
  const renderer = new Renderer(device);
  const known = loadScene(corpus[1]).scene;
  renderer.render(known, target.camera);
  const reference = device.readPixels();
  let inputs = 0;
  let loadedCount = 0;
  let rendered = 0;
  let renderRefused = 0;
  let slowest = 0;
  let slowestInput = '';
  const raw: string[] = [];
  const odd: string[] = [];
  for (const seed of seeds) {
    const rng = random(seed ^ target.seedOffset);
    for (let i = 0; i < 2000; i++) {
      const text = target.input(rng);
      const at = `seed ${seed} #${i}`;
      const start = performance.now();
      inputs++;
      let loaded: { scene: Scene; camera?: Camera } | undefined;
      try {
        loaded = await target.load(text);
        loadedCount++;
      } catch (error) {
        if (!isTyped(error)) raw.push(`${at} load: ${String(error)}\n  ${text.slice(0, 300)}`);
        else if (target.odd?.(error)) odd.push(`${at}: ${(error as Error).message}\n  ${text.slice(0, 300)}`);
      }
      // A quarter of what loads is rendered too: rendering is the slow part.
      if (loaded && i % 4 === 0) {
        try {
          renderer.render(loaded.scene, loaded.camera ?? target.camera);
          rendered++;
        } catch (error) {
          renderRefused++;
          if (!isTyped(error)) raw.push(`${at} render: ${String(error)}\n  ${text.slice(0, 300)}`);
          renderer.render(known, target.camera);
          assert.deepEqual(device.readPixels(), reference, `${at}: the known scene renders after the refusal`);
        }
        const glError = device.gl.getError();
        assert.equal(glError, device.gl.NO_ERROR, `${at} left GL error ${glError}: ${text.slice(0, 300)}`);
      }
      const ms = performance.now() - start;
      if (ms > slowest) {
        slowest = ms;
        slowestInput = at;
      }
      assert.ok(ms < INPUT_BUDGET_MS, `${at} took ${ms.toFixed(0)} ms: ${text.slice(0, 300)}`);
    }
  }
  console.log(
    `${target.what}, seeds ${seeds.join(', ')}: ${inputs} inputs, ${loadedCount} loaded, ${inputs - loadedCount} refused` +
      (target.odd ? ` (${odd.length} with a reader's raw message)` : '') +
      `; ${rendered} rendered, ${renderRefused} refused at render; ${raw.length} raw errors; slowest ${slowest.toFixed(0)} ms (${slowestInput})`,
  );
  assert.deepEqual(raw.slice(0, 10), [], `${raw.length} raw JavaScript errors`);
  assert.deepEqual(odd.slice(0, 10), [], `${odd.length} refusals pass on a reader's raw message`);
  renderer.dispose();
  device.dispose();
}

test('fuzzed scene files are loaded and rendered or refused with typed errors', { timeout: patient(1_800_000) }, () =>
  fuzz({
    what: 'scene files',
    seedOffset: 0,
    camera: new PerspectiveCamera({ position: [3, 2.5, 5], target: [0, 0.5, 0], near: 0.1, far: 50 }),
    input: (rng) => JSON.stringify(mutate(pick(rng, corpus), rng, SCENE_TYPES, SCENE_KEYS)),
    load: async (text) => loadScene(JSON.parse(text)),
  }),
);

test('fuzzed glTF files are imported and rendered or refused with typed errors', {
  timeout: patient(1_800_000),
}, async () => {
  const texture = new Uint8Array(4 * 4 * 4).map((_, i) => (i % 4 === 3 ? 255 : (i * 37) & 255));
  const base = sampleGLTF(encodePng(texture, 4, 4));
  const encoder = new TextEncoder();
  const options = { decodeImage: decodePngImage };
  // The corpus itself imports cleanly: the mutations start from a file that works.
  const clean = await loadGLTF(encoder.encode(JSON.stringify(base)), options);
  assert.equal(clean.shapes.length, 2);
  await fuzz({
    what: 'glTF files',
    seedOffset: 0x9e3779b9,
    camera: new PerspectiveCamera({ position: [0, 1, 4], target: [0, 1, 0], near: 0.1, far: 50 }),
    input: (rng) => JSON.stringify(mutate(base, rng, GLTF_TYPES, GLTF_KEYS)),
    load: async (text) => ({ scene: new Scene([(await loadGLTF(encoder.encode(text), options)).root]) }),
    // The reader's own failures arrive wrapped and name only the file.
    odd: (error) => error instanceof GLTFImportError && error.message.startsWith('file: could not be read'),
  });
});
