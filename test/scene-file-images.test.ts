/**
 * Image files named by scene files: a texture's `"image": "checker.png"` and an
 * environment light's `"equirectangular": "sky.hdr"`, given to `loadScene` decoded or
 * read from beside the file by `loadSceneFile` and the CLI. The frames must match the
 * same scenes built in code from the same decoded images, pixel for pixel, the picture
 * must stand upright, saving must write the names again, and missing, unreadable or
 * wrong-kind images must be refused naming the JSON path and the file.
 */
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { mkdirSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { test } from 'node:test';
import { PNG } from 'pngjs';
import { decodePngImage } from '../src/png-decode.js';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { EnvironmentLight } from '../src/scene/environment-light.js';
import { SceneFileError } from '../src/scene/errors.js';
import { sphere } from '../src/scene/generators.js';
import type { Group } from '../src/scene/group.js';
import { bottomRowFirst } from '../src/scene/gltf-images.js';
import { PointLight } from '../src/scene/light.js';
import { Mesh } from '../src/scene/mesh.js';
import { PBRShading } from '../src/scene/pbr-shading.js';
import { decodeRadianceHDR } from '../src/scene/radiance-hdr.js';
import { Scene } from '../src/scene/scene.js';
import { type JsonObject, loadScene, saveScene, sceneFileImages } from '../src/scene/scene-file.js';
import { sceneFileSchema } from '../src/scene/scene-file-schema.js';
import { Shape } from '../src/scene/shape.js';
import { Texture } from '../src/scene/texture.js';
import { loadSceneFile } from '../src/scene-file-node.js';
import { hdrFile } from './helpers/hdr-file.js';
import { differingPixels, outputDir, readPng } from './helpers/image-compare.js';
import { validate } from './helpers/json-schema-subset.js';
import { headlessRenderer } from './helpers/headless-renderer.js';

const size = 64;
const { device, renderer } = headlessRenderer(size);
const camera = new PerspectiveCamera({ position: [0, 0, 2.4], target: [0, 0, 0], fovY: 0.8, near: 0.1, far: 20 });
const folder = join(outputDir, 'scene-file-images');
mkdirSync(join(folder, 'maps'), { recursive: true });

/** An 8×8 picture: the top half red, the bottom half blue, a white texel at the top-left corner. */
function checkerPng(): Uint8Array {
  const png = new PNG({ width: 8, height: 8 });
  for (let y = 0; y < 8; y++)
    for (let x = 0; x < 8; x++) {
      const top = y < 4;
      png.data.set(
        x === 0 && y === 0 ? [255, 255, 255, 255] : top ? [220, 30, 20, 255] : [20, 40, 230, 255],
        (y * 8 + x) * 4,
      );
    }
  return new Uint8Array(PNG.sync.write(png));
}

const png = checkerPng();
const hdr = hdrFile(16, 8, (x, y) => [0.2 + 0.1 * y, 0.3 + (Math.abs(x - 8) < 2 ? 3 : 0), 0.9 - 0.1 * y], {
  rle: false,
});
writeFileSync(join(folder, 'maps', 'checker.png'), png);
writeFileSync(join(folder, 'sky.hdr'), hdr);
writeFileSync(join(folder, 'notes.txt'), 'not an image');

/** A unit quad facing the camera, uv (0, 0) at its bottom-left. */
const QUAD = {
  positions: [-0.8, -0.8, 0, 0.8, -0.8, 0, 0.8, 0.8, 0, -0.8, 0.8, 0],
  normals: [0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1],
  uvs: [0, 0, 1, 0, 1, 1, 0, 1],
  indices: [0, 1, 2, 0, 2, 3],
};

function file(): JsonObject {
  return {
    children: [
      {
        type: 'group',
        children: [
          { type: 'point-light', position: [0, 0, 3] },
          { type: 'texture', name: 'checker', image: 'maps/checker.png', filter: 'nearest' },
          { type: 'shape', name: 'quad', geometry: { type: 'mesh', ...QUAD } },
        ],
      },
    ],
  };
}

function skyFile(): JsonObject {
  return {
    children: [
      { type: 'environment-light', name: 'sky', equirectangular: 'sky.hdr', cubeSize: 32 },
      { type: 'pbr-shading', metallic: 1, roughness: 0.3 },
      { type: 'shape', name: 'ball', geometry: { type: 'sphere', radius: 0.7 } },
    ],
  };
}

const images = () => ({
  'maps/checker.png': decodePngImage(png, 'image/png', 'checker.png'),
  'sky.hdr': decodeRadianceHDR(hdr, 'sky.hdr'),
});

function render(scene: Scene): Uint8Array {
  renderer.render(scene, camera);
  return device.readPixels();
}

test('sceneFileImages lists the images a file names, once each, with their kind and JSON path', () => {
  const both = {
    children: [
      ...(file().children as JsonObject[]),
      ...(skyFile().children as JsonObject[]),
      ...(file().children as JsonObject[]),
    ],
  };
  assert.deepEqual(sceneFileImages(both), [
    { name: 'maps/checker.png', kind: 'texture', path: 'scene.children[0].children[1].image' },
    { name: 'sky.hdr', kind: 'environment', path: 'scene.children[1].equirectangular' },
  ]);
  assert.deepEqual(validate(sceneFileSchema(), both), [], 'the JSON Schema accepts the names');
});

test('a texture named by the file shows the picture upright, as the same texture built in code', async () => {
  const code = new Scene([
    new PointLight({ position: [0, 0, 3] }),
    new Texture(bottomRowFirst(decodePngImage(png, 'image/png', 'checker.png')), { filter: 'nearest' }),
    new Shape(new Mesh(QUAD)),
  ]);
  const expected = render(code);
  const given = render(loadScene(file(), { images: images() }).scene);
  writeFileSync(join(folder, 'quad.json'), JSON.stringify(file()));
  const fromDisk = render((await loadSceneFile(join(folder, 'quad.json'))).scene);
  // Upright: above the centre the quad is red, below it blue, and the white texel is at the top-left.
  const at = (frame: Uint8Array, x: number, y: number) =>
    Array.from(frame.subarray((y * size + x) * 4, (y * size + x) * 4 + 3));
  const [above, below] = [at(given, size / 2, size / 2 + 10), at(given, size / 2, size / 2 - 10)];
  // The quad spans pixels 7–56; its top-left texel covers about 7–13 from the top-left corner.
  const corner = at(given, 10, size - 1 - 10);
  console.log(
    `texture from a name: ${differingPixels(given, expected)} px differ from code, ${differingPixels(fromDisk, expected)} read by loadSceneFile; above the centre ${above}, below ${below}, top-left ${corner}`,
  );
  assert.equal(differingPixels(given, expected), 0);
  assert.equal(differingPixels(fromDisk, expected), 0);
  assert.ok(above[0]! > 2 * above[2]!, `red above the centre: ${above}`);
  assert.ok(below[2]! > 2 * below[0]!, `blue below the centre: ${below}`);
  assert.ok(corner[1]! > 2 * above[1]! && corner[2]! > 2 * above[2]!, `the white texel at the top-left: ${corner}`);
});

test('an environment light named by the file lights the sphere as the same light built in code', async () => {
  const code = new Scene([
    new EnvironmentLight({ name: 'sky', equirectangular: decodeRadianceHDR(hdr, 'sky.hdr'), cubeSize: 32 }),
    new PBRShading({ metallic: 1, roughness: 0.3 }),
    new Shape(sphere({ radius: 0.7 })),
  ]);
  const expected = render(code);
  const given = render(loadScene(skyFile(), { images: images() }).scene);
  writeFileSync(join(folder, 'sky.json'), JSON.stringify(skyFile()));
  const fromDisk = render((await loadSceneFile(join(folder, 'sky.json'))).scene);
  const unlit = render(
    new Scene([new PBRShading({ metallic: 1, roughness: 0.3 }), new Shape(sphere({ radius: 0.7 }))]),
  );
  console.log(
    `environment from a name: ${differingPixels(given, expected)} px differ from code, ${differingPixels(fromDisk, expected)} read by loadSceneFile; without the light ${differingPixels(expected, unlit)} differ`,
  );
  assert.equal(differingPixels(given, expected), 0);
  assert.equal(differingPixels(fromDisk, expected), 0);
  assert.ok(differingPixels(expected, unlit) > 500, 'the light shows');
});

test('saveScene writes the names again, and the saved file loads to the same frame', () => {
  for (const make of [file, skyFile]) {
    const loaded = loadScene(make(), { images: images() });
    const saved = JSON.parse(JSON.stringify(saveScene(loaded.scene)));
    assert.deepEqual(
      sceneFileImages(saved).map((i) => i.name),
      sceneFileImages(make()).map((i) => i.name),
    );
    const text = JSON.stringify(saved);
    assert.ok(!text.includes('"data"'), 'no pixels are written inline');
    assert.equal(differingPixels(render(loadScene(saved, { images: images() }).scene), render(loaded.scene)), 0);
  }
});

test('missing, unreadable and wrong-kind images are refused naming the JSON path and the file', async () => {
  const refused = (load: () => unknown, message: RegExp, what: string) =>
    assert.throws(load, (e: unknown) => e instanceof SceneFileError && message.test(e.message), what);
  refused(
    () => loadScene(file()),
    /^scene\.children\[0\]\.children\[1\]\.image: image "maps\/checker\.png" was not given: pass it in loadScene's options\.images/,
    'no images given',
  );
  refused(
    () => loadScene(file(), { images: { 'maps/checker.png': decodeRadianceHDR(hdr, 'sky.hdr') } }),
    /children\[1\]\.image: image "maps\/checker\.png" holds float radiances \(an environment image\); a texture needs 8-bit RGBA/,
    'radiance for a texture',
  );
  refused(
    () => loadScene(skyFile(), { images: { 'sky.hdr': decodePngImage(png, 'image/png', 'x') } }),
    /^scene\.children\[0\]\.equirectangular: image "sky\.hdr" is not float radiance/,
    'pixels for an environment',
  );
  const both = file();
  ((both.children as JsonObject[])[0]!.children as JsonObject[])[1]!.width = 8;
  refused(
    () => loadScene(both, { images: images() }),
    /children\[1\]\.width: a texture gives an image or its width, height and data, not both/,
    'image and data',
  );
  const empty = file();
  ((empty.children as JsonObject[])[0]!.children as JsonObject[])[1]!.image = '';
  refused(() => loadScene(empty), /children\[1\]\.image: expected the name of an image file, got ""/, 'empty name');
  for (const [name, message] of [
    ['maps/none.png', /image "maps\/none\.png" \(.*maps\/none\.png\) cannot be read: ENOENT/],
    ['notes.txt', /image "notes\.txt" \(.*notes\.txt\) is neither PNG nor JPEG/],
  ] as const) {
    const bad = file();
    ((bad.children as JsonObject[])[0]!.children as JsonObject[])[1]!.image = name;
    writeFileSync(join(folder, 'bad.json'), JSON.stringify(bad));
    await assert.rejects(
      loadSceneFile(join(folder, 'bad.json')),
      (e: unknown) =>
        e instanceof SceneFileError && e.path === 'scene.children[0].children[1].image' && message.test(e.message),
      name,
    );
  }
  const badSky = skyFile();
  (badSky.children as JsonObject[])[0]!.equirectangular = 'maps/checker.png';
  writeFileSync(join(folder, 'bad.json'), JSON.stringify(badSky));
  await assert.rejects(
    loadSceneFile(join(folder, 'bad.json')),
    (e: unknown) =>
      e instanceof SceneFileError &&
      /^scene\.children\[0\]\.equirectangular: image "maps\/checker\.png" .* cannot be decoded: /.test(e.message),
    'a PNG as a .hdr',
  );
});

test('the CLI renders a scene file with the images beside it as loadSceneFile does', async () => {
  writeFileSync(
    join(folder, 'quad.json'),
    JSON.stringify({
      ...file(),
      camera: { type: 'perspective', position: [0, 0, 2.4], target: [0, 0, 0], fovY: 0.8, near: 0.1, far: 20 },
    }),
  );
  const out = join(folder, 'cli-quad.png');
  const run = spawnSync(
    process.execPath,
    [
      join(import.meta.dirname, '..', 'bin', 'effectgraph.js'),
      'render',
      join(folder, 'quad.json'),
      '-o',
      out,
      '--size',
      `${size}x${size}`,
    ],
    { encoding: 'utf8' },
  );
  assert.equal(run.status, 0, run.stderr);
  const image = readPng(out);
  const loaded = await loadSceneFile(join(folder, 'quad.json'));
  renderer.render(loaded.scene, loaded.camera!);
  // readPng turns the rows as readPixels gives them, bottom first.
  const wrong = differingPixels(image.data as Uint8Array, device.readPixels());
  console.log(`CLI against loadSceneFile: ${wrong} px differ`);
  assert.equal(wrong, 0);
});

test('a texture or environment light changed after loading saves what it now shows, not the name it came from', () => {
  const json = { children: [...(file().children as JsonObject[]), ...(skyFile().children as JsonObject[])] };
  const cases: [string, (scene: Scene) => void, (saved: string) => boolean][] = [
    [
      'unchanged',
      () => {},
      (t) => t.includes('"image":"maps/checker.png"') && t.includes('"equirectangular":"sky.hdr"'),
    ],
    [
      'a new texture source',
      (scene) => {
        textureOf(scene).source = { width: 1, height: 1, data: new Uint8Array([255, 0, 0, 255]) };
      },
      (t) => !t.includes('"image"') && t.includes('"data":[255,0,0,255]'),
    ],
    [
      'pixels changed in place',
      (scene) => {
        const texture = textureOf(scene);
        (texture.source as { data: Uint8Array }).data[0] = 7;
        texture.markChanged();
      },
      (t) => !t.includes('"image"') && t.includes('"data":[7,'),
    ],
    [
      'a filter changed',
      (scene) => {
        textureOf(scene).filter = 'linear';
      },
      (t) => t.includes('"image":"maps/checker.png"') && t.includes('"filter":"linear"'),
    ],
    [
      'a new environment image',
      (scene) => {
        lightOf(scene).equirectangular = { width: 2, height: 1, data: new Float32Array([1, 2, 3, 4, 5, 6]) };
      },
      (t) => !t.includes('"equirectangular":"sky.hdr"') && t.includes('"data":[1,2,3,4,5,6]'),
    ],
    [
      'a capture in place of the image',
      (scene) => {
        lightOf(scene).capture = { position: [0, 1, 0] };
      },
      (t) => !t.includes('"equirectangular"') && t.includes('"capture"'),
    ],
  ];
  for (const [what, change, expected] of cases) {
    const { scene } = loadScene(json, { images: images() });
    change(scene);
    const saved = saveScene(scene);
    const text = JSON.stringify(saved);
    assert.ok(expected(text), `${what}: ${text.slice(0, 400)}`);
    // What was saved loads again.
    assert.ok(loadScene(JSON.parse(text), { images: images() }).scene, what);
  }
});

test('loadSceneFile refuses a missing or non-JSON scene file with a SceneFileError', async () => {
  await assert.rejects(
    loadSceneFile(join(folder, 'no-such-scene.json')),
    (e: unknown) => e instanceof SceneFileError && /^scene: cannot be read: ENOENT/.test(e.message),
  );
  writeFileSync(join(folder, 'not-json.json'), '{ "children": [');
  await assert.rejects(
    loadSceneFile(join(folder, 'not-json.json')),
    (e: unknown) => e instanceof SceneFileError && /^scene: not JSON \(/.test(e.message),
  );
});

function textureOf(scene: Scene): Texture {
  const group = scene.children[0] as Group;
  return group.children.find((n): n is Texture => n instanceof Texture)!;
}

function lightOf(scene: Scene): EnvironmentLight {
  return scene.children.find((n): n is EnvironmentLight => n instanceof EnvironmentLight)!;
}
