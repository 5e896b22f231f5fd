import assert from 'node:assert/strict';
import { join } from 'node:path';
import { after, describe, test } from 'node:test';
import { build, type Metafile } from 'esbuild';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { CSGPartialProduct, CSGPrimitive, CSGSubtraction } from '../src/scene/csg.js';
import { box, plane, sphere } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import { AmbientLight, DirectionalLight } from '../src/scene/light.js';
import { Scene } from '../src/scene/scene.js';
import { ShadowCasting, Shadowed } from '../src/scene/shadow.js';
import { Shape } from '../src/scene/shape.js';
import { Transform } from '../src/scene/transform.js';
import { csgEffects } from '../src/techniques/csg/effects.js';
import { highlightEffects } from '../src/techniques/highlighting/effects.js';
import { mirrorEffects } from '../src/techniques/mirrors/effects.js';
import { shadingEffects } from '../src/techniques/shading/effects.js';
import { pbrEffects } from '../src/techniques/shading/pbr-effects.js';
import { PBRShading } from '../src/scene/pbr-shading.js';
import { differingPixels } from './helpers/image-compare.js';
import { transparencyEffects } from '../src/techniques/transparency/effects.js';
import { Mirrored, PlanarMirror } from '../src/scene/mirror.js';
import { Silhouette } from '../src/scene/silhouette.js';
import { ToonShading } from '../src/scene/surface-shading.js';
import type { SceneNode } from '../src/scene/node.js';
import { MissingEffectModuleError } from '../src/techniques/core/effect-module.js';
import { PassPlanningError } from '../src/techniques/core/pass-planner.js';
import { Renderer } from '../src/renderer.js';
import { CoreRenderer } from '../src/techniques/core/renderer.js';
import { shadowEffects } from '../src/techniques/shadows/effects.js';

const root = join(import.meta.dirname, '..');
// The built package, as a user's bundler sees it (package.json says sideEffects: false).
const dist = join(root, 'dist', 'index.js');

/** The files of each effect module in dist: none may reach a bundle whose renderer is made without the module. */
const moduleFiles = {
  shadowEffects: /^dist\/(techniques\/shadows\/|shaders\/(shadow-|chunks\/shadow-lookup))/,
  mirrorEffects: /^dist\/techniques\/mirrors\/(?!reflection-lookup)/,
  shadingEffects:
    /^dist\/(techniques\/shading\/(effects|bump-shader|npr-shaders?|gooch-shader|hatching-shader|toon-shader|edge-enhancement-(shader|technique))\.|shaders\/edge-enhancement-program)/,
  csgEffects: /^dist\/(csg\/|techniques\/csg\/(?!membership)|scene\/csg-normal-form)/,
  transparencyEffects: /^dist\/techniques\/transparency\//,
  highlightEffects: /^dist\/(techniques\/highlighting\/|shaders\/(halo|silhouette|texture-edges)-program)/,
  pbrEffects: /^dist\/(techniques\/shading\/pbr-|shaders\/chunks\/pbr-lighting)/,
} as const;
type ModuleName = keyof typeof moduleFiles;
const moduleNames = Object.keys(moduleFiles) as ModuleName[];
const moduleFile = new RegExp(
  Object.values(moduleFiles)
    .map((r) => `(${r.source})`)
    .join('|'),
);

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

const withModules = (modules: readonly string[]) =>
  sceneEntry('CoreRenderer')
    .replace(', CoreRenderer }', `, CoreRenderer${modules.map((m) => `, ${m}`).join('')} }`)
    .replace(
      "new CoreRenderer(createBrowserDevice(document.querySelector('canvas')))",
      `new CoreRenderer(createBrowserDevice(document.querySelector('canvas')), { effects: [${modules.join(', ')}] })`,
    );

/** The bytes in a bundle of each module's files. */
function moduleBytes(
  inputs: Metafile['outputs'][string]['inputs'],
): Record<ModuleName, { files: number; bytes: number }> {
  const out = {} as Record<ModuleName, { files: number; bytes: number }>;
  for (const name of moduleNames) {
    const mine = Object.entries(inputs).filter(([file]) => moduleFiles[name].test(file));
    out[name] = { files: mine.length, bytes: mine.reduce((sum, [, input]) => sum + input.bytesInOutput, 0) };
  }
  return out;
}

