/**
 * GPU skinning and morph targets against the same mesh posed on the CPU
 * (`posedMesh`): id and view depth per pixel from the id pass, the lit image of the
 * standard program, the shadow map's shadow against the ray-traced shadow of the
 * posed mesh, and picking. Every comparison also measures the mesh in its bind pose
 * against the posed reference, so a renderer that ignored the deformation would fail.
 */
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { after, describe, test } from 'node:test';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { CSGPrimitive, CSGSubtraction } from '../src/scene/csg.js';
import { posedMesh } from '../src/scene/deformation.js';
import { box, plane } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import { DirectionalLight, PointLight } from '../src/scene/light.js';
import { Mesh } from '../src/scene/mesh.js';
import { Skeleton } from '../src/scene/skeleton.js';
import { Scene } from '../src/scene/scene.js';
import { ShadowCasting, Shadowed } from '../src/scene/shadow.js';
import { Shape } from '../src/scene/shape.js';
import { Transform } from '../src/scene/transform.js';
import { Renderer } from '../src/renderer.js';
import { composeStandardProgram, type StandardFeatures, standardFeatureKey } from '../src/shaders/standard-program.js';
import { deformFeaturesOf } from '../src/techniques/resources/deformation-cache.js';
import { renderIdBuffer, type IdBuffer } from '../src/techniques/picking/id-pass.js';
import { Picker } from '../src/techniques/picking/picking.js';
import {
  buildShadowScene,
  compareShadowMasks,
  formatMaskComparison,
  glShadowMask,
  referenceLight,
  referenceMasks,
  renderLinear,
  shadowOutputDir,
  specRoles,
  writeMaskImages,
  type ShadowSceneSpec,
} from './helpers/shadow-masks.js';
import { armOverFloor, findShape } from './helpers/arm-over-floor.js';
import { barSkeleton, bendBar, skinnedBar } from './helpers/skinned-bar.js';
import { ReferenceRayTracer } from './reference/ray-tracer.js';

const device = createHeadlessDevice(64, 64);
after(() => device.dispose());

const size = 256;
const camera = new PerspectiveCamera({
  fovY: 0.9,
  near: 0.5,
  far: 40,
  position: [1.2, 2.4, 6.5],
  target: [-0.8, 2, 0],
});

/** How two id buffers differ: pixels whose instance differs, and the largest view-depth difference where both see the shape. */
function compareIds(a: IdBuffer, b: IdBuffer): { idMismatch: number; covered: number; depthError: number } {
  let idMismatch = 0,
    covered = 0,
    depthError = 0;
  for (let p = 0; p < a.ids.length; p++) {
    if (a.ids[p]! >= 0 || b.ids[p]! >= 0) covered++;
    if (a.ids[p] !== b.ids[p]) idMismatch++;
    else if (a.ids[p]! >= 0) depthError = Math.max(depthError, Math.abs(a.viewDepth[p]! - b.viewDepth[p]!));
  }
  return { idMismatch, covered, depthError };
}

function idBufferOf(shape: Shape): IdBuffer {
  return renderIdBuffer(device, new Scene([shape]), camera, { width: size, height: size });
}

/** Id pass of `deformed` against the CPU-posed `reference`, with the bind pose as the control. */
function expectSameIds(name: string, deformed: Shape, reference: Mesh): void {
  const gpu = idBufferOf(deformed);
  const cpu = idBufferOf(new Shape(reference));
  const bind = idBufferOf(new Shape(deformed.geometry));
  const c = compareIds(gpu, cpu);
  const control = compareIds(bind, cpu);
  console.log(
    `${name}: ${c.idMismatch} of ${c.covered} covered pixels differ in id (${((100 * c.idMismatch) / c.covered).toFixed(3)}%), ` +
      `worst view depth difference ${c.depthError.toExponential(2)}; bind pose vs posed: ${control.idMismatch} pixels differ`,
  );
  assert.ok(c.covered > 3000, `${name}: the shape covers only ${c.covered} pixels`);
  assert.ok(
    control.idMismatch > 0.1 * c.covered,
    `${name}: the pose hardly differs from the bind pose; the test cannot tell`,
  );
  // Rasterisation of the same triangles from float32 positions computed two ways: edge pixels may flip.
  assert.ok(c.idMismatch <= 0.005 * c.covered, `${name}: ${c.idMismatch} pixels differ in id`);
  assert.ok(c.depthError < 1e-3, `${name}: view depth differs by ${c.depthError}`);
}

