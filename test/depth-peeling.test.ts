import assert from 'node:assert/strict';
import { after, describe, test } from 'node:test';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { OrthographicCamera, type Camera } from '../src/scene/camera.js';
import { InvalidValueError } from '../src/scene/errors.js';
import { box, plane } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import { Scene } from '../src/scene/scene.js';
import { loadScene, saveScene } from '../src/scene/scene-file.js';
import { Shape } from '../src/scene/shape.js';
import { Transform } from '../src/scene/transform.js';
import type { TransparencySettings } from '../src/scene/transparency-settings.js';
import { Renderer } from '../src/renderer.js';
import { Alternative } from '../src/scene/alternative.js';
import { RenderTarget } from '../src/gl/framebuffer.js';
import { GreyscaleFilter } from '../src/scene/global-effects.js';
import { DirectionalLight } from '../src/scene/light.js';
import { ShadowCasting, Shadowed } from '../src/scene/shadow.js';
import { colorError, composite, traceLayers } from './helpers/transparency-reference.js';
import {
  interpenetratingCamera,
  interpenetratingScene,
  materialSurface,
  unlit,
} from './helpers/transparency-scenes.js';

const size = 80;
const device = createHeadlessDevice(size, size);
after(() => device.dispose());

const surfaceOf = materialSurface;
const interpenetrating = interpenetratingScene;
const camera = interpenetratingCamera;

function render(scene: Scene, cam: Camera = camera): { pixels: Uint8Array; explain: string; renderer: Renderer } {
  const renderer = new Renderer(device);
  renderer.render(scene, cam);
  return { pixels: device.readPixels(), explain: renderer.explain(), renderer };
}

