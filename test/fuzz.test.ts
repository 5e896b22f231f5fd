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
import { loadScene } from '../src/scene/scene-file.js';
import { PassPlanningError } from '../src/techniques/core/pass-planner.js';
import { daySeed, mutate, pick, random, sampleGLTF } from './helpers/fuzz-inputs.js';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const corpus = [
  join(root, 'demos', 'scenes', 'basic.json'),
  join(root, 'demos', 'scenes', 'effects.json'),
  join(root, 'test', 'fuzz-corpus', 'rich-scene.json'),
].map((file) => JSON.parse(readFileSync(file, 'utf8')));

const SCENE_TYPES = [
  'group',
  'switch',
  'transform',
  'shape',
  'material',
  'texture',
  'ambient-light',
  'directional-light',
  'point-light',
  'spot-light',
  'silhouette',
  'halo',
  'texture-edges',
  'highlight',
  'toon-shading',
  'gooch-shading',
  'hatching-shading',
  'edge-enhancement',
  'pbr-shading',
  'bumpmap',
  'csg-union',
  'csg-intersection',
  'csg-subtraction',
  'csg-primitive',
  'csg-partial-product',
  'csg-complement',
  'shadow-casting',
  'shadowed',
  'planar-mirror',
  'environment-mirror',
  'mirrored',
  'alternative',
  'use',
  'box',
  'sphere',
  'cylinder',
  'cone',
  'torus',
  'plane',
  'mesh',
  'perspective',
  'orthographic',
  'greyscale',
  'depth-of-field',
  'bloom',
  'shadow-map',
  'shadow-volume',
  'soft-shadow-map',
  'auto',
  'sorted',
  'depth-peeling',
];
const SCENE_KEYS = [
  'children',
  'attributes',
  'geometry',
  'material',
  'light',
  'mirror',
  'shadow',
  'technique',
  'mapSize',
  'size',
  'width',
  'height',
  'widthSegments',
  'heightSegments',
  'radialSegments',
  'alpha',
  'intensity',
  'color',
  'range',
  'decay',
  'near',
  'far',
  'fovY',
  'position',
  'target',
  'up',
  'matrix',
  'scale',
  'translate',
  'active',
  'ref',
  'id',
  'beacon',
  'layers',
  'style',
  'stroke',
  'normalMap',
  'data',
  'left',
  'right',
  'convexity',
  'effects',
  'camera',
];

/** Whole-run and per-input budgets: far beyond any input's normal cost, to catch runaways only. */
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

interface Tally {
  inputs: number;
  accepted: number;
  refused: number;
  rendered: number;
  renderRefused: number;
  raw: string[];
  slowest: number;
  slowestInput: string;
}

