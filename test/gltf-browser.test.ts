/**
 * The glTF gallery page in Chromium: the sample GLB (written at demo-build time from
 * the `bunny` package) is imported in the browser and shown with a shadowed sun and a
 * mirror floor. Where the model's world bounds project, the page with the model differs
 * from the page without it; the pixels the shadow darkens lie where the bounds' shadow
 * falls and are darker than the same floor unshadowed; the mirror shows the model below
 * the floor. A user's file picked in the file input replaces the model (its texture
 * decoded by the browser byte for byte, from a PNG and from a WebP-only file), and a
 * corrupt one is refused on the page with the importer's message. Figures are printed.
 */
import assert from 'node:assert/strict';
import { patient } from './helpers/patience.js';
import { mkdirSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, test } from 'node:test';
import { Document, WebIO } from '@gltf-transform/core';
import { EXTTextureWebP } from '@gltf-transform/extensions';
import { mat4, vec4 } from 'gl-matrix';
import { PNG } from 'pngjs';
import { useGallerySession } from './helpers/gallery-session.js';
import { flipRows, outputDir, writePng } from './helpers/image-compare.js';

const session = useGallerySession();

/** Screen-space box of projected points, clamped to the image. */
interface Rect {
  x0: number;
  y0: number;
  x1: number;
  y1: number;
}

