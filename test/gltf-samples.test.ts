/**
 * The Khronos glTF sample models of Debian's assimp-testmodels, imported and rendered:
 * each imports with no warning but for features effectgraph leaves out (named), covers
 * the frame, and matches its twin pixel for pixel where the distribution has the same
 * model stored another way (Draco against the uncompressed GLB, a meshopt file made
 * here from the GLB, .gltf against .glb and embedded). Each picture is docs/gltf.md's
 * (docs/images/gltf-*.png; `UPDATE_GOLDEN=1` rewrites them).
 */
import assert from 'node:assert/strict';
import { existsSync, mkdirSync, readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { after, describe, test } from 'node:test';
import { getBounds, Logger, NodeIO, WebIO } from '@gltf-transform/core';
import { mat4, vec4 } from 'gl-matrix';
import { EXTMeshoptCompression, KHRDracoMeshCompression } from '@gltf-transform/extensions';
import { createDecoderModule } from 'draco3d';
import { MeshoptEncoder } from 'meshoptimizer/encoder';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { type GLTFImport, GLTFImportError, loadGLTF } from '../src/gltf-node.js';
import { Renderer } from '../src/renderer.js';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { missingDecoder } from '../src/scene/gltf-compression.js';
import { AmbientLight, DirectionalLight } from '../src/scene/light.js';
import { Scene } from '../src/scene/scene.js';
import { compareImages, type Image, readPng, updatingGoldens, writePng } from './helpers/image-compare.js';
import { khronosSample } from './helpers/khronos-samples.js';

const width = 240;
const height = 180;
const device = createHeadlessDevice(width, height);
const renderer = new Renderer(device);
after(() => {
  renderer.dispose();
  device.dispose();
});
const images = join(import.meta.dirname, '..', 'docs', 'images');

/** A sample's bytes with the files its .gltf refers to, as `loadGLTF` takes them. */
function sampleFiles(relativePath: string): { bytes: Uint8Array; resources: Record<string, Uint8Array> } {
  const path = khronosSample(relativePath);
  const bytes = new Uint8Array(readFileSync(path));
  const resources: Record<string, Uint8Array> = {};
  if (path.endsWith('.gltf')) {
    const json = JSON.parse(new TextDecoder().decode(bytes)) as Record<string, { uri?: string }[] | undefined>;
    for (const item of [...(json.buffers ?? []), ...(json.images ?? [])]) {
      if (item.uri && !item.uri.startsWith('data:'))
        resources[item.uri] = new Uint8Array(readFileSync(join(dirname(path), decodeURIComponent(item.uri))));
    }
  }
  return { bytes, resources };
}

const readerIO = async () =>
  new NodeIO()
    .setLogger(new Logger(Logger.Verbosity.ERROR))
    .registerExtensions([KHRDracoMeshCompression])
    .registerDependencies({ 'draco3d.decoder': await createDecoderModule({}) });

/** A camera that frames the sample's scene, from its bounds as @gltf-transform computes them. */
async function framing(relativePath: string): Promise<PerspectiveCamera> {
  const doc = await (await readerIO()).read(khronosSample(relativePath));
  const { min, max } = getBounds(doc.getRoot().getDefaultScene() ?? doc.getRoot().listScenes()[0]!);
  const center = min.map((v, i) => (v + max[i]!) / 2) as [number, number, number];
  const radius = Math.hypot(max[0] - min[0], max[1] - min[1], max[2] - min[2]) / 2;
  const fovY = Math.PI / 4;
  const distance = (1.05 * radius) / Math.sin(fovY / 2);
  const direction = [0.45, 0.35, 1].map((v) => v / Math.hypot(0.45, 0.35, 1));
  return new PerspectiveCamera({
    position: center.map((c, i) => c + direction[i]! * distance) as [number, number, number],
    target: center,
    fovY,
    near: distance - 1.5 * radius,
    far: distance + 1.5 * radius,
  });
}

const lights = () => [new AmbientLight({ intensity: 0.25 }), new DirectionalLight({ direction: [-0.4, -0.6, -1] })];

function render(model: GLTFImport, camera: PerspectiveCamera): Image {
  renderer.render(new Scene([...lights(), model.root]), camera);
  return { width, height, data: device.readPixels() };
}

/** The fraction of pixels unlike the empty scene's. */
function coverage(image: Image, camera: PerspectiveCamera): number {
  renderer.render(new Scene(lights()), camera);
  const background = device.readPixels();
  let covered = 0;
  for (let i = 0; i < image.data.length; i += 4) {
    if (Math.abs(image.data[i]! - background[i]!) + Math.abs(image.data[i + 1]! - background[i + 1]!) > 6) covered++;
  }
  return covered / (width * height);
}

/** Pixels whose R, G or B differ by more than `step`/255, and the largest difference. */
function pixelDifference(a: Image, b: Image, step: number): { over: number; worst: number } {
  let over = 0;
  let worst = 0;
  for (let i = 0; i < a.data.length; i += 4) {
    let d = 0;
    for (let c = 0; c < 3; c++) d = Math.max(d, Math.abs(a.data[i + c]! - b.data[i + c]!));
    worst = Math.max(worst, d);
    if (d > step) over++;
  }
  return { over, worst };
}

/** The picture of docs/gltf.md: written with UPDATE_GOLDEN=1, else compared with the committed one. */
function docPicture(name: string, image: Image): void {
  const path = join(images, `gltf-${name}.png`);
  if (updatingGoldens()) {
    mkdirSync(images, { recursive: true });
    writePng(path, image);
    return;
  }
  assert.ok(existsSync(path), `${path} is missing; run the test with UPDATE_GOLDEN=1`);
  compareImages(image, readPng(path), {
    name: `docs/images/gltf-${name}`,
    threshold: 0.1,
    maxMismatchFraction: 0.002,
    maxRmse: 2,
  });
}

interface Sample {
  /** Path under the samples folder. */
  readonly path: string;
  /** The picture's name in docs/images (gltf-<name>.png); none for a twin. */
  readonly picture?: string;
  /** Warnings expected, one pattern each: features effectgraph leaves out. */
  readonly warnings?: readonly RegExp[];
  /** Smallest fraction of the frame the model must cover. */
  readonly coverage: number;
}

const samples: readonly Sample[] = [
  { path: '2CylinderEngine-glTF-Binary/2CylinderEngine.glb', picture: '2cylinder-engine', coverage: 0.1 },
  { path: 'BoxTextured-glTF-Binary/BoxTextured.glb', picture: 'box-textured', coverage: 0.2 },
  { path: 'BoxTextured-glTF/BoxTextured.gltf', coverage: 0.2 },
  { path: 'BoxTexcoords-glTF/boxTexcoords.gltf', picture: 'box-texcoords', coverage: 0.2 },
  { path: 'textureTransform/TextureTransformTest.gltf', picture: 'texture-transform', coverage: 0.1 },
  { path: 'cameras/Cameras.gltf', picture: 'cameras', coverage: 0.05 },
];

async function load(relativePath: string): Promise<GLTFImport> {
  const { bytes, resources } = sampleFiles(relativePath);
  return loadGLTF(bytes, { resources });
}

function checkWarnings(model: GLTFImport, expected: readonly RegExp[] = []): void {
  assert.equal(model.warnings.length, expected.length, `warnings: ${JSON.stringify(model.warnings)}`);
  for (const [i, pattern] of expected.entries()) assert.match(model.warnings[i]!, pattern);
}

describe('Khronos sample models import and render', () => {
  for (const sample of samples) {
    test(`${sample.path} imports with no warning for a supported feature and covers the frame`, async () => {
      const model = await load(sample.path);
      checkWarnings(model, sample.warnings);
      const camera = await framing(sample.path);
      const image = render(model, camera);
      const covered = coverage(image, camera);
      console.log(
        `${sample.path}: ${model.shapes.length} shapes, ${(100 * covered).toFixed(1)} % of the frame covered`,
      );
      assert.ok(covered >= sample.coverage, `${sample.path} covers ${(100 * covered).toFixed(1)} % of the frame`);
      if (sample.picture) docPicture(sample.picture, image);
    });
  }

  test('BoxTextured embedded in its .gltf renders the same pixels as its GLB', async () => {
    // The .gltf with separate files is no twin: its sampler mirrors S and clamps T, the GLB's repeats.
    const camera = await framing('BoxTextured-glTF-Binary/BoxTextured.glb');
    const reference = render(await load('BoxTextured-glTF-Binary/BoxTextured.glb'), camera);
    const model = await load('BoxTextured-glTF-Embedded/BoxTextured.gltf');
    checkWarnings(model);
    const d = pixelDifference(render(model, camera), reference, 0);
    console.log(`BoxTextured embedded against its GLB: ${d.over} pixels differ, worst ${d.worst}/255`);
    assert.equal(d.over, 0);
  });

  test('ClearCoatTest under Node decodes its JPEG images (jpeg-js) as the headers give them, and renders', async () => {
    const model = await load('ClearCoat-glTF/ClearCoatTest.gltf');
    // Clearcoat is left out (warned, per material); nothing else may be.
    assert.ok(
      model.warnings.length > 0 && model.warnings.every((w) => /KHR_materials_clearcoat/.test(w)),
      `warnings: ${JSON.stringify(model.warnings)}`,
    );
    const json = JSON.parse(readFileSync(khronosSample('ClearCoat-glTF/ClearCoatTest.gltf'), 'utf8')) as {
      images: { uri?: string; mimeType?: string }[];
    };
    const jpegs = json.images.filter((i) => i.mimeType === 'image/jpeg' || i.uri?.endsWith('.jpg'));
    assert.ok(jpegs.length > 0, 'the sample has JPEG images');
    const camera = await framing('ClearCoat-glTF/ClearCoatTest.gltf');
    const covered = coverage(render(model, camera), camera);
    console.log(
      `ClearCoatTest: ${jpegs.length} JPEG images decoded, ${(100 * covered).toFixed(1)} % of the frame covered`,
    );
    assert.ok(covered >= 0.1, `covers ${(100 * covered).toFixed(1)} % of the frame`);
  });

  test('a corrupt JPEG is refused naming its image', async () => {
    const { decodeJpegImage } = await import('../src/jpeg-decode.js');
    await assert.rejects(
      decodeJpegImage(new Uint8Array([0xff, 0xd8, 0xff, 0x00, 1, 2, 3]), 'images[0] "broken"'),
      (error: unknown) => {
        assert.ok(error instanceof GLTFImportError);
        assert.match(error.message, /^images\[0\] "broken": is not a readable JPEG/);
        return true;
      },
    );
  });
});

describe('compressed geometry: Draco and meshopt', () => {
  const glbPath = '2CylinderEngine-glTF-Binary/2CylinderEngine.glb';

  test('2CylinderEngine with KHR_draco_mesh_compression renders like its uncompressed GLB twin', async () => {
    const camera = await framing(glbPath);
    const reference = render(await load(glbPath), camera);
    const draco = await load('draco/2CylinderEngine.gltf');
    checkWarnings(draco);
    const image = render(draco, camera);
    // Draco stores positions quantised (to 1/2¹⁴ of the model's extent here), so edges move by a fraction of a pixel.
    const d = pixelDifference(image, reference, 16);
    const fraction = d.over / (width * height);
    console.log(
      `Draco against GLB: ${d.over} of ${width * height} pixels (${(100 * fraction).toFixed(2)} %) differ by more than 16/255, worst ${d.worst}/255; coverage ${(100 * coverage(image, camera)).toFixed(1)} %`,
    );
    assert.ok(fraction <= 0.01, `${(100 * fraction).toFixed(2)} % of the pixels differ by more than 16/255`);
    assert.ok(coverage(image, camera) >= 0.1, 'the Draco model is drawn');
    docPicture('2cylinder-engine-draco', image);
  });

  test('the GLB re-encoded with EXT_meshopt_compression renders the same pixels', async () => {
    await MeshoptEncoder.ready;
    const io = new WebIO()
      .registerExtensions([EXTMeshoptCompression])
      .registerDependencies({ 'meshopt.encoder': MeshoptEncoder });
    const original = new Uint8Array(readFileSync(khronosSample(glbPath)));
    const doc = await io.readBinary(original);
    doc.createExtension(EXTMeshoptCompression).setRequired(true);
    const compressed = await io.writeBinary(doc);
    const model = await loadGLTF(compressed);
    checkWarnings(model);
    const camera = await framing(glbPath);
    const reference = render(await load(glbPath), camera);
    const d = pixelDifference(render(model, camera), reference, 0);
    console.log(
      `meshopt GLB (${compressed.byteLength} bytes, the original ${original.byteLength}): ${d.over} pixels differ from the original's, worst ${d.worst}/255`,
    );
    assert.ok(compressed.byteLength < original.byteLength / 2, 'the file is compressed');
    assert.equal(d.over, 0);
  });

  test('a decoder package that is not installed is named with its extension', async () => {
    let error: GLTFImportError | undefined;
    try {
      await import('effectgraph-no-such-decoder' as string);
    } catch (cause) {
      error = missingDecoder('KHR_draco_mesh_compression', 'draco3d', cause);
    }
    assert.ok(error instanceof GLTFImportError);
    console.log(`refused: ${error.message}`);
    assert.match(
      error.message,
      /^extension "KHR_draco_mesh_compression": the file is compressed with it and its decoder could not be loaded \(Cannot find package .*install the npm package "draco3d"/,
    );
  });
});

describe('Mesh_PrimitiveMode: every mode drawn', () => {
  const modes = ['POINTS', 'LINES', 'LINE_LOOP', 'LINE_STRIP', 'TRIANGLE_STRIP', 'TRIANGLE_FAN', 'TRIANGLES'];
  // The Asset Generator's order: the seven modes without indices (00–06), then with (07–13), then 14, 15.
  const modeOf = (n: number) => (n < 14 ? modes[n % 7]! : 'TRIANGLES');
  const squarePath = 'glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_06.gltf';
  let square: Promise<{ camera: PerspectiveCamera; image: Image }> | undefined;
  const plainSquare = () => {
    square ??= (async () => {
      const camera = await framing(squarePath);
      return { camera, image: render(await load(squarePath), camera) };
    })();
    return square;
  };
  for (let n = 0; n <= 15; n++) {
    const name = `Mesh_PrimitiveMode_${String(n).padStart(2, '0')}`;
    const path = `glTF-Asset-Generator/Mesh_PrimitiveMode/${name}.gltf`;
    const mode = modeOf(n);
    if (mode.startsWith('TRIANGLE')) {
      test(`${name} (${mode}) draws the generator's square`, async () => {
        const model = await load(path);
        checkWarnings(model);
        const reference = await plainSquare();
        const image = render(model, reference.camera);
        const covered = coverage(image, reference.camera);
        // Every triangle mode, indexed or not, draws the same square as the plain list of 06.
        const d = pixelDifference(image, reference.image, 0);
        console.log(
          `${name} (${mode}): ${(100 * covered).toFixed(1)} % covered, ${d.over} pixels differ from Mesh_PrimitiveMode_06's, worst ${d.worst}/255`,
        );
        assert.ok(covered >= 0.2, `${name} covers ${(100 * covered).toFixed(1)} %`);
        assert.equal(d.over, 0);
        if (n === 6) docPicture('primitive-mode-triangles', image);
      });
    } else {
      test(`${name} (${mode}) draws ${mode === 'POINTS' ? 'points inside' : 'the outline of'} the generator's square, unlit`, async () => {
        const model = await load(path);
        checkWarnings(model);
        const { camera } = await plainSquare();
        const image = render(model, camera);
        renderer.render(new Scene(lights()), camera);
        const background = device.readPixels();
        // The square's corners (±0.5, ±0.5, 0), or for lines the outline the LINES file (01) stores, one
        // corner lowered to y = 0.3, in window coordinates, counter-clockwise.
        const clipFromWorld = mat4.multiply(
          mat4.create(),
          camera.projectionMatrix(width / height),
          camera.viewMatrix(),
        );
        const corners = [
          [-0.5, -0.5],
          [0.5, -0.5],
          [0.5, mode === 'POINTS' ? 0.5 : 0.3],
          [-0.5, 0.5],
        ].map(([x, y]) => {
          const c = vec4.transformMat4(vec4.create(), vec4.fromValues(x!, y!, 0, 1), clipFromWorld);
          return [((c[0]! / c[3]! + 1) / 2) * width, ((c[1]! / c[3]! + 1) / 2) * height] as const;
        });
        const edges = corners.map((a, i) => [a, corners[(i + 1) % 4]!] as const);
        const distance = (x: number, y: number, [a, b]: (typeof edges)[number]) => {
          const dx = b[0] - a[0],
            dy = b[1] - a[1];
          const t = Math.max(0, Math.min(1, ((x - a[0]) * dx + (y - a[1]) * dy) / (dx * dx + dy * dy)));
          return Math.hypot(x - a[0] - t * dx, y - a[1] - t * dy);
        };
        // Inside the (convex) quadrilateral: on the left of every counter-clockwise edge, or within 1 px of one.
        const inside = (x: number, y: number) =>
          edges.every(([a, b]) => (b[0] - a[0]) * (y - a[1]) - (b[1] - a[1]) * (x - a[0]) >= 0) ||
          edges.some((e) => distance(x, y, e) <= 1);
        const lit = (x: number, y: number) => {
          const i = 4 * (y * width + x);
          return Math.abs(image.data[i]! - background[i]!) + Math.abs(image.data[i + 1]! - background[i + 1]!) > 6;
        };
        let drawn = 0;
        let stray = 0;
        for (let y = 0; y < height; y++)
          for (let x = 0; x < width; x++) {
            if (!lit(x, y)) continue;
            drawn++;
            const [cx, cy] = [x + 0.5, y + 0.5];
            if (mode === 'POINTS' ? !inside(cx, cy) : !edges.some((e) => distance(cx, cy, e) <= 1)) stray++;
          }
        // Every point of the outline, 1 px from the corners, has a lit pixel among the 3 × 3 around it.
        let missing = 0;
        if (mode !== 'POINTS')
          for (const [a, b] of edges) {
            const length = Math.hypot(b[0] - a[0], b[1] - a[1]);
            for (let d = 1; d <= length - 1; d += 0.5) {
              const qx = Math.floor(a[0] + ((b[0] - a[0]) * d) / length);
              const qy = Math.floor(a[1] + ((b[1] - a[1]) * d) / length);
              let found = false;
              for (let oy = -1; oy <= 1; oy++) for (let ox = -1; ox <= 1; ox++) found ||= lit(qx + ox, qy + oy);
              if (!found) missing++;
            }
          }
        console.log(
          `${name} (${mode}): ${drawn} px drawn, ${stray} outside the 1-px band of the square${mode === 'POINTS' ? '' : "'s outline"}, ${missing} outline samples uncovered`,
        );
        assert.ok(drawn > (mode === 'POINTS' ? 200 : 300), `${drawn} px drawn`);
        assert.equal(stray, 0);
        assert.equal(missing, 0);
        if (n === 1) docPicture('primitive-mode-lines', image);
        if (n === 0) docPicture('primitive-mode-points', image);
      });
    }
  }
});