describe('skinning', () => {
  for (const influences of [4, 8] as const) {
    test(`a mesh skinned with ${influences} influences renders the ids and depths of the same mesh posed on the CPU`, () => {
      const mesh = skinnedBar(influences);
      const { skeleton, joints } = barSkeleton();
      bendBar(joints, 0.22);
      const shape = new Shape(mesh, { skeleton });
      expectSameIds(`skin ${influences}`, shape, posedMesh(mesh, skeleton, undefined));
    });
  }

  test('an 8-influence skin whose second four weights are all 0 is drawn with 4 and renders as the 4-influence mesh', () => {
    const four = skinnedBar(4);
    const spread = (values: ArrayLike<number>) =>
      Array.from({ length: 2 * values.length }, (_, i) => (i % 8 < 4 ? values[(i >> 3) * 4 + (i % 8)]! : 0));
    const eight = new Mesh({
      positions: four.positions,
      normals: four.normals,
      indices: four.indices,
      skin: { joints: spread(four.skin!.joints), weights: spread(four.skin!.weights) },
    });
    assert.equal(eight.skin!.influences, 8);
    const { skeleton, joints } = barSkeleton();
    bendBar(joints, 0.22);
    assert.equal(deformFeaturesOf(new Shape(eight, { skeleton }))!.skinInfluences, 4);
    assert.equal(deformFeaturesOf(new Shape(skinnedBar(8), { skeleton }))!.skinInfluences, 8);
    const c = compareIds(idBufferOf(new Shape(eight, { skeleton })), idBufferOf(new Shape(four, { skeleton })));
    console.log(
      `8 influences of which 4 weigh: ${c.idMismatch} of ${c.covered} pixels differ from the 4-influence mesh, depth ${c.depthError}`,
    );
    assert.ok(c.covered > 3000, `the shape covers only ${c.covered} pixels`);
    assert.equal(c.idMismatch, 0);
    assert.equal(c.depthError, 0);
    expectSameIds('8 influences, 4 weighing', new Shape(eight, { skeleton }), posedMesh(eight, skeleton, undefined));
  });

  test('morph targets at weights 0, 0.5 and 1 render the ids and depths of the CPU-blended mesh', () => {
    const mesh = skinnedBar(4, true);
    for (const w of [0, 0.5, 1]) {
      const weights = [w, w];
      const shape = new Shape(mesh, { morphWeights: weights });
      const gpu = idBufferOf(shape);
      const cpu = idBufferOf(new Shape(posedMesh(mesh, undefined, weights)));
      const c = compareIds(gpu, cpu);
      const control = compareIds(idBufferOf(new Shape(posedMesh(mesh, undefined, [1 - w, 1 - w]))), cpu);
      console.log(
        `morph weights ${w}: ${c.idMismatch} of ${c.covered} pixels differ in id, worst view depth difference ${c.depthError.toExponential(2)}; weights ${1 - w} instead: ${control.idMismatch} differ`,
      );
      assert.ok(c.idMismatch <= 0.005 * c.covered, `weights ${w}: ${c.idMismatch} pixels differ`);
      assert.ok(c.depthError < 1e-3, `weights ${w}: view depth differs by ${c.depthError}`);
      if (w !== 0.5) assert.ok(control.idMismatch > 0.02 * c.covered, 'the targets hardly move the mesh');
    }
  });

  test('morph targets then skin, as glTF orders them, match the CPU pose', () => {
    const mesh = skinnedBar(4, true);
    const { skeleton, joints } = barSkeleton();
    bendBar(joints, -0.18);
    const shape = new Shape(mesh, { skeleton, morphWeights: [1, 0.5] });
    expectSameIds('morph + skin', shape, posedMesh(mesh, skeleton, [1, 0.5]));
  });

  test('the lit image of a skinned mesh posed far from its bind pose matches the CPU-posed mesh (it is not culled by its bind-pose bounds)', () => {
    const mesh = skinnedBar(8);
    const { skeleton, joints } = barSkeleton();
    // The root moves the bar 30 units away: the bind-pose box is outside the view.
    bendBar(joints, 0.22, [30, 0, 0]);
    const view = new PerspectiveCamera({
      fovY: 0.9,
      near: 0.5,
      far: 40,
      position: [31.2, 2.4, 6.5],
      target: [29.2, 2, 0],
    });
    const light = new DirectionalLight({ direction: [-0.4, -0.5, -0.8] });
    const material = { diffuse: [0.8, 0.7, 0.6] as const };
    const renderer = new Renderer(device);
    try {
      const gpu = renderLinear(
        device,
        renderer,
        new Scene([light, new Shape(mesh, { skeleton, material })]),
        view,
        size,
        size,
      );
      const reference = posedMesh(mesh, skeleton, undefined);
      const cpu = renderLinear(
        device,
        renderer,
        new Scene([light, new Shape(reference, { material })]),
        view,
        size,
        size,
      );
      let differ = 0,
        lit = 0,
        worst = 0;
      for (let p = 0; p < size * size; p++) {
        const d = Math.max(...[0, 1, 2].map((c) => Math.abs(gpu.data[4 * p + c]! - cpu.data[4 * p + c]!)));
        if (cpu.data[4 * p]! > 0.01) lit++;
        if (d > 0.02) differ++;
        worst = Math.max(worst, d);
      }
      console.log(
        `lit image, 8 influences, 30 units from the bind pose: ${differ} of ${lit} lit pixels differ by more than 0.02 (worst ${worst.toFixed(3)})`,
      );
      assert.ok(lit > 3000, `only ${lit} pixels lit: the skinned shape was not drawn where its pose is`);
      assert.ok(differ <= 0.01 * lit, `${differ} pixels differ`);
    } finally {
      renderer.dispose();
    }
  });

  test("a skinned caster's shadow map shadow matches the ray-traced shadow of the CPU-posed mesh", () => {
    const mesh = skinnedBar(4);
    const { skeleton, joints } = barSkeleton();
    bendBar(joints, 0.2);
    const posed = posedMesh(mesh, skeleton, undefined, 'arm');
    const spec = armOverFloor(
      'skinned-arm',
      posed,
      new PerspectiveCamera({ fovY: 0.9, near: 0.5, far: 40, position: [3, 8, 7], target: [0, 0, 0] }),
    );
    const tracer = new ReferenceRayTracer(buildShadowScene(spec, {}, { shadowed: true, casting: true }).scene);
    const renderer = new Renderer(device);
    try {
      const image = tracer.render(spec.camera, size, size);
      // The GL scenes draw the skinned mesh where the reference has its CPU pose.
      const skinned = (variant: { shadowed: boolean; casting: boolean }) => {
        const built = buildShadowScene(spec, { technique: 'shadow-map', mapSize: 2048 }, variant);
        const arm = findShape(built.scene, 'arm');
        arm.geometry = mesh;
        arm.skeleton = skeleton;
        return built;
      };
      const declared = skinned({ shadowed: true, casting: true });
      const shadowed = renderLinear(device, renderer, declared.scene, spec.camera, size, size);
      assert.match(renderer.explain(), /ShadowMapTechnique/);
      const unshadowed = renderLinear(
        device,
        renderer,
        skinned({ shadowed: false, casting: true }).scene,
        spec.camera,
        size,
        size,
      );
      const light = referenceLight(declared.lights.get('sun')!);
      const roles = specRoles(spec, tracer, 'sun');
      const c = compareShadowMasks(
        'skinned arm [shadow-map]',
        image,
        light,
        roles,
        referenceMasks(tracer, image, light, roles, false),
        glShadowMask(shadowed, unshadowed, 0, { litMin: 1e-4, ratio: 0.5 }),
      );
      console.log(formatMaskComparison(c));
      writeMaskImages(join(shadowOutputDir, 'skinned-arm-shadow-map'), c);
      assert.ok(c.referenceShadowed > 500, `the reference shadows only ${c.referenceShadowed} pixels`);
      assert.ok(c.fraction <= 0.02, `${(c.fraction * 100).toFixed(2)}% of receiver pixels differ`);
      // The bind pose's shadow is elsewhere: a map of the unposed mesh would fail.
      const bind = buildShadowScene(
        spec,
        { technique: 'shadow-map', mapSize: 2048 },
        { shadowed: true, casting: true },
      );
      findShape(bind.scene, 'arm').geometry = mesh;
      const bindShadowed = renderLinear(device, renderer, bind.scene, spec.camera, size, size);
      const control = compareShadowMasks(
        'bind pose [shadow-map]',
        image,
        light,
        roles,
        referenceMasks(tracer, image, light, roles, false),
        glShadowMask(bindShadowed, unshadowed, 0, { litMin: 1e-4, ratio: 0.5 }),
      );
      const wrong = control.falseShadow + control.missedShadow;
      console.log(
        `control, the bind pose's shadow: ${wrong} pixels differ (the posed shadow has ${c.referenceShadowed})`,
      );
      assert.ok(wrong > 0.5 * c.referenceShadowed, 'the bind pose casts nearly the same shadow; the test cannot tell');
    } finally {
      renderer.dispose();
      tracer.dispose();
    }
  });

  test("a skinned caster's cube-map shadow (point light) matches the CPU-posed caster's", () => {
    const mesh = skinnedBar(8);
    const { skeleton, joints } = barSkeleton();
    bendBar(joints, 0.22);
    const reference = posedMesh(mesh, skeleton, undefined);
    const view = new PerspectiveCamera({ fovY: 1.1, near: 0.5, far: 60, position: [3, 9, 9], target: [0, 0, 0] });
    const render = (arm: Shape) => {
      const lamp = new PointLight({ position: [2.5, 6, 1.5], intensity: 40, shadow: { technique: 'shadow-map' } });
      const scene = new Scene([
        lamp,
        new Group([new ShadowCasting({ light: lamp }), Transform.translate(0, 0.5, 0), arm]),
        new Group([
          new Shadowed({ light: lamp }),
          Transform.rotate(-Math.PI / 2, [1, 0, 0]),
          new Shape(plane({ width: 14, height: 14 })),
        ]),
      ]);
      const renderer = new Renderer(device);
      try {
        const image = renderLinear(device, renderer, scene, view, size, size);
        assert.match(renderer.explain(), /ShadowMapTechnique/);
        return image.data;
      } finally {
        renderer.dispose();
      }
    };
    const gpu = render(new Shape(mesh, { skeleton }));
    const cpu = render(new Shape(reference));
    const bind = render(new Shape(mesh));
    const differing = (a: Float32Array, b: Float32Array) => {
      let n = 0;
      for (let p = 0; p < a.length; p += 4) if (Math.abs(a[p]! - b[p]!) > 0.02 * Math.max(b[p]!, 0.05)) n++;
      return n;
    };
    const wrong = differing(gpu, cpu);
    const control = differing(bind, cpu);
    console.log(
      `cube-map shadow of a skinned caster: ${wrong} of ${size * size} pixels differ from the CPU pose; the bind pose differs in ${control}`,
    );
    assert.ok(control > 0.01 * size * size, 'the bind pose looks like the posed caster');
    assert.ok(wrong <= 0.002 * size * size, `${wrong} pixels differ`);
  });

  test('moving a joint changes the shape, re-renders its shadow map, and keeps its bounds around the pose', () => {
    const mesh = skinnedBar(4);
    const { skeleton, joints } = barSkeleton();
    const sun = new DirectionalLight({ direction: [0.3, -1, -0.35], shadow: { technique: 'shadow-map' } });
    const arm = new Shape(mesh, { skeleton });
    const scene = new Scene([
      sun,
      new Group([new ShadowCasting({ light: sun }), arm]),
      new Group([new Shadowed({ light: sun }), new Shape(box({ size: 20 }).computeNormals())]),
    ]);
    const renderer = new Renderer(device);
    try {
      renderer.render(scene, camera);
      renderer.render(scene, camera);
      assert.equal(renderer.stats.dynamicTextureRenders, 0, 'an unchanged scene re-rendered its shadow map');
      const before = arm.deepVersion();
      bendBar(joints, 0.3);
      assert.notEqual(arm.deepVersion(), before, 'the shape did not notice its joint moved');
      renderer.render(scene, camera);
      assert.equal(renderer.stats.dynamicTextureRenders, 1, 'the shadow map was not re-rendered after a joint moved');
      const posed = posedMesh(mesh, skeleton, undefined).positions;
      const { min, max } = arm.bounds;
      for (let i = 0; i < posed.length; i++)
        assert.ok(
          posed[i]! >= min[i % 3]! && posed[i]! <= max[i % 3]!,
          `posed vertex ${Math.floor(i / 3)} is outside the bounds`,
        );
    } finally {
      renderer.dispose();
    }
  });

  test('picking hits the posed mesh', () => {
    const mesh = skinnedBar(4);
    const { skeleton, joints } = barSkeleton();
    bendBar(joints, 0.25);
    const reference = posedMesh(mesh, skeleton, undefined);
    const skinnedScene = new Scene([new Shape(mesh, { skeleton })]);
    const cpuScene = new Scene([new Shape(reference)]);
    const picker = new Picker();
    let hits = 0,
      worst = 0;
    for (let x = 4; x < size; x += 8) {
      for (let y = 4; y < size; y += 8) {
        const query = { screen: [x, y] as const, camera, width: size, height: size };
        const a = picker.pick(skinnedScene, query);
        const b = picker.pick(cpuScene, query);
        assert.equal(a === null, b === null, `pixel (${x}, ${y}): hit on one and not the other`);
        if (a && b) {
          hits++;
          worst = Math.max(worst, Math.abs(a.distance - b.distance));
        }
      }
    }
    console.log(`picking: ${hits} hits of 1024 rays, worst distance difference ${worst.toExponential(2)}`);
    assert.ok(hits > 50, `only ${hits} rays hit the shape`);
    assert.ok(worst < 1e-4);
  });

  for (const { kind, morph } of [
    { kind: 'directional', morph: false },
    { kind: 'point', morph: true },
  ] as const) {
    const what = morph ? 'skinned and morphed' : 'skinned';
    test(`a ${what} caster's shadow volume (${kind} light) matches the ray-traced shadow of the CPU-posed mesh, and follows a new pose`, () => {
      const mesh = skinnedBar(4, morph);
      const weights = morph ? [0.7, 0.4] : undefined;
      const { skeleton, joints } = barSkeleton();
      const spec = (posed: Mesh): ShadowSceneSpec => ({
        name: `skinned-arm-volume-${kind}`,
        lights: [
          {
            key: 'lamp',
            channel: 0,
            make: (shadow) =>
              kind === 'directional'
                ? new DirectionalLight({ name: 'lamp', direction: [0.8, -0.45, -0.4], color: [1, 0, 0], shadow })
                : new PointLight({ name: 'lamp', position: [-5, 6, 3], intensity: 60, color: [1, 0, 0], shadow }),
          },
        ],
        shapes: [
          {
            name: 'floor',
            mesh: plane({ width: 12, height: 12 }),
            place: [Transform.rotate(-Math.PI / 2, [1, 0, 0])],
            receives: ['lamp'],
          },
          { name: 'arm', mesh: posed, place: [Transform.translate(0, 0.5, 0)], casts: ['lamp'] },
        ],
        camera: new PerspectiveCamera({ fovY: 0.9, near: 0.5, far: 40, position: [3, 8, 7], target: [0, 0, 0] }),
      });
      const renderer = new Renderer(device);
      // The GL scene draws the deforming mesh where the reference has its CPU pose; one scene for both poses.
      const build = (variant: { shadowed: boolean; casting: boolean }, deforming = true) => {
        const built = buildShadowScene(spec(mesh), { technique: 'shadow-volume' }, variant);
        const arm = findShape(built.scene, 'arm');
        if (deforming) {
          arm.skeleton = skeleton;
          if (weights) arm.morphWeights = weights;
        }
        return built;
      };
      const declared = build({ shadowed: true, casting: true });
      const unshadowedScene = build({ shadowed: false, casting: true }).scene;
      try {
        for (const [pose, angle] of [
          ['first pose', 0.2],
          ['second pose', -0.25],
        ] as const) {
          bendBar(joints, angle);
          const reference = buildShadowScene(
            spec(posedMesh(mesh, skeleton, weights, 'arm')),
            {},
            { shadowed: true, casting: true },
          );
          const tracer = new ReferenceRayTracer(reference.scene);
          try {
            const { camera: view } = spec(mesh);
            const image = tracer.render(view, size, size);
            const shadowed = renderLinear(device, renderer, declared.scene, view, size, size);
            assert.match(renderer.explain(), /ShadowVolumeTechnique/);
            const unshadowed = renderLinear(device, renderer, unshadowedScene, view, size, size);
            const light = referenceLight(declared.lights.get('lamp')!);
            const roles = specRoles(spec(mesh), tracer, 'lamp');
            const masks = referenceMasks(tracer, image, light, roles, false);
            const c = compareShadowMasks(
              `${what} arm, ${pose} [shadow-volume, ${kind}]`,
              image,
              light,
              roles,
              masks,
              glShadowMask(shadowed, unshadowed, 0, { litMin: 1e-4, ratio: 0.5 }),
            );
            console.log(formatMaskComparison(c));
            writeMaskImages(join(shadowOutputDir, `skinned-arm-volume-${kind}-${angle}`), c);
            assert.ok(c.referenceShadowed > 500, `the reference shadows only ${c.referenceShadowed} pixels`);
            // Volumes are exact: only pixels along the shadow's edge may flip (float32 positions posed two ways).
            assert.ok(c.fraction <= 0.005, `${(c.fraction * 100).toFixed(2)}% of receiver pixels differ`);
            // Control: the volume of the bind pose casts its shadow elsewhere.
            const bind = renderLinear(
              device,
              renderer,
              build({ shadowed: true, casting: true }, false).scene,
              view,
              size,
              size,
            );
            const control = compareShadowMasks(
              `bind pose [shadow-volume, ${kind}]`,
              image,
              light,
              roles,
              masks,
              glShadowMask(bind, unshadowed, 0, { litMin: 1e-4, ratio: 0.5 }),
            );
            const wrong = control.falseShadow + control.missedShadow;
            console.log(
              `control, the bind pose's volume: ${wrong} pixels differ (the posed shadow has ${c.referenceShadowed})`,
            );
            assert.ok(
              wrong > 0.3 * c.referenceShadowed,
              'the bind pose casts nearly the same shadow; the test cannot tell',
            );
          } finally {
            tracer.dispose();
          }
        }
      } finally {
        renderer.dispose();
      }
    });
  }

  test('auto chooses a shadow map for a deforming caster and says why', () => {
    const mesh = skinnedBar(4);
    const { skeleton } = barSkeleton();
    const sun = new DirectionalLight({ name: 'sun', direction: [0.3, -1, -0.35], shadow: { technique: 'auto' } });
    const scene = new Scene([
      sun,
      new Group([new ShadowCasting({ light: sun }), new Shape(mesh, { name: 'arm', skeleton })]),
      new Group([new Shadowed({ light: sun }), new Shape(box({ size: 20 }).computeNormals())]),
    ]);
    const renderer = new Renderer(device);
    try {
      renderer.render(scene, camera);
      assert.match(
        renderer.explain(),
        /shadow map because caster Shape "arm" deforms \(skinned\) on the GPU, and its volume would be rebuilt from a pose computed on the CPU/,
      );
    } finally {
      renderer.dispose();
    }
  });
});

