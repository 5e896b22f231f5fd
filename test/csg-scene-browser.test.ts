/**
 * The CSG-in-the-scene-graph page in Chromium: the solids are evaluated, not drawn as
 * their primitives. Measured where the page's own geometry projects: each of the key's
 * ten holes shows the grey floor behind it, directly and in the stencil mirror, where
 * the plain primitives show a brass drill cap; the floor where the sun shines through
 * each ball's hole in the slab is lit, where the plain slab and balls shadow it; and the
 * frame's plan shows the CSG pass, CSG in the reflection, the bump shader and both maps.
 */
import assert from 'node:assert/strict';
import { patient } from './helpers/patience.js';
import { join } from 'node:path';
import { describe, test } from 'node:test';
import { mat4, vec4 } from 'gl-matrix';
import type { Page } from 'puppeteer-core';
import { PNG } from 'pngjs';
import { useGallerySession } from './helpers/gallery-session.js';
import { flipRows, outputDir, writePng } from './helpers/image-compare.js';

const session = useGallerySession();

type Vec3 = [number, number, number];
type Point = readonly [number, number, number];

/** Waits for two more frames, so a change made on the page has been rendered. */
async function settle(page: Page): Promise<void> {
  const start = await page.evaluate(() => window.effectgraphDemo!.frames);
  await page.waitForFunction(
    (n: number) => window.effectgraphDemo!.frames >= n,
    { timeout: patient(30_000) },
    start + 2,
  );
}