test('fuzzed scene files are loaded and rendered or refused with typed errors', { timeout: patient(1_800_000) }, () => {
  const device = createHeadlessDevice(24, 24);
  const renderer = new Renderer(device);
  const camera = new PerspectiveCamera({ position: [3, 2.5, 5], target: [0, 0.5, 0], near: 0.1, far: 50 });
  const known = loadScene(corpus[1]).scene;
  renderer.render(known, camera);
  const reference = device.readPixels();
  const tally: Tally = {
    inputs: 0,
    accepted: 0,
    refused: 0,
    rendered: 0,
    renderRefused: 0,
    raw: [],
    slowest: 0,
    slowestInput: '',
  };
  for (const seed of seeds) {
    const rng = random(seed);
    for (let i = 0; i < 2000; i++) {
      const input = mutate(pick(rng, corpus), rng, SCENE_TYPES, SCENE_KEYS);
      const text = JSON.stringify(input);
      const start = performance.now();
      tally.inputs++;
      let loaded: ReturnType<typeof loadScene> | undefined;
      try {
        loaded = loadScene(JSON.parse(text));
        tally.accepted++;
      } catch (error) {
        tally.refused++;
        if (!isTyped(error)) tally.raw.push(`seed ${seed} #${i} load: ${String(error)}\n  ${text.slice(0, 300)}`);
      }
      // A quarter of what loads is rendered too: rendering is the slow part.
      if (loaded && i % 4 === 0) {
        try {
          renderer.render(loaded.scene, loaded.camera ?? camera);
          tally.rendered++;
        } catch (error) {
          tally.renderRefused++;
          if (!isTyped(error)) tally.raw.push(`seed ${seed} #${i} render: ${String(error)}\n  ${text.slice(0, 300)}`);
          renderer.render(known, camera);
          assert.deepEqual(
            device.readPixels(),
            reference,
            `seed ${seed} #${i}: the known scene renders after the refusal`,
          );
        }
        const glError = device.gl.getError();
        assert.equal(glError, device.gl.NO_ERROR, `seed ${seed} #${i} left GL error ${glError}: ${text.slice(0, 300)}`);
      }
      const ms = performance.now() - start;
      if (ms > tally.slowest) {
        tally.slowest = ms;
        tally.slowestInput = `seed ${seed} #${i}`;
      }
      assert.ok(ms < INPUT_BUDGET_MS, `seed ${seed} #${i} took ${ms.toFixed(0)} ms: ${text.slice(0, 300)}`);
    }
  }
  console.log(
    `scene files, seeds ${seeds.join(', ')}: ${tally.inputs} inputs, ${tally.accepted} loaded, ${tally.refused} refused; ` +
      `${tally.rendered} rendered, ${tally.renderRefused} refused at render; ${tally.raw.length} raw errors; slowest ${tally.slowest.toFixed(0)} ms (${tally.slowestInput})`,
  );
  assert.deepEqual(tally.raw.slice(0, 10), [], `${tally.raw.length} raw JavaScript errors`);
  renderer.dispose();
  device.dispose();
});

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
  const device = createHeadlessDevice(24, 24);
  const renderer = new Renderer(device);
  const camera = new PerspectiveCamera({ position: [0, 1, 4], target: [0, 1, 0], near: 0.1, far: 50 });
  const known = loadScene(corpus[0]).scene;
  renderer.render(known, camera);
  const reference = device.readPixels();
  const tally: Tally = {
    inputs: 0,
    accepted: 0,
    refused: 0,
    rendered: 0,
    renderRefused: 0,
    raw: [],
    slowest: 0,
    slowestInput: '',
  };
  const unnamed: string[] = [];
  for (const seed of seeds) {
    const rng = random(seed ^ 0x9e3779b9);
    for (let i = 0; i < 2000; i++) {
      const text = JSON.stringify(mutate(base, rng, GLTF_TYPES, GLTF_KEYS));
      const start = performance.now();
      tally.inputs++;
      let imported: Awaited<ReturnType<typeof loadGLTF>> | undefined;
      try {
        imported = await loadGLTF(encoder.encode(text), options);
        tally.accepted++;
      } catch (error) {
        tally.refused++;
        if (!isTyped(error)) tally.raw.push(`seed ${seed} #${i} import: ${String(error)}\n  ${text.slice(0, 300)}`);
        // The reader's own failures arrive wrapped and name only the file.
        else if (error instanceof GLTFImportError && error.message.startsWith('file: could not be read'))
          unnamed.push(`seed ${seed} #${i}: ${error.message}\n  ${text.slice(0, 300)}`);
      }
      if (imported && i % 4 === 0) {
        try {
          renderer.render(new Scene([imported.root]), camera);
          tally.rendered++;
        } catch (error) {
          tally.renderRefused++;
          if (!isTyped(error)) tally.raw.push(`seed ${seed} #${i} render: ${String(error)}\n  ${text.slice(0, 300)}`);
          renderer.render(known, camera);
          assert.deepEqual(
            device.readPixels(),
            reference,
            `seed ${seed} #${i}: the known scene renders after the refusal`,
          );
        }
        const glError = device.gl.getError();
        assert.equal(glError, device.gl.NO_ERROR, `seed ${seed} #${i} left GL error ${glError}`);
      }
      const ms = performance.now() - start;
      if (ms > tally.slowest) {
        tally.slowest = ms;
        tally.slowestInput = `seed ${seed} #${i}`;
      }
      assert.ok(ms < INPUT_BUDGET_MS, `seed ${seed} #${i} took ${ms.toFixed(0)} ms: ${text.slice(0, 300)}`);
    }
  }
  console.log(
    `glTF files, seeds ${seeds.join(', ')}: ${tally.inputs} inputs, ${tally.accepted} imported, ${tally.refused} refused ` +
      `(${unnamed.length} with a reader's raw message); ${tally.rendered} rendered, ${tally.renderRefused} refused at render; ` +
      `${tally.raw.length} raw errors; slowest ${tally.slowest.toFixed(0)} ms (${tally.slowestInput})`,
  );
  assert.deepEqual(tally.raw.slice(0, 10), [], `${tally.raw.length} raw JavaScript errors`);
  assert.deepEqual(unnamed.slice(0, 10), [], `${unnamed.length} refusals pass on a reader's raw message`);
  renderer.dispose();
  device.dispose();
});