test('a deforming CSG primitive is refused, naming the shape and the solid', () => {
  const { skeleton } = barSkeleton();
  const solid = new CSGSubtraction(
    new CSGPrimitive([new Shape(skinnedBar(4), { name: 'arm', skeleton })]),
    new CSGPrimitive([new Shape(box({ size: 0.5 }), { name: 'hole' })]),
    { name: 'carved' },
  );
  const renderer = new Renderer(device);
  try {
    assert.throws(
      () => renderer.render(new Scene([solid]), camera),
      /Shape "arm" deforms \(skinned\) and is a primitive of the CSG solid/,
    );
  } finally {
    renderer.dispose();
  }
});

test('bad skins, skeletons and weights are refused naming the mesh, shape or skeleton', () => {
  const positions = [0, 0, 0, 1, 0, 0, 0, 1, 0];
  assert.throws(
    () => new Mesh({ name: 'tri', positions, skin: { joints: [0, 0, 0], weights: [1, 1, 1] } }),
    /mesh "tri": skin joints has 3 values; expected 4 or 8 per vertex/,
  );
  assert.throws(
    () => new Mesh({ name: 'tri', positions, skin: { joints: new Array(12).fill(0), weights: new Array(12).fill(0) } }),
    /mesh "tri": vertex 0 has skin weights summing to 0/,
  );
  assert.throws(
    () => new Mesh({ name: 'tri', positions, morphTargets: [{ positions: [0, 0, 0] }] }),
    /mesh "tri": morph target 0 positions has 3 values; expected 3 per vertex \(9\)/,
  );
  const skinned = new Mesh({
    name: 'tri',
    positions,
    skin: { joints: [0, 0, 0, 0, 2, 0, 0, 0, 0, 0, 0, 0], weights: [1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0] },
    morphTargets: [{ positions: new Array(9).fill(0.1) }],
  });
  const two = new Skeleton({ name: 'short', joints: [new Transform(), new Transform()] });
  assert.throws(
    () => new Shape(skinned, { name: 'tri', skeleton: two }),
    /Shape "tri".skeleton: Skeleton "short" has 2 joints, but mesh "tri" uses joint 2/,
  );
  const shape = new Shape(skinned, { name: 'tri' });
  assert.throws(() => {
    shape.morphWeights = [1, 2];
  }, /Shape "tri": morphWeights has 2 values; the mesh has 1 morph targets/);
  assert.throws(
    () => new Skeleton({ name: 'loop', joints: [new Transform(), new Transform()], parents: [1, 0] }),
    /Skeleton "loop".parents: joint 0 is its own ancestor/,
  );
  assert.throws(() => new Shape(box(), { skeleton: two }), /has no skin/);
  const projective = [1, 0, 0, 0.5, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1];
  assert.throws(
    () => new Skeleton({ name: 'tilt', joints: [new Transform()], inverseBindMatrices: projective }),
    /Skeleton "tilt".inverseBindMatrices\[0\]: is not affine: row 3 is 0.5 0 0 1, expected 0 0 0 1/,
  );
});