describe('depth peeling (§3.3.2) against a ray-traced per-pixel sort', () => {
  const reference = traceLayers(interpenetrating({}), camera, size, size, surfaceOf);
  const complexity = Math.max(...reference.map((p) => p.layers.length));
  const exact = reference.map((p) => composite(p));

  test('the error falls with the layer count and vanishes once the layers cover the depth complexity', () => {
    assert.equal(complexity, 5, 'the scene has depth complexity 5 (sphere 2, box 2, plane 1)');
    const errors: number[] = [];
    for (let layers = 1; layers <= 8; layers++) {
      const { pixels, renderer, explain } = render(interpenetrating({ technique: 'depth-peeling', layers }));
      renderer.dispose();
      assert.equal([...explain.matchAll(/^\d+\. depth-peeling:layer-\d+ /gm)].length, layers, `${layers} layer passes`);
      assert.match(explain, new RegExp(`: ${layers} depth layers? peeled \\(fixed;`));
      const full = colorError(pixels, exact);
      // n layers peeled exactly are the reference cut after its n nearest layers.
      const truncated = colorError(
        pixels,
        reference.map((p) => composite(p, layers)),
      );
      console.log(
        `depth peeling, ${layers} layer(s): against all layers mean ${full.mean.toFixed(3)} max ${full.max.toFixed(0)} (${(100 * full.over8).toFixed(2)} % > 8); against the nearest ${layers} mean ${truncated.mean.toFixed(3)} (${(100 * truncated.over8).toFixed(2)} % > 8)`,
      );
      assert.ok(
        truncated.mean < 0.6 && truncated.over8 < 0.01,
        `layer ${layers}: the peeled layers are the ${layers} nearest ones`,
      );
      errors.push(full.mean);
    }
    for (let i = 1; i < errors.length; i++)
      assert.ok(errors[i]! <= errors[i - 1]! + 0.02, `error does not grow from ${i} to ${i + 1} layers`);
    assert.ok(errors[0]! > 10 * errors[complexity - 1]!, 'one layer is far off, five are right');
    for (let layers = complexity; layers <= 8; layers++)
      assert.ok(errors[layers - 1]! < 0.6, `${layers} layers: mean error ${errors[layers - 1]} < 0.6`);
  });

  test('every depth convention peels the same layers', () => {
    for (const convention of ['conventional', 'reversed-float', 'reversed-fragment-depth', 'logarithmic'] as const) {
      const renderer = new Renderer(device, { depthConvention: convention });
      renderer.render(interpenetrating({ technique: 'depth-peeling', layers: 6 }), camera);
      const e = colorError(device.readPixels(), exact);
      renderer.dispose();
      console.log(
        `depth peeling, 6 layers, ${convention}: mean ${e.mean.toFixed(3)} (${(100 * e.over8).toFixed(2)} % > 8)`,
      );
      assert.ok(e.mean < 0.6 && e.over8 < 0.01, convention);
    }
  });

  test('interpenetrating transparent shapes: sorted transparency is measurably wrong, depth peeling right', () => {
    const sorted = render(interpenetrating({ technique: 'sorted' }));
    sorted.renderer.dispose();
    const peeled = render(interpenetrating({ technique: 'depth-peeling', layers: 6 }));
    peeled.renderer.dispose();
    const s = colorError(sorted.pixels, exact),
      p = colorError(peeled.pixels, exact);
    console.log(
      `interpenetrating: sorted mean ${s.mean.toFixed(3)} max ${s.max.toFixed(0)} (${(100 * s.over8).toFixed(1)} % > 8); depth peeling mean ${p.mean.toFixed(3)} max ${p.max.toFixed(0)} (${(100 * p.over8).toFixed(2)} % > 8)`,
    );
    assert.ok(s.over8 > 0.05, 'sorting whole shapes gets many pixels wrong');
    assert.ok(s.mean > 5 * p.mean, 'depth peeling is several times closer');
    assert.ok(p.over8 < 0.01);
  });

  test('adaptive mode stops at the first empty layer: the count used is the depth complexity', () => {
    const { pixels, explain, renderer } = render(
      interpenetrating({ technique: 'depth-peeling', layers: 'adaptive', maxLayers: 8 }),
    );
    renderer.dispose();
    console.log(
      explain
        .split('\n')
        .filter((l) => l.includes('depth-peeling:composite'))
        .join('\n'),
    );
    assert.match(
      explain,
      new RegExp(
        `${complexity} depth layers used of ${complexity + 1} peeled \\(adaptive, synchronous occlusion queries: layer ${complexity + 1} came out empty\\)`,
      ),
    );
    assert.equal(
      [...explain.matchAll(/^\d+\. depth-peeling:layer-\d+ /gm)].length,
      complexity + 1,
      'the empty layer is the last one peeled',
    );
    const e = colorError(pixels, exact);
    console.log(`adaptive: mean ${e.mean.toFixed(3)}`);
    assert.ok(e.mean < 0.6);
  });

  test('adaptive mode counts stacked quads exactly and honours maxLayers', () => {
    const ortho = new OrthographicCamera({
      left: -1,
      right: 1,
      bottom: -1,
      top: 1,
      near: 1,
      far: 20,
      position: [0, 0, 10],
      target: [0, 0, 0],
    });
    const quads = (transparency: Partial<TransparencySettings>) =>
      new Scene(
        [0, 1, 2, 3, 4].map(
          (z) =>
            new Group([
              Transform.translate(0, 0, z * 0.5),
              new Shape(plane({ width: 1.5 - 0.2 * z, height: 1.5 - 0.2 * z }), {
                material: unlit([0.2 * z, 0.5, 1 - 0.2 * z], z === 0 ? 1 : 0.4, false),
              }),
            ]),
        ),
        { transparency },
      );
    const all = render(quads({ technique: 'depth-peeling', layers: 'adaptive' }), ortho);
    all.renderer.dispose();
    assert.match(
      all.explain,
      /4 depth layers used of 5 peeled \(adaptive, synchronous occlusion queries: layer 5 came out empty\)/,
    );
    const capped = render(quads({ technique: 'depth-peeling', layers: 'adaptive', maxLayers: 2 }), ortho);
    capped.renderer.dispose();
    assert.match(
      capped.explain,
      /2 depth layers used of 2 peeled \(adaptive, synchronous occlusion queries: maxLayers 2 reached\)/,
    );
  });
});