describe('the CSG-in-the-scene page in Chromium', () => {
  test("holes through the key and through the slab's shadow are there with CSG and gone without", {
    timeout: patient(300_000),
  }, async () => {
    const page = await session.chromium.browser.newPage();
    const problems: string[] = [];
    page.on('pageerror', (error) => problems.push(`page error: ${(error as Error).message ?? String(error)}`));
    page.on('console', (message) => {
      if (message.type() === 'error') problems.push(`console error: ${message.text()}`);
    });
    await page.setViewport({ width: 960, height: 560 });
    const response = await page.goto(new URL('/csg-scene/', session.server.url).href, { waitUntil: 'load' });
    assert.equal(response?.status(), 200);
    await page.waitForFunction('window.effectgraphDemo !== undefined && window.effectgraphDemo.frames >= 2', {
      timeout: patient(30_000),
    });
    await page.addStyleTag({ content: '.overlay, .controls, details.explain-panel { visibility: hidden; }' });
    await settle(page);
    const explain = await page.$eval('#explain', (e) => e.textContent ?? '');
    const s = await page.evaluate(() => {
      const { camera, device } = window.effectgraphDemo!;
      return {
        view: Array.from(camera.viewMatrix()),
        projection: Array.from(camera.projectionMatrix(device.width / device.height)),
        facts: window.effectgraphCsgSceneDemo!,
      };
    });
    const screenshot = async () =>
      PNG.sync.read(Buffer.from(await (await page.$('canvas'))!.screenshot({ type: 'png' })));
    const carved = await screenshot();
    // Hidden for the screenshots, so clicked from the page: a checkbox's click() fires its change event.
    await page.$eval('#csg', (e) => (e as HTMLInputElement).click());
    await settle(page);
    const plain = await screenshot();
    const plainExplain = await page.$eval('#explain', (e) => e.textContent ?? '');
    for (const [name, shot] of [
      ['demo-csg-scene', carved],
      ['demo-csg-scene-plain', plain],
    ] as const) {
      writePng(join(outputDir, `${name}.png`), {
        width: shot.width,
        height: shot.height,
        data: flipRows(shot.data, shot.width, shot.height),
      });
    }

    const { width, height } = carved;
    const f = s.facts;
    const viewProjection = mat4.multiply(mat4.create(), s.projection as unknown as mat4, s.view as unknown as mat4);
    const toPixel = (p: Point): [number, number] => {
      const clip = vec4.transformMat4(vec4.create(), [p[0], p[1], p[2], 1], viewProjection);
      return [((clip[0]! / clip[3]! + 1) / 2) * width, ((1 - clip[1]! / clip[3]!) / 2) * height];
    };
    /** Mean sRGB colour of the (2r+1)² pixels around where `p` projects. */
    const colour = (shot: PNG, p: Point, r = 1): Vec3 => {
      const [cx, cy] = toPixel(p).map(Math.round) as [number, number];
      const sum: Vec3 = [0, 0, 0];
      for (let y = cy - r; y <= cy + r; y++)
        for (let x = cx - r; x <= cx + r; x++) {
          const i = (y * width + x) * 4;
          for (let k = 0; k < 3; k++) sum[k] += shot.data[i + k]!;
        }
      return sum.map((v) => v / (2 * r + 1) ** 2) as Vec3;
    };
    // Brass and the drills' bore are warm (red well above blue); the floor is grey. As a
    // share of red, so the dimmer reflection keeps its figure.
    const warmth = (c: Vec3) => (c[0] - c[2]) / Math.max(c[0], 1);
    const luma = (c: Vec3) => 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];

    // The key: each hole's centre on the front face, and the plate between the two rows.
    const { key } = f;
    const front = key.centre[2] + key.thickness / 2,
      back = key.centre[2] - key.thickness / 2;
    const holes = key.holes.map(([x, y]) => [key.centre[0] + x, key.centre[1] + y, front] as Vec3);
    const between = key.holes.slice(0, 5).map(([x]) => [key.centre[0] + x, key.centre[1], front] as Vec3);
    // In the mirror (the plane z = its centre's z) the camera sees the key's back face reflected.
    const reflect = (p: Vec3): Vec3 => [p[0], p[1], 2 * f.mirror.centre[2] - p[2]];
    const mirrored = key.holes.map(([x, y]) => reflect([key.centre[0] + x, key.centre[1] + y, back]));
    const mirroredBetween = key.holes.slice(0, 5).map(([x]) => reflect([key.centre[0] + x, key.centre[1], back]));
    const warmthOf = (shot: PNG, points: Vec3[]) => points.map((p) => warmth(colour(shot, p)));
    const keyFigures = {
      holes: [warmthOf(carved, holes), warmthOf(plain, holes)],
      plate: [warmthOf(carved, between), warmthOf(plain, between)],
      mirrorHoles: [warmthOf(carved, mirrored), warmthOf(plain, mirrored)],
      mirrorPlate: [warmthOf(carved, mirroredBetween), warmthOf(plain, mirroredBetween)],
    };
    const show = (v: number[], digits = 0) => v.map((x) => x.toFixed(digits)).join(' ');
    for (const [name, [on, off]] of Object.entries(keyFigures))
      console.log(`key ${name}: (red - blue) / red with CSG ${show(on!, 2)} | plain ${show(off!, 2)}`);

    // The slab: the ray to the sun through each ball's opening in the top face meets the
    // floor where the sun shines through; the ray through the slab's centre (solid from
    // top to bottom) meets the floor in its shadow.
    const { slab, sunDirection: d } = f;
    const top = slab.centre[1] + slab.height / 2;
    const toFloor = (x: number, z: number): Vec3 => {
      const t = top / -d[1];
      return [x + t * d[0], 0, z + t * d[2]];
    };
    const lit = slab.ballCentres.map((c) => toFloor(slab.centre[0] + c[0], slab.centre[2] + c[2]));
    const shade = toFloor(slab.centre[0], slab.centre[2]);
    const contrast = (shot: PNG) => lit.map((p) => luma(colour(shot, p, 2)) - luma(colour(shot, shade, 2)));
    const shadowOn = contrast(carved),
      shadowOff = contrast(plain);
    console.log(
      `slab shadow: luma of the floor through each hole minus the shadow's (${luma(colour(carved, shade, 2)).toFixed(0)}): CSG ${show(shadowOn)} | plain ${show(shadowOff)}`,
    );

    for (let k = 0; k < holes.length; k++) {
      assert.ok(keyFigures.holes[0]![k]! < 0.15, `key hole ${k + 1}: the floor should show through`);
      assert.ok(keyFigures.holes[1]![k]! > 0.3, `key hole ${k + 1}: the plain drill's cap should show`);
      assert.ok(
        keyFigures.mirrorHoles[0]![k]! < 0.15,
        `key hole ${k + 1} in the mirror: the floor should show through`,
      );
      assert.ok(
        keyFigures.mirrorHoles[1]![k]! > 0.3,
        `key hole ${k + 1} in the mirror: the plain drill's cap should show`,
      );
    }
    // (In the mirror the plain drills, standing out of the back face, hide the plate between the rows.)
    for (const v of [...keyFigures.plate.flat(), ...keyFigures.mirrorPlate[0]!])
      assert.ok(v > 0.3, 'the plate between the rows is brass');
    for (let k = 0; k < lit.length; k++) {
      assert.ok(shadowOn[k]! > 25, `the sun shines through the slab's hole ${k + 1}`);
      assert.ok(Math.abs(shadowOff[k]!) < 8, `without CSG, the floor behind hole ${k + 1} is in the shadow`);
    }

    // CSG back on, the mirror off, the carving ball moved out towards the block's corner.
    await page.$eval('#csg', (e) => (e as HTMLInputElement).click());
    await page.$eval('#mirror', (e) => (e as HTMLInputElement).click());
    await page.$eval('#ball', (e) => {
      (e as HTMLInputElement).value = '0.85';
      e.dispatchEvent(new Event('input'));
    });
    await settle(page);
    const moved = await screenshot();
    const movedExplain = await page.$eval('#explain', (e) => e.textContent ?? '');
    writePng(join(outputDir, 'demo-csg-scene-moved.png'), { width, height, data: flipRows(moved.data, width, height) });
    const [bx, by] = toPixel(f.block.centre).map(Math.round) as [number, number];
    let changed = 0,
      around = 0;
    for (let y = by - 50; y <= by + 50; y++)
      for (let x = bx - 50; x <= bx + 50; x++) {
        const i = (y * width + x) * 4;
        around++;
        if (Math.max(...[0, 1, 2].map((k) => Math.abs(moved.data[i + k]! - carved.data[i + k]!))) > 40) changed++;
      }
    console.log(`carving ball moved: ${changed} of ${around} px around the block changed by more than 40 levels`);
    assert.ok(changed > 300, 'moving the carving ball changes the carved block');
    assert.match(movedExplain, /csg \[full-shading\] by CSGTechnique/);
    assert.doesNotMatch(movedExplain, /^\d+\. mirror|CSG in reflections|Error:/m, 'without the mirror, no mirror pass');

    // Abb. 50b: the key see-through, peeled (§7.5); what lies behind the plate shows, the holes stay open.
    await page.$eval('#transparent', (e) => (e as HTMLInputElement).click());
    await settle(page);
    const seeThrough = await screenshot();
    const seeThroughExplain = await page.$eval('#explain', (e) => e.textContent ?? '');
    writePng(join(outputDir, 'demo-csg-scene-transparent-key.png'), {
      width,
      height,
      data: flipRows(seeThrough.data, width, height),
    });
    const plateThen = warmthOf(moved, between),
      plateNow = warmthOf(seeThrough, between),
      holesNow = warmthOf(seeThrough, holes);
    console.log(
      `transparent key: plate (red - blue) / red opaque ${show(plateThen, 2)} | transparent ${show(plateNow, 2)}; holes ${show(holesNow, 2)}`,
    );
    for (let k = 0; k < plateNow.length; k++)
      assert.ok(
        plateNow[k]! < 0.8 * plateThen[k]!,
        `plate point ${k + 1}: the grey behind shows through the transparent brass`,
      );
    for (const v of holesNow) assert.ok(v < 0.15, "the transparent key's holes stay open");
    assert.match(seeThroughExplain, /note: transparent CSG: 11 shape instances in 1 partial product/);
    assert.match(seeThroughExplain, /depth-peeling:layer-1 /);

    assert.match(explain, /csg \[full-shading\] by CSGTechnique/);
    assert.match(explain, /CSGTechnique for CSG in reflections/);
    assert.match(explain, /mirror:Shape "wall mirror"#1 \[full-shading\] by StencilMirrorTechnique/);
    assert.match(explain, /note: CSG: 3 solids as 3 partial products/);
    assert.match(explain, /BumpShader for Bumpmap draws 1 shape instance/);
    assert.match(explain, /shadow: DirectionalLight "sun" by ShadowMapTechnique/);
    assert.match(explain, /shadow: SpotLight "spot" by ShadowMapTechnique/);
    assert.doesNotMatch(explain, /Error:/, 'no error is shown');
    assert.doesNotMatch(plainExplain, /CSGTechnique|Error:/, 'without CSG nodes, no CSG pass');
    assert.deepEqual(problems, []);
    await page.close();
  });
});