test('a joint given a projective matrix is refused when drawn, naming the skeleton and the joint', () => {
  const joint = new Transform();
  joint.matrix = [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0.25, 0, 0, 0, 1];
  const skeleton = new Skeleton({ name: 'tilt', joints: [joint] });
  const mesh = new Mesh({
    positions: [0, 0, 0, 1, 0, 0, 0, 1, 0],
    skin: { joints: new Array(12).fill(0), weights: [1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0] },
  });
  const renderer = new Renderer(device);
  try {
    const camera = new PerspectiveCamera({ fovY: 0.8, near: 0.1, far: 10, position: [0, 0, 3], target: [0, 0, 0] });
    assert.throws(
      () => renderer.render(new Scene([new Shape(mesh, { skeleton })]), camera),
      /Skeleton "tilt": joint 0's skinning matrix is not affine \(row 3 is 0 0 0.25 1, expected 0 0 0 1\)/,
    );
  } finally {
    renderer.dispose();
  }
});

test('programs of shapes that do not deform hold no deformation code; those of deforming ones are keyed by it', () => {
  const features: StandardFeatures = {
    directionalLights: 1,
    pointLights: 0,
    spotLights: 0,
    diffuseMap: false,
    doubleSided: false,
    output: 'srgb',
    fragmentDepth: 'none',
    opaque: true,
    normals: true,
    lighting: 'blinn-phong',
    shadowMap: 'none',
    shadowTapsPerSide: 1,
    reflection: 'none',
    normalMap: false,
    clipFromObject: false,
    shadowedLights: [],
  };
  const plain = composeStandardProgram(features);
  assert.doesNotMatch(plain.vertex, /uJointMatrices|uMorphDeltas|aJoints0|gl_VertexID/);
  const skinned = {
    ...features,
    deform: deformFeaturesOf(new Shape(skinnedBar(8), { skeleton: barSkeleton().skeleton }))!,
  };
  const morphed = { ...features, deform: deformFeaturesOf(new Shape(skinnedBar(4, true)))! };
  assert.match(composeStandardProgram(skinned).vertex, /uJointMatrices/);
  assert.match(composeStandardProgram(morphed).vertex, /uMorphDeltas/);
  assert.equal(deformFeaturesOf(new Shape(box())), undefined);
  assert.doesNotMatch(standardFeatureKey(features), /skin|morph/);
  assert.ok(standardFeatureKey(skinned).endsWith(':skin8'), standardFeatureKey(skinned));
  assert.ok(standardFeatureKey(morphed).endsWith(':morph2'), standardFeatureKey(morphed));
});