describe('the glTF page in Chromium', () => {
  test('shows the imported model, its shadow and its reflection; loads a picked file and refuses a corrupt one', {
    timeout: patient(180_000),
  }, async () => {
    const page = await session.chromium.browser.newPage();
    const problems: string[] = [];
    page.on('pageerror', (error) => problems.push(`page error: ${(error as Error).message ?? String(error)}`));
    page.on('console', (message) => {
      if (message.type() === 'error') problems.push(`console error: ${message.text()}`);
    });
    await page.setViewport({ width: 640, height: 440 });
    const response = await page.goto(new URL('/gltf/', session.server.url).href, { waitUntil: 'load' });
    assert.equal(response?.status(), 200);
    await page.waitForFunction('window.effectgraphGltfDemo?.loads >= 1 && window.effectgraphDemo?.frames >= 2', {
      timeout: patient(45_000),
    });
    await page.addStyleTag({ content: '.overlay, .controls, details.explain-panel { visibility: hidden; }' });
    const afterFrames = async () => {
      const n = await page.evaluate(() => window.effectgraphDemo!.frames);
      await page.waitForFunction(
        (m: number) => window.effectgraphDemo!.frames >= m,
        { timeout: patient(30_000) },
        n + 2,
      );
    };
    const screenshot = async () => {
      await afterFrames();
      return PNG.sync.read(Buffer.from(await (await page.$('canvas'))!.screenshot({ type: 'png' })));
    };
    const toggle = async (id: string) => {
      await page.$eval(`#${id}`, (e) => (e as HTMLInputElement).click());
    };
    const state = await page.evaluate(() => {
      const { camera, device } = window.effectgraphDemo!;
      const demo = window.effectgraphGltfDemo!;
      return {
        view: Array.from(camera.viewMatrix()),
        projection: Array.from(camera.projectionMatrix(device.width / device.height)),
        model: demo.model,
        error: demo.error,
        sun: [...demo.sunDirection],
      };
    });
    assert.equal(state.error, undefined, `the sample was refused: ${state.error}`);
    const model = state.model!;
    console.log(
      `sample: ${model.name}, ${model.shapes} shapes, ${model.triangles} triangles, ${model.textures} textures, bounds ${model.bounds.min.map((v) => v.toFixed(2))} … ${model.bounds.max.map((v) => v.toFixed(2))}`,
    );
    assert.equal(model.shapes, 2);
    assert.equal(model.triangles, 3674 + 12, "the bunny package's 3674 triangles and the plinth's 12");
    assert.equal(model.textures, 1);

    const all = await screenshot();
    await toggle('model');
    const noModel = await screenshot();
    await toggle('model');
    await toggle('shadows');
    const noShadows = await screenshot();
    await toggle('shadows');
    for (const [name, shot] of [
      ['demo-gltf', all],
      ['demo-gltf-no-model', noModel],
      ['demo-gltf-no-shadows', noShadows],
    ] as const) {
      writePng(join(outputDir, `${name}.png`), {
        width: shot.width,
        height: shot.height,
        data: flipRows(shot.data, shot.width, shot.height),
      });
    }

    const { width, height } = all;
    const viewProjection = mat4.multiply(
      mat4.create(),
      state.projection as unknown as mat4,
      state.view as unknown as mat4,
    );
    const rectOf = (points: readonly (readonly number[])[]): Rect => {
      const xs: number[] = [],
        ys: number[] = [];
      for (const [x, y, z] of points) {
        const clip = vec4.transformMat4(vec4.create(), [x!, y!, z!, 1], viewProjection);
        xs.push(((clip[0]! / clip[3]! + 1) / 2) * width);
        ys.push(((1 - clip[1]! / clip[3]!) / 2) * height);
      }
      return {
        x0: Math.max(0, Math.floor(Math.min(...xs))),
        y0: Math.max(0, Math.floor(Math.min(...ys))),
        x1: Math.min(width - 1, Math.ceil(Math.max(...xs))),
        y1: Math.min(height - 1, Math.ceil(Math.max(...ys))),
      };
    };
    const { min, max } = model.bounds;
    const corners = [0, 1, 2, 3, 4, 5, 6, 7].map((i) => [
      i & 1 ? max[0]! : min[0]!,
      i & 2 ? max[1]! : min[1]!,
      i & 4 ? max[2]! : min[2]!,
    ]);
    const d = state.sun;
    const modelRect = rectOf(corners);
    // Where the bounds' shadow falls on y = 0, and where the mirror shows them (y → −y).
    const shadowRect = rectOf([
      ...corners.map((p) => [p[0]! - (d[0]! * p[1]!) / d[1]!, 0, p[2]! - (d[2]! * p[1]!) / d[1]!]),
      ...corners.map((p) => [p[0]!, 0, p[2]!]),
    ]);
    const mirrorRect = rectOf(corners.map((p) => [p[0]!, -p[1]!, p[2]!]));
    const inside = (r: Rect, x: number, y: number) => x >= r.x0 && x <= r.x1 && y >= r.y0 && y <= r.y1;
    const at = (shot: PNG, p: number) => [shot.data[4 * p]!, shot.data[4 * p + 1]!, shot.data[4 * p + 2]!];
    const luma = (c: readonly number[]) => 0.2126 * c[0]! + 0.7152 * c[1]! + 0.0722 * c[2]!;
    const differs = (a: readonly number[], b: readonly number[], by: number) =>
      Math.max(...a.map((v, k) => Math.abs(v - b[k]!))) > by;

    let modelPixels = 0,
      modelChanged = 0,
      elsewhereChanged = 0,
      elsewhere = 0,
      reflectionChanged = 0;
    let darkened = 0,
      darkenedInShadowRect = 0,
      floorShadow = 0,
      floorShadowLuma = 0,
      floorLitLuma = 0;
    for (let y = 0; y < height; y++) {
      for (let x = 0; x < width; x++) {
        const p = y * width + x;
        const a = at(all, p),
          b = at(noModel, p),
          c = at(noShadows, p);
        const inModel = inside(modelRect, x, y),
          inShadow = inside(shadowRect, x, y),
          inMirror = inside(mirrorRect, x, y);
        const changed = differs(a, b, 12);
        if (inModel) {
          modelPixels++;
          if (changed) modelChanged++;
        } else if (inMirror && !inShadow) {
          if (differs(a, b, 4)) reflectionChanged++;
        } else if (!inShadow) {
          elsewhere++;
          if (changed) elsewhereChanged++;
        }
        if (luma(a) < 0.85 * luma(c)) {
          darkened++;
          if (inShadow || inModel) darkenedInShadowRect++;
          if (!inModel) {
            floorShadow++;
            floorShadowLuma += luma(a);
            floorLitLuma += luma(c);
          }
        }
      }
    }
    const pct = (n: number, of: number) => `${((100 * n) / Math.max(1, of)).toFixed(1)}%`;
    console.log(
      `model's projected bounds ${modelRect.x1 - modelRect.x0}×${modelRect.y1 - modelRect.y0} px: ${pct(modelChanged, modelPixels)} of its pixels differ from the page without the model (> 12 levels); ` +
        `elsewhere (outside the model, shadow and mirror boxes) ${pct(elsewhereChanged, elsewhere)} of ${elsewhere}`,
    );
    console.log(
      `shadow: ${darkened} pixels darker than 85% of the unshadowed page, ${pct(darkenedInShadowRect, darkened)} inside the bounds' shadow or the model; ` +
        `on the floor: ${floorShadow} pixels, mean luma ${(floorShadowLuma / Math.max(1, floorShadow)).toFixed(1)} shadowed vs ${(floorLitLuma / Math.max(1, floorShadow)).toFixed(1)} lit (ratio ${(floorShadowLuma / Math.max(1, floorLitLuma)).toFixed(2)})`,
    );
    console.log(
      `mirror: ${reflectionChanged} pixels of the reflected bounds (outside the model and shadow boxes) change with the model (> 4 levels)`,
    );
    assert.ok(
      modelChanged >= 0.3 * modelPixels,
      `only ${pct(modelChanged, modelPixels)} of the model's screen box shows the model`,
    );
    assert.ok(
      elsewhereChanged <= 0.005 * elsewhere,
      `${pct(elsewhereChanged, elsewhere)} of the pixels away from the model change with it`,
    );
    assert.ok(floorShadow >= 500, `the shadow darkens only ${floorShadow} floor pixels`);
    assert.ok(
      darkenedInShadowRect >= 0.98 * darkened,
      `${darkened - darkenedInShadowRect} darkened pixels lie outside the bounds' shadow`,
    );
    assert.ok(floorShadowLuma <= 0.7 * floorLitLuma, 'the shadow is not clearly darker than the lit floor');
    assert.ok(reflectionChanged >= 200, `the mirror floor shows only ${reflectionChanged} pixels of the model`);

    // A user's file, written here and picked in the file input: a tile with a 2 × 2 PNG
    // (top row red, green; bottom row blue, white), decoded by the browser's decoder.
    const dir = join(outputDir, 'gltf');
    mkdirSync(dir, { recursive: true });
    const doc = new Document();
    const buffer = doc.createBuffer();
    const image = new PNG({ width: 2, height: 2 });
    const tilePattern = [255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 255];
    image.data.set(tilePattern);
    const prim = doc
      .createPrimitive()
      .setAttribute(
        'POSITION',
        doc
          .createAccessor()
          .setType('VEC3')
          .setBuffer(buffer)
          .setArray(new Float32Array([0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0])),
      )
      .setAttribute(
        'TEXCOORD_0',
        doc
          .createAccessor()
          .setType('VEC2')
          .setBuffer(buffer)
          .setArray(new Float32Array([0, 1, 1, 1, 1, 0, 0, 0])),
      )
      .setIndices(
        doc
          .createAccessor()
          .setType('SCALAR')
          .setBuffer(buffer)
          .setArray(new Uint16Array([0, 1, 2, 0, 2, 3])),
      )
      .setMaterial(
        doc.createMaterial('tiles').setBaseColorTexture(
          doc
            .createTexture('colours')
            .setImage(new Uint8Array(PNG.sync.write(image)))
            .setMimeType('image/png'),
        ),
      );
    doc.createScene('user scene').addChild(doc.createNode('tile').setMesh(doc.createMesh('tile').addPrimitive(prim)));
    const userFile = join(dir, 'tile.glb');
    writeFileSync(userFile, await new WebIO().writeBinary(doc));
    const corruptFile = join(dir, 'corrupt.glb');
    writeFileSync(corruptFile, (await new WebIO().writeBinary(doc)).slice(0, 40));
    const input = (await page.$('input#file'))! as import('puppeteer-core').ElementHandle<HTMLInputElement>;
    await input.uploadFile(userFile);
    await page.waitForFunction('window.effectgraphGltfDemo.loads >= 2', { timeout: patient(30_000) });
    const pickedModel = () =>
      page.evaluate(() => {
        // The texture's pixels as the page's scene holds them, found by walking the graph.
        type Walked = { children?: Walked[]; attributes?: { source?: { width: number; data?: ArrayLike<number> } }[] };
        // A stack, not a named recursive function: tsx would wrap that in a helper the page lacks.
        const pending: Walked[] = [window.effectgraphDemo!.scene as unknown as Walked];
        let texels: number[] | undefined;
        while (pending.length > 0 && !texels) {
          const node = pending.shift()!;
          const texture = node.attributes?.find((a) => a.source?.data);
          if (texture) texels = Array.from(texture.source!.data!);
          pending.push(...(node.children ?? []));
        }
        return { model: window.effectgraphGltfDemo!.model, texels };
      });
    const picked = await pickedModel();
    console.log(
      `picked file: ${picked.model?.name}, ${picked.model?.shapes} shape, ${picked.model?.triangles} triangles; texture bytes as decoded in the browser: ${picked.texels?.join(',')}`,
    );
    assert.equal(picked.model?.name, 'tile.glb');
    assert.equal(picked.model?.triangles, 2);
    // Bottom row first (effectgraph's v = 0), exactly the PNG's bytes: no flip, premultiplication or colour conversion.
    assert.deepEqual(picked.texels, [0, 0, 255, 255, 255, 255, 255, 255, 255, 0, 0, 255, 0, 255, 0, 255]);
    // The same tile with its texture only as WebP (EXT_texture_webp, required), encoded
    // losslessly by this browser and decoded by it: the same bytes.
    const webp = await page.evaluate(async (rgba: number[]) => {
      const canvas = new OffscreenCanvas(2, 2);
      canvas.getContext('2d')!.putImageData(new ImageData(new Uint8ClampedArray(rgba), 2, 2), 0, 0);
      const blob = await canvas.convertToBlob({ type: 'image/webp', quality: 1 });
      return { type: blob.type, bytes: Array.from(new Uint8Array(await blob.arrayBuffer())) };
    }, tilePattern);
    assert.equal(webp.type, 'image/webp', 'this browser encodes WebP');
    doc.getRoot().listTextures()[0]!.setImage(new Uint8Array(webp.bytes)).setMimeType('image/webp');
    doc.createExtension(EXTTextureWebP).setRequired(true);
    const webpFile = join(dir, 'tile-webp.glb');
    writeFileSync(webpFile, await new WebIO().registerExtensions([EXTTextureWebP]).writeBinary(doc));
    await input.uploadFile(webpFile);
    await page.waitForFunction('window.effectgraphGltfDemo.loads >= 3', { timeout: patient(30_000) });
    const pickedWebp = await pickedModel();
    console.log(`picked WebP file: ${pickedWebp.model?.name}; texture bytes: ${pickedWebp.texels?.join(',')}`);
    assert.equal(
      pickedWebp.model?.name,
      'tile-webp.glb',
      `refused: ${await page.evaluate(() => window.effectgraphGltfDemo!.error)}`,
    );
    assert.deepEqual(pickedWebp.texels, picked.texels);
    await input.uploadFile(corruptFile);
    await page.waitForFunction('window.effectgraphGltfDemo.loads >= 4', { timeout: patient(30_000) });
    const refused = await page.evaluate(() => ({
      error: window.effectgraphGltfDemo!.error,
      shown: document.getElementById('model-error')!.textContent,
      model: window.effectgraphGltfDemo!.model?.name,
    }));
    console.log(`corrupt file: ${refused.shown}`);
    assert.match(
      refused.error ?? '',
      /^GLTFImportError: GLB header: declares \d+ bytes, the file has 40: it is truncated/,
    );
    assert.match(refused.shown ?? '', /^corrupt\.glb was refused/);
    assert.equal(refused.model, 'tile-webp.glb', 'a refused file leaves the model shown');
    await afterFrames();
    assert.deepEqual(problems, []);
    await page.close();
  });
});
