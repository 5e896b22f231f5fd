import assert from 'node:assert/strict';
import { join } from 'node:path';
import { after, describe, test } from 'node:test';
import { build, type Metafile } from 'esbuild';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { CSGPartialProduct, CSGPrimitive, CSGSubtraction } from '../src/scene/csg.js';
import { box, sphere } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import { AmbientLight, DirectionalLight } from '../src/scene/light.js';
import { Scene } from '../src/scene/scene.js';
import { ShadowCasting, Shadowed } from '../src/scene/shadow.js';
import { Shape } from '../src/scene/shape.js';
import { Transform } from '../src/scene/transform.js';
import { csgEffects } from '../src/techniques/csg/effects.js';
import { MissingEffectModuleError } from '../src/techniques/core/effect-module.js';
import { PassPlanningError } from '../src/techniques/core/pass-planner.js';
import { CoreRenderer, Renderer } from '../src/techniques/core/renderer.js';
import { shadowEffects } from '../src/techniques/shadows/effects.js';

const root = join(import.meta.dirname, '..');
// The built package, as a user's bundler sees it (package.json says sideEffects: false).
const dist = join(root, 'dist', 'index.js');

/** The files of the shadow and CSG modules in dist: none may reach a bundle that uses only the core. */
const moduleFile =
  /^dist\/(csg\/|techniques\/(csg|shadows)\/|shaders\/(shadow-|chunks\/shadow-lookup)|scene\/csg-normal-form)/;

async function bundle(
  entry: string,
): Promise<{ bytes: number; text: string; inputs: Metafile['outputs'][string]['inputs'] }> {
  const result = await build({
    stdin: { contents: entry, resolveDir: root, sourcefile: 'entry.js' },
    bundle: true,
    minify: true,
    treeShaking: true,
    format: 'esm',
    platform: 'browser',
    write: false,
    metafile: true,
    logLevel: 'silent',
  });
  const output = Object.values(result.metafile.outputs)[0]!;
  return { bytes: result.outputFiles[0]!.contents.length, text: result.outputFiles[0]!.text, inputs: output.inputs };
}

/** What `fn` throws, or undefined. */
function thrown(fn: () => void): unknown {
  try {
    fn();
  } catch (error) {
    return error;
  }
  return undefined;
}

const sceneEntry = (renderer: string) => `
import { AmbientLight, DirectionalLight, Material, PerspectiveCamera, Scene, Shape, Transform, box, createBrowserDevice, sphere, ${renderer} } from ${JSON.stringify(dist)};
const scene = new Scene([
  new AmbientLight({ intensity: 0.1 }), new DirectionalLight({ direction: [-1, -2, -1] }),
  new Shape(box(), { material: new Material({ diffuse: [0.9, 0.2, 0.2] }) }), Transform.translate(1.5, 0, 0), new Shape(sphere({ radius: 0.5 })),
]);
const camera = new PerspectiveCamera({ position: [2, 2, 5], target: [0.7, 0, 0] });
new ${renderer}(createBrowserDevice(document.querySelector('canvas'))).render(scene, camera);
`;