describe('tree-shaking: a bundle carries the code of the effect modules its renderer is given, and no other', () => {
  test("a CoreRenderer bundle holds no file of any effect module; each module alone brings its own files and no other module's", async () => {
    const core = await bundle(sceneEntry('CoreRenderer'));
    const full = await bundle(sceneEntry('Renderer'));
    const inFull = moduleBytes(full.inputs);
    const kept = Object.keys(core.inputs).filter((file) => moduleFile.test(file));
    const totalModuleBytes = moduleNames.reduce((sum, name) => sum + inFull[name].bytes, 0);
    console.log(
      `bundles (esbuild, minified, esm, browser): CoreRenderer ${core.bytes} bytes, Renderer ${full.bytes} bytes, ratio ${(core.bytes / full.bytes).toFixed(3)}; the core bundle holds ${kept.length} module files`,
    );
    assert.deepEqual(kept, [], 'no effect module file in the core bundle');
    assert.ok(
      full.bytes - core.bytes >= totalModuleBytes,
      `the core bundle is smaller by at least the modules' ${totalModuleBytes} bytes`,
    );
    for (const name of moduleNames) {
      const alone = await bundle(withModules([name]));
      const bytes = moduleBytes(alone.inputs);
      const others = moduleNames.filter((other) => other !== name && bytes[other].files > 0);
      console.log(
        `CoreRenderer + ${name}: ${alone.bytes} bytes (+${alone.bytes - core.bytes} over the core); ${bytes[name].files} files of the module with ${bytes[name].bytes} bytes; in the full bundle ${inFull[name].files} files`,
      );
      assert.ok(bytes[name].files > 0 && bytes[name].files === inFull[name].files, `${name}'s files are in its bundle`);
      assert.deepEqual(others, [], `a bundle with ${name} alone holds no other module's files`);
    }
    // The rest of the core does not pull the modules in either: scene files (which name every effect's nodes), picking, the id pass.
    const wider = await bundle(`import { CoreRenderer, loadScene } from ${JSON.stringify(dist)};
import { Picker } from ${JSON.stringify(join(root, 'dist', 'picking.js'))};
import { IdPass, inspect } from ${JSON.stringify(join(root, 'dist', 'extend.js'))};
export const run = (device, json) => { const { scene, camera } = loadScene(json); new CoreRenderer(device).render(scene, camera); return [IdPass, Picker, inspect]; };`);
    const widerKept = Object.keys(wider.inputs).filter((file) => moduleFile.test(file));
    console.log(
      `CoreRenderer + loadScene + Picker + IdPass + inspect: ${wider.bytes} bytes, ${widerKept.length} module files`,
    );
    assert.deepEqual(widerKept, []);
    // Strings minification keeps: class labels for messages and GLSL identifiers.
    for (const marker of [
      'ShadowVolumeTechnique',
      'CSGTechnique',
      'renderCSG',
      'StencilMirrorTechnique',
      'DepthPeelingTechnique',
      'HaloTechnique',
      'ToonShader',
      'uLayerDepth',
      'PBRShader',
      'uMetallicRoughnessMap',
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
    // explain() names the modules each renderer has; Renderer says why it drew no shadow.
    assert.match(coreRenderer.explain(), /effect modules: none/);
    assert.match(
      fullRenderer.explain(),
      /effect modules: csgEffects, shadowEffects, mirrorEffects, shadingEffects, pbrEffects, transparencyEffects, highlightEffects/,
    );
    assert.match(fullRenderer.explain(), /left out: shadow techniques \(no ShadowCasting or Shadowed in the scene\)/);
    assert.doesNotMatch(fullRenderer.explain(), /Effects \(this renderer/);
    const lit = core.filter((v, i) => i % 4 === 0 && v > 40).length;
    const differ = differingPixels(core, full, { alpha: true });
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
      differingPixels(draw(core, plain), draw(new Renderer(device), plain), { alpha: true }),
      0,
      'the core renderer still draws after the refusal',
    );
    const withShadows = draw(new CoreRenderer(device, { effects: [shadowEffects] }), scene);
    const full = draw(new Renderer(device), scene);
    const differ = differingPixels(withShadows, full, { alpha: true });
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
    const differ = differingPixels(withCSG, full, { alpha: true });
    console.log(`CSG scene: CoreRenderer with csgEffects vs Renderer: ${differ} pixels differ`);
    assert.equal(differ, 0);
    assert.throws(() => new CoreRenderer(device, { effects: [csgEffects, csgEffects] }), /csgEffects twice/);
  });

  test("mirrors, transparency, highlighting, surface shading and PBR are each refused by a CoreRenderer without their module, naming the attribute and the module; with it the image is Renderer's", () => {
    const cases: { module: ModuleName; what: RegExp; declare: () => SceneNode[] }[] = [
      {
        module: 'mirrorEffects',
        what: /PlanarMirror "glass wall" \(for Shape "wall"\) declares a mirror/,
        declare: () => [
          ...(() => {
            const mirror = new PlanarMirror({ name: 'glass wall', brightness: 0.8 });
            return [
              new Group([
                mirror,
                Transform.translate(0, 0, -1.5),
                new Shape(plane({ width: 4, height: 3 }), { name: 'wall' }),
              ]),
              new Mirrored({ mirror }),
            ];
          })(),
        ],
      },
      {
        module: 'transparencyEffects',
        what: /Material #\d+ \(for Shape "pane"\) declares a transparent material/,
        declare: () => [
          new Shape(box({ size: 0.8 }), { name: 'pane', material: { diffuse: [0.2, 0.8, 0.3], alpha: 0.5 } }),
        ],
      },
      {
        module: 'highlightEffects',
        what: /Silhouette "outline" \(for Shape "picked"\) declares a silhouette/,
        declare: () => [
          new Group([new Silhouette({ name: 'outline' }), new Shape(sphere({ radius: 0.4 }), { name: 'picked' })]),
        ],
      },
      {
        module: 'shadingEffects',
        what: /ToonShading "cel" \(for Shape "toon"\) declares a surface shading/,
        declare: () => [
          new Group([new ToonShading({ name: 'cel' }), new Shape(sphere({ radius: 0.4 }), { name: 'toon' })]),
        ],
      },
      {
        module: 'pbrEffects',
        what: /PBRShading "brass" \(for Shape "ball"\) declares physically based shading/,
        declare: () => [
          new Group([
            new PBRShading({ name: 'brass', metallic: 1, roughness: 0.3 }),
            new Shape(sphere({ radius: 0.4 }), { name: 'ball', material: { diffuse: [0.9, 0.7, 0.3] } }),
          ]),
        ],
      },
    ];
    const all = [
      shadowEffects,
      mirrorEffects,
      shadingEffects,
      pbrEffects,
      csgEffects,
      transparencyEffects,
      highlightEffects,
    ];
    const sceneWith = (nodes: SceneNode[]) =>
      new Scene([
        new AmbientLight({ intensity: 0.2 }),
        new DirectionalLight({ direction: [-1, -2, -1] }),
        new Shape(box(), { material: { diffuse: [0.9, 0.2, 0.2] } }),
        Transform.translate(0.3, 0.2, 0.8),
        ...nodes,
      ]);
    for (const { module, what, declare } of cases) {
      const scene = sceneWith(declare());
      const without = new CoreRenderer(device, { effects: all.filter((m) => m.name !== module) });
      const error = thrown(() => without.render(scene, camera));
      assert.ok(
        error instanceof MissingEffectModuleError,
        `${module}: a MissingEffectModuleError (got ${String(error)})`,
      );
      console.log(`refused: ${error.message}`);
      assert.match(error.message, what);
      assert.equal(error.module, module);
      const withIt = draw(new CoreRenderer(device, { effects: all.filter((m) => m.name === module) }), scene);
      const full = draw(new Renderer(device), scene);
      const differ = differingPixels(withIt, full, { alpha: true });
      const changed = differingPixels(full, draw(new CoreRenderer(device, { effects: all }), sceneWith([])), {
        alpha: true,
      });
      console.log(
        `${module} scene: CoreRenderer with ${module} vs Renderer: ${differ} pixels differ; the declared nodes change ${changed} pixels`,
      );
      assert.equal(differ, 0);
      assert.ok(changed > 50, `the ${module} scene differs from the scene without its nodes`);
    }
  });
});