describe('depth peeling composes with the frame around it', () => {
  test('into an rgba8 target (sRGB values, its own depth24-stencil8), under a global filter, beside a shadowed light', () => {
    const reference = traceLayers(interpenetrating({}), camera, size, size, surfaceOf).map((p) => composite(p));
    const scene = interpenetrating({ technique: 'depth-peeling', layers: 6 });
    const renderer = new Renderer(device);
    // A user target receiving sRGB values: the frame is that target, with its own depth format.
    const target = new RenderTarget(device, { width: size, height: size, color: ['rgba8'] });
    renderer.render(scene, camera, { target });
    device.gl.bindFramebuffer(device.gl.FRAMEBUFFER, target.handle);
    const intoTarget = device.readPixels();
    device.gl.bindFramebuffer(device.gl.FRAMEBUFFER, null);
    target.dispose();
    // A filter of amount 0 changes nothing but routes the frame through the MultiSceneRenderer's targets.
    scene.effects = [new GreyscaleFilter({ amount: 0 })];
    renderer.render(scene, camera);
    const filtered = device.readPixels();
    // A shadowed light adds a light pass and a shadow map; black diffuse keeps the unlit colours.
    const sun = new DirectionalLight({ direction: [-0.3, -1, -0.5] });
    const lit = interpenetrating({ technique: 'depth-peeling', layers: 6 });
    [sun, new ShadowCasting({ light: sun }), new Shadowed({ light: sun })].forEach((node, i) => {
      lit.insert(i, node);
    });
    renderer.render(lit, camera);
    const shadowed = device.readPixels();
    assert.match(renderer.explain(), /shadow-map/);
    renderer.dispose();
    const t = colorError(intoTarget, reference),
      f = colorError(filtered, reference),
      l = colorError(shadowed, reference);
    console.log(
      `depth peeling into an rgba8 target: mean ${t.mean.toFixed(3)} (${(100 * t.over8).toFixed(2)} % > 8); under a filter: mean ${f.mean.toFixed(3)}; beside a shadowed light: mean ${l.mean.toFixed(3)}`,
    );
    assert.ok(l.mean < 0.6 && l.over8 < 0.01, 'beside a shadow map and its light pass: exact');
    // Blending sRGB values instead of linear light is what an rgba8 target asks for: close, not exact.
    assert.ok(t.mean < 4 && t.over8 < 0.2, 'sRGB-value blending stays near the linear reference');
    assert.ok(f.mean < 0.6 && f.over8 < 0.01, 'through the filter chain: exact');
  });
});

describe('depth peeling and alternatives after a lost context', () => {
  test('a restored context draws the same image with as many resources', () => {
    const scene = interpenetrating({ technique: 'depth-peeling', layers: 'adaptive' });
    scene.add(
      new Group([
        new Alternative({ id: 'a', alpha: 0.5 }),
        Transform.translate(1.2, 0.8, 0),
        new Shape(box({ size: 0.5 }), { material: unlit([0.9, 0.9, 0.2]) }),
      ]),
    );
    const renderer = new Renderer(device);
    renderer.render(scene, camera);
    const before = device.readPixels();
    const live = device.resources.count();
    device.simulateContextLoss();
    renderer.render(scene, camera);
    device.simulateContextRestore();
    renderer.render(scene, camera);
    const after = device.readPixels();
    let differing = 0;
    for (let i = 0; i < before.length; i += 4)
      if (before[i] !== after[i] || before[i + 1] !== after[i + 1] || before[i + 2] !== after[i + 2]) differing++;
    console.log(
      `after a context restore: ${differing} pixels differ; resources ${live} before, ${device.resources.count()} after`,
    );
    assert.equal(differing, 0);
    assert.equal(device.resources.count(), live);
    assert.match(renderer.explain(), /5 depth layers used of 6 peeled/);
    renderer.dispose();
  });
});