describe('tree-shaking: a bundle of the core renderer leaves the shadow and CSG modules out', () => {
  test('esbuild keeps no file of the shadow or CSG module in a CoreRenderer bundle, and the full Renderer bundle is larger by at least their bytes', async () => {
    const core = await bundle(sceneEntry('CoreRenderer'));
    const full = await bundle(sceneEntry('Renderer'));
    const kept = Object.keys(core.inputs).filter((file) => moduleFile.test(file));
    const moduleInputs = Object.entries(full.inputs).filter(([file]) => moduleFile.test(file));
    const moduleBytes = moduleInputs.reduce((sum, [, input]) => sum + input.bytesInOutput, 0);
    console.log(
      `bundles (esbuild, minified, esm, browser): CoreRenderer ${core.bytes} bytes, Renderer ${full.bytes} bytes, ratio ${(core.bytes / full.bytes).toFixed(3)}; ` +
        `the Renderer bundle holds ${moduleInputs.length} shadow/CSG module files with ${moduleBytes} bytes; the core bundle holds ${kept.length}`,
    );
    assert.deepEqual(kept, [], 'no shadow or CSG module file in the core bundle');
    assert.ok(
      moduleInputs.length >= 20,
      `the full bundle holds the modules (${moduleInputs.length} files), so the check above means something`,
    );
    const saved = full.bytes - core.bytes;
    assert.ok(
      saved >= moduleBytes,
      `the core bundle is smaller by ${saved} bytes, at least the modules' ${moduleBytes}`,
    );
    // Shadows without CSG: the CSG library comes only with csgEffects (CSG casters of shadow maps are drawn through it).
    const shadowsOnly = await bundle(
      sceneEntry('CoreRenderer')
        .replace(', CoreRenderer }', ', CoreRenderer, shadowEffects }')
        .replace(
          "new CoreRenderer(createBrowserDevice(document.querySelector('canvas')))",
          "new CoreRenderer(createBrowserDevice(document.querySelector('canvas')), { effects: [shadowEffects] })",
        ),
    );
    const csgKept = Object.keys(shadowsOnly.inputs).filter((file) =>
      /^dist\/(csg\/|techniques\/csg\/|scene\/csg-normal-form)/.test(file),
    );
    const shadowFiles = Object.keys(shadowsOnly.inputs).filter((file) =>
      /^dist\/techniques\/shadows\/map-technique/.test(file),
    );
    console.log(`CoreRenderer + shadowEffects: ${shadowsOnly.bytes} bytes, ${csgKept.length} CSG files`);
    assert.equal(shadowFiles.length, 1, 'the shadow module is in that bundle');
    assert.deepEqual(csgKept, [], 'no CSG library, CSG technique or normal form in a bundle with shadows only');
    // The rest of the core does not pull the modules in either: scene files (which name ShadowCasting and CSG nodes), picking, the id pass.
    const wider =
      await bundle(`import { CoreRenderer, IdPass, Picker, inspect, loadScene } from ${JSON.stringify(dist)};
export const run = (device, json) => { const { scene, camera } = loadScene(json); new CoreRenderer(device).render(scene, camera); return [IdPass, Picker, inspect]; };`);
    const widerKept = Object.keys(wider.inputs).filter((file) => moduleFile.test(file));
    console.log(
      `CoreRenderer + loadScene + Picker + IdPass + inspect: ${wider.bytes} bytes, ${widerKept.length} shadow/CSG module files`,
    );
    assert.deepEqual(widerKept, []);
    // Strings minification keeps: class labels for messages and GLSL identifiers.
    for (const marker of [
      'ShadowVolumeTechnique',
      'SoftShadowMapTechnique',
      'CSGTechnique',
      'renderCSG',
      'uShadowViewToCube',
      'uLayerDepth',
    ]) {
      assert.ok(full.text.includes(marker), `the Renderer bundle contains "${marker}"`);
      assert.ok(!core.text.includes(marker), `the CoreRenderer bundle does not contain "${marker}"`);
    }
  });
});

describe('CoreRenderer: the core with the modules it is given', () => {
  const size = 128;
  const device = createHeadlessDevice(size, size);
  after(() => device.dispose());
  const camera = new PerspectiveCamera({ fovY: 0.8, near: 0.1, far: 50, position: [2, 2, 5], target: [0.7, 0, 0] });
  const draw = (renderer: CoreRenderer, scene: Scene) => {
    renderer.render(scene, camera);
    return Uint8Array.from(device.readPixels());
  };
  const differing = (a: Uint8Array, b: Uint8Array) => {
    let n = 0;
    for (let i = 0; i < a.length; i += 4)
      if (a[i] !== b[i] || a[i + 1] !== b[i + 1] || a[i + 2] !== b[i + 2] || a[i + 3] !== b[i + 3]) n++;
    return n;
  };
  const readmeScene = () =>
    new Scene(
      [
        new AmbientLight({ intensity: 0.1 }),
        new DirectionalLight({ direction: [-1, -2, -1] }),
        new Shape(box(), { material: { diffuse: [0.9, 0.2, 0.2] } }),
        Transform.translate(1.5, 0, 0),
        new Shape(sphere({ radius: 0.5 }), { material: { diffuse: [0.2, 0.6, 0.9], shininess: 64 } }),
      ],
      { background: [0.1, 0.1, 0.12, 1] },
    );

  test('the README scene drawn by CoreRenderer is pixel for pixel the one Renderer draws', () => {
    const scene = readmeScene();
    const coreRenderer = new CoreRenderer(device);
    const fullRenderer = new Renderer(device);
    const core = draw(coreRenderer, scene);
    const full = draw(fullRenderer, scene);
    // explain() says what the core renderer lacks; Renderer says why it drew no shadow.
    assert.match(
      coreRenderer.explain(),
      /left out: shadowEffects \(this renderer was made without that effect module\)/,
    );
    assert.match(coreRenderer.explain(), /left out: csgEffects/);
    assert.match(fullRenderer.explain(), /left out: shadow techniques \(no ShadowCasting or Shadowed in the scene\)/);
    assert.doesNotMatch(fullRenderer.explain(), /Effects \(this renderer/);
    const lit = core.filter((v, i) => i % 4 === 0 && v > 40).length;
    const differ = differing(core, full);
    console.log(
      `README scene ${size}²: ${differ} of ${size * size} pixels differ between CoreRenderer and Renderer; ${lit} pixels lit`,
    );
    assert.ok(lit > 500, 'the scene is drawn');
    assert.equal(differ, 0);
  });

  test('a scene with shadows is refused by a CoreRenderer without shadowEffects, naming the attribute and the module; with the module it matches Renderer', () => {
    const sun = new DirectionalLight({ direction: [-0.4, -1, -0.3] });
    const shadowScene = (shadows: boolean) =>
      new Scene([
        new AmbientLight({ intensity: 0.2 }),
        sun,
        new Group([
          ...(shadows ? [new Shadowed({ light: sun, name: 'floor-receives' })] : []),
          Transform.translate(0, -0.5, 0),
          new Shape(box({ width: 6, height: 0.2, depth: 6 }), { name: 'floor' }),
        ]),
        new Group([
          ...(shadows ? [new ShadowCasting({ light: sun })] : []),
          Transform.translate(0, 0.5, 0),
          new Shape(sphere({ radius: 0.6 }), { name: 'ball' }),
        ]),
      ]);
    const scene = shadowScene(true);
    const core = new CoreRenderer(device);
    const error = thrown(() => core.render(scene, camera));
    assert.ok(
      error instanceof MissingEffectModuleError && error instanceof PassPlanningError,
      `a MissingEffectModuleError, a PassPlanningError (got ${String(error)})`,
    );
    const { message } = error;
    console.log(`refused: ${message}`);
    assert.match(message, /Shadowed "floor-receives" \(for Shape "floor"\) declares shadows/);
    assert.match(message, /shadowEffects/);
    // The renderer and the context stay usable.
    const plain = readmeScene();
    assert.equal(
      differing(draw(core, plain), draw(new Renderer(device), plain)),
      0,
      'the core renderer still draws after the refusal',
    );
    const withShadows = draw(new CoreRenderer(device, { effects: [shadowEffects] }), scene);
    const full = draw(new Renderer(device), scene);
    const differ = differing(withShadows, full);
    const unshadowed = draw(core, shadowScene(false));
    let shadowed = 0;
    for (let i = 0; i < unshadowed.length; i += 4) if (unshadowed[i]! - withShadows[i]! > 30) shadowed++;
    console.log(
      `shadow scene: CoreRenderer with shadowEffects vs Renderer: ${differ} pixels differ; ${shadowed} pixels are darker by > 30/255 than without the shadow attributes (the shadow)`,
    );
    assert.equal(differ, 0);
    assert.ok(shadowed > 100, 'the shadow module drew a shadow');
  });

  test('CSG trees and partial products are refused by a CoreRenderer without csgEffects, naming the node and the module', () => {
    const tree = new CSGSubtraction(
      new CSGPrimitive([new Shape(box({ size: 1.2 }))]),
      new CSGPrimitive([new Shape(sphere({ radius: 0.8 }))]),
      { name: 'drilled' },
    );
    const core = new CoreRenderer(device, { effects: [shadowEffects] });
    const treeError = thrown(() =>
      core.render(new Scene([new DirectionalLight({ direction: [0, -1, -1] }), tree]), camera),
    );
    assert.ok(treeError instanceof MissingEffectModuleError, `a MissingEffectModuleError (got ${String(treeError)})`);
    console.log(`refused: ${treeError.message}`);
    assert.match(
      treeError.message,
      /CSGSubtraction "drilled" \(for Shape #\d+\) declares a CSG solid, but this renderer was made without csgEffects/,
    );
    const product = new Scene([
      new DirectionalLight({ direction: [0, -1, -1] }),
      new Group([new CSGPartialProduct({ name: 'cut' }), new Shape(box())]),
    ]);
    assert.throws(
      () => core.render(product, camera),
      /CSGPartialProduct "cut" \(for Shape #\d+\) declares a CSG solid.*csgEffects/,
    );
    const csgScene = new Scene([
      new AmbientLight({ intensity: 0.2 }),
      new DirectionalLight({ direction: [-1, -2, -1] }),
      tree,
    ]);
    const withCSG = draw(new CoreRenderer(device, { effects: [csgEffects] }), csgScene);
    const full = draw(new Renderer(device), csgScene);
    const differ = differing(withCSG, full);
    console.log(`CSG scene: CoreRenderer with csgEffects vs Renderer: ${differ} pixels differ`);
    assert.equal(differ, 0);
    assert.throws(() => new CoreRenderer(device, { effects: [csgEffects, csgEffects] }), /csgEffects twice/);
  });
});