describe('depth peeling is declared per scene and left out where not needed', () => {
  test('without transparent shapes a depth-peeling scene makes no pass, target or program for it', () => {
    const opaque = (transparency: Partial<TransparencySettings>) =>
      new Scene([new Shape(box({ size: 1 }), { material: unlit([0.5, 0.5, 0.5], 1) })], { transparency });
    const a = render(opaque({ technique: 'depth-peeling', layers: 8 }));
    const stats = { ...a.renderer.stats };
    a.renderer.dispose();
    const b = render(opaque({}));
    assert.equal(stats.passes, 1);
    assert.equal(stats.programs, b.renderer.stats.programs);
    assert.equal(stats.renderTargets, b.renderer.stats.renderTargets);
    assert.match(a.explain, /left out: DepthPeelingTechnique \(no shape has material alpha < 1\)/);
    b.renderer.dispose();
  });

  test('sorted (the default) makes no peeling pass; depth peeling adds its layer targets only while asked', () => {
    const sorted = render(interpenetrating({}));
    assert.doesNotMatch(sorted.explain, /depth-peeling/);
    const targetsSorted = sorted.renderer.stats.renderTargets;
    sorted.renderer.dispose();
    const renderer = new Renderer(device);
    const scene = interpenetrating({ technique: 'depth-peeling', layers: 3 });
    renderer.render(scene, camera);
    const targetsPeeling = renderer.stats.renderTargets;
    scene.transparency = { technique: 'sorted' };
    assert.equal(scene.transparency.layers, 3, 'a partial setting keeps the rest');
    renderer.render(scene, camera);
    renderer.render(scene, camera);
    console.log(
      `render targets: sorted ${targetsSorted}, depth peeling ${targetsPeeling}, back to sorted ${renderer.stats.renderTargets}`,
    );
    assert.equal(targetsPeeling, targetsSorted + 3, 'two layer targets (ping-pong) and one accumulation target');
    assert.equal(renderer.stats.renderTargets, targetsSorted, 'freed once the scene no longer asks for peeling');
    renderer.dispose();
    assert.equal(device.resources.count(), 0, 'dispose frees every target, texture and program');
  });

  test('bad settings are refused with the property named; the scene file keeps the setting', () => {
    assert.throws(
      () => new Scene([], { transparency: { layers: 0 } }),
      (e: unknown) =>
        e instanceof InvalidValueError &&
        /transparency\.layers: expected an integer in \[1,16\] or "adaptive", got 0/.test(e.message),
    );
    assert.throws(
      () => new Scene([], { transparency: { technique: 'peeling' as never } }),
      /transparency\.technique: expected one of "sorted", "depth-peeling"/,
    );
    assert.throws(
      () => new Scene([], { transparency: { passes: 4 } as never }),
      /transparency\.passes: is not an option; use "layers"/,
    );
    assert.throws(
      () => new Scene([], { useOrderIndependentTransparency: true } as never),
      /use transparency: \{ technique: "depth-peeling" \}/,
    );
    const scene = new Scene([], { transparency: { technique: 'depth-peeling', layers: 'adaptive', maxLayers: 6 } });
    const loaded = loadScene(JSON.parse(JSON.stringify(saveScene(scene)))).scene;
    assert.deepEqual(loaded.transparency, { technique: 'depth-peeling', layers: 'adaptive', maxLayers: 6 });
    assert.throws(
      () => loadScene({ transparency: { layers: 99 }, children: [] }),
      /scene\.transparency\.layers: expected an integer in \[1,16\]/,
    );
  });
});
