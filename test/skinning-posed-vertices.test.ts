/**
 * Skinning once a frame: a deforming shape drawn more than once in its last frame (the
 * main pass and a shadow map here) is posed by transform feedback into posed vertex
 * buffers that every pass draws with the plain programs. Its frame must match the frame
 * that skinned in each program (the renderer's first frame of the shape), the image of
 * the same mesh posed on the CPU, and the ray-traced shadow of that pose; a new pose must
 * be posed anew. The bind pose is the control: a renderer that drew the stored vertices fails.
 */
import assert from 'node:assert/strict';
import { after, describe, test } from 'node:test';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { posedMesh } from '../src/scene/deformation.js';
import { plane } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import { DirectionalLight } from '../src/scene/light.js';
import type { Mesh } from '../src/scene/mesh.js';
import { Scene } from '../src/scene/scene.js';
import { ShadowCasting, Shadowed } from '../src/scene/shadow.js';
import { Shape } from '../src/scene/shape.js';
import { Transform } from '../src/scene/transform.js';
import { Renderer } from '../src/renderer.js';
import {
  buildShadowScene,
  compareShadowMasks,
  formatMaskComparison,
  glShadowMask,
  type LinearImage,
  referenceLight,
  referenceMasks,
  renderLinear,
  specRoles,
  type ShadowSceneSpec,
} from './helpers/shadow-masks.js';
import { armOverFloor, findShape } from './helpers/arm-over-floor.js';
import { barSkeleton, bendBar, skinnedBar } from './helpers/skinned-bar.js';
import { ReferenceRayTracer } from './reference/ray-tracer.js';

const device = createHeadlessDevice(64, 64);
after(() => device.dispose());

const size = 256;
const camera = new PerspectiveCamera({ fovY: 0.9, near: 0.5, far: 40, position: [3, 8, 7], target: [0, 0, 0] });

/** The floor and the arm `mesh` casting the sun's shadow onto it, seen by the test's camera. */
function spec(mesh: Mesh): ShadowSceneSpec {
  return armOverFloor('posed-arm', mesh, camera);
}

/** Pixels where two images differ by more than `tolerance` in a channel, and the largest difference. */
function difference(a: LinearImage, b: LinearImage, tolerance: number): { differ: number; worst: number } {
  let differ = 0,
    worst = 0;
  for (let p = 0; p < a.width * a.height; p++) {
    let d = 0;
    for (let c = 0; c < 3; c++) d = Math.max(d, Math.abs(a.data[4 * p + c]! - b.data[4 * p + c]!));
    if (d > tolerance) differ++;
    worst = Math.max(worst, d);
  }
  return { differ, worst };
}

const settings = { technique: 'shadow-map', mapSize: 2048 } as const;
/** Segments of a bar of 4112 vertices: meshes of fewer than 4096 keep deforming per draw. */
const FINE = 512;
const variant = { shadowed: true, casting: true } as const;

describe('skinning once a frame (posed vertex buffers)', () => {
  const cases = [
    { name: '4 influences', mesh: () => skinnedBar(4, false, FINE), weights: undefined },
    { name: '8 influences', mesh: () => skinnedBar(8, false, FINE), weights: undefined },
    { name: 'morph targets then 4 influences', mesh: () => skinnedBar(4, true, FINE), weights: [1, 0.5] },
  ];
  for (const c of cases) {
    test(`${c.name}: a skinned caster is posed once for the main pass and its shadow map, and its frame matches the frame skinned per draw, the CPU pose and the ray-traced shadow`, () => {
      const mesh = c.mesh();
      const { skeleton, joints } = barSkeleton();
      bendBar(joints, 0.2);
      const posed = posedMesh(mesh, skeleton, c.weights, 'arm');
      // The first frame in another pose: the second poses anew, and its shadow map is drawn again from the posed buffer.
      bendBar(joints, 0.35);
      const built = buildShadowScene(spec(mesh), settings, variant);
      const arm = findShape(built.scene, 'arm');
      arm.skeleton = skeleton;
      if (c.weights) arm.morphWeights = c.weights;
      const cpu = buildShadowScene(spec(posed), settings, variant);
      const bind = buildShadowScene(spec(mesh), settings, variant);
      const tracer = new ReferenceRayTracer(cpu.scene);
      const renderer = new Renderer(device);
      const reference = new Renderer(device);
      try {
        renderLinear(device, renderer, built.scene, camera, size, size);
        assert.match(renderer.explain(), /1 deforming shape instance deformed in each draw's program/);
        bendBar(joints, 0.2);
        const once = renderLinear(device, renderer, built.scene, camera, size, size);
        assert.match(renderer.explain(), /1 deforming shape instance posed once this frame by transform feedback/);
        assert.match(renderer.explain(), /renders the depth of 1 caster instance/);
        // A renderer's first frame of a shape deforms in each program.
        const perDraw = renderLinear(device, reference, built.scene, camera, size, size);
        assert.match(reference.explain(), /deformed in each draw's program/);
        const againstPerDraw = difference(once, perDraw, 1e-3);
        const cpuImage = renderLinear(device, reference, cpu.scene, camera, size, size);
        const againstCpu = difference(once, cpuImage, 0.02);
        const bindImage = renderLinear(device, reference, bind.scene, camera, size, size);
        const control = difference(bindImage, cpuImage, 0.02);
        console.log(
          `${c.name}: posed once vs skinned per draw: ${againstPerDraw.differ} pixels differ by more than 1e-3 (worst ${againstPerDraw.worst.toExponential(2)}); ` +
            `vs the CPU pose: ${againstCpu.differ} by more than 0.02 (worst ${againstCpu.worst.toFixed(3)}); bind pose vs CPU pose: ${control.differ}`,
        );
        assert.ok(
          control.differ > 2000,
          `the bind pose differs in only ${control.differ} pixels; the test cannot tell`,
        );
        assert.ok(againstPerDraw.differ <= 0.001 * size * size, `${againstPerDraw.differ} pixels differ from per draw`);
        assert.ok(againstCpu.differ <= 0.01 * control.differ, `${againstCpu.differ} pixels differ from the CPU pose`);
        const unshadowed = renderLinear(
          device,
          reference,
          buildShadowScene(spec(posed), settings, { shadowed: false, casting: true }).scene,
          camera,
          size,
          size,
        );
        const s = spec(posed);
        const image = tracer.render(camera, size, size);
        const light = referenceLight(cpu.lights.get('sun')!);
        const roles = specRoles(s, tracer, 'sun');
        const m = compareShadowMasks(
          `${c.name}, posed once [shadow-map]`,
          image,
          light,
          roles,
          referenceMasks(tracer, image, light, roles, false),
          glShadowMask(once, unshadowed, 0, { litMin: 1e-4, ratio: 0.5 }),
        );
        console.log(formatMaskComparison(m));
        assert.ok(m.referenceShadowed > 500, `the reference shadows only ${m.referenceShadowed} pixels`);
        assert.ok(m.fraction <= 0.02, `${(m.fraction * 100).toFixed(2)}% of receiver pixels differ`);
      } finally {
        renderer.dispose();
        reference.dispose();
        tracer.dispose();
      }
    });
  }

  test('an animated shape is posed anew each frame; a still one is drawn from its posed buffer, then per draw again', () => {
    const mesh = skinnedBar(4, false, FINE);
    const { skeleton, joints } = barSkeleton();
    const built = buildShadowScene(spec(mesh), settings, variant);
    findShape(built.scene, 'arm').skeleton = skeleton;
    const renderer = new Renderer(device);
    const reference = new Renderer(device);
    const notes: string[] = [];
    const frame = (angle: number | undefined) => {
      if (angle !== undefined) bendBar(joints, angle);
      const image = renderLinear(device, renderer, built.scene, camera, size, size);
      notes.push(renderer.explain().match(/note: 1 deforming shape instance (.*)/)?.[1] ?? 'none');
      return image;
    };
    try {
      frame(0.1);
      frame(0.15);
      const moved = frame(-0.25);
      const cpu = renderLinear(
        device,
        reference,
        buildShadowScene(spec(posedMesh(mesh, skeleton, undefined, 'arm')), settings, variant).scene,
        camera,
        size,
        size,
      );
      const still = frame(undefined);
      const stillAgain = frame(undefined);
      console.log(notes.map((n, i) => `frame ${i + 1}: ${n.slice(0, 90)}`).join('\n'));
      assert.match(notes[0]!, /^deformed in each draw's program/);
      assert.match(notes[1]!, /^posed once this frame by transform feedback \(1 posing draw, 4112 vertices\)/);
      assert.match(notes[2]!, /^posed once this frame by transform feedback \(1 posing draw, 4112 vertices\)/);
      // The still frame reuses its shadow map: one draw, so the next frame deforms per draw again.
      assert.match(
        notes[3]!,
        /^posed once this frame by transform feedback \(no posing draw: the pose did not change\)/,
      );
      assert.match(notes[4]!, /^deformed in each draw's program/);
      const d = difference(moved, cpu, 0.02);
      const s = difference(still, moved, 0);
      const t = difference(stillAgain, moved, 1e-3);
      console.log(
        `new pose posed once vs the CPU pose: ${d.differ} pixels differ by more than 0.02 (worst ${d.worst.toFixed(3)}); the next frame, pose unchanged: ${s.differ} differ; the one after, per draw: ${t.differ} differ by more than 1e-3`,
      );
      assert.ok(d.differ <= 0.002 * size * size, `${d.differ} pixels differ from the CPU pose`);
      assert.equal(s.differ, 0);
      assert.ok(t.differ <= 0.001 * size * size, `${t.differ} pixels differ between the paths`);
    } finally {
      renderer.dispose();
      reference.dispose();
    }
  });

  test("several skinned casters with skeletons of their own are posed together at the frame's first posed draw, each in its own pose", () => {
    const sun = new DirectionalLight({ direction: [0.8, -0.45, -0.4], shadow: { technique: 'shadow-map' } });
    const rigs = [-2.5, 0, 2.5].map((x, i) => ({
      x,
      angle: 0.12 * (i + 1),
      mesh: skinnedBar(i === 1 ? 8 : 4, false, FINE),
      ...barSkeleton(),
    }));
    const scene = new Scene([
      sun,
      new Group([
        new Shadowed({ light: sun }),
        Transform.rotate(-Math.PI / 2, [1, 0, 0]),
        new Shape(plane({ width: 12, height: 12 })),
      ]),
      ...rigs.map(
        (r) =>
          new Group([
            new ShadowCasting({ light: sun }),
            Transform.translate(r.x, 0.5, 0),
            new Shape(r.mesh, { skeleton: r.skeleton }),
          ]),
      ),
    ]);
    const renderer = new Renderer(device);
    const reference = new Renderer(device);
    try {
      for (const r of rigs) bendBar(r.joints, -r.angle);
      renderLinear(device, renderer, scene, camera, size, size);
      for (const r of rigs) bendBar(r.joints, r.angle);
      const once = renderLinear(device, renderer, scene, camera, size, size);
      assert.match(
        renderer.explain(),
        /3 deforming shape instances posed once this frame by transform feedback \(3 posing draws/,
      );
      const perDraw = renderLinear(device, reference, scene, camera, size, size);
      for (const r of rigs) bendBar(r.joints, 0);
      const straight = renderLinear(device, reference, scene, camera, size, size);
      const d = difference(once, perDraw, 1e-3);
      const control = difference(straight, perDraw, 0.02);
      console.log(
        `3 bars posed together vs skinned per draw: ${d.differ} pixels differ by more than 1e-3 (worst ${d.worst.toExponential(2)}); the straight bars differ in ${control.differ}`,
      );
      assert.ok(
        control.differ > 1000,
        `the straight bars differ in only ${control.differ} pixels; the test cannot tell`,
      );
      assert.ok(d.differ <= 0.001 * size * size, `${d.differ} pixels differ`);
    } finally {
      renderer.dispose();
      reference.dispose();
    }
  });

  test('a posed shape given another, larger mesh poses the new mesh at its draw, without a GL error', () => {
    const { skeleton, joints } = barSkeleton();
    const built = buildShadowScene(spec(skinnedBar(4, false, FINE)), settings, variant);
    const arm = findShape(built.scene, 'arm');
    arm.skeleton = skeleton;
    const renderer = new Renderer(device);
    const { gl } = device;
    try {
      for (const angle of [0.1, 0.15]) {
        bendBar(joints, angle);
        renderLinear(device, renderer, built.scene, camera, size, size);
      }
      assert.equal(gl.getError(), gl.NO_ERROR);
      // Both meshes are at version 0: only their identity tells them apart.
      arm.geometry = skinnedBar(4, false, 2 * FINE);
      bendBar(joints, -0.2);
      const swapped = renderLinear(device, renderer, built.scene, camera, size, size);
      const error = gl.getError();
      const note = renderer.explain().match(/\(\d+ posing draws?, \d+ vertices\)/)?.[0];
      console.log(`mesh swapped: GL error ${error}, explain ${note}, ${arm.geometry.vertexCount} vertices`);
      assert.equal(error, gl.NO_ERROR);
      assert.ok(note?.includes(`${arm.geometry.vertexCount} vertices`), `posed once, the new mesh's vertices: ${note}`);
      // Against the frame skinned per draw: a renderer's first frame of a shape deforms in each program.
      const fresh = new Renderer(device);
      try {
        const perDraw = renderLinear(device, fresh, built.scene, camera, size, size);
        const { differ, worst } = difference(swapped, perDraw, 1 / 255);
        console.log(`mesh swapped against per-draw skinning: ${differ} px differ, worst ${worst}`);
        assert.equal(differ, 0);
      } finally {
        fresh.dispose();
      }
    } finally {
      renderer.dispose();
    }
  });

  test('a skinned caster of fewer than 4096 vertices keeps deforming in each program, however often it is drawn', () => {
    const { skeleton, joints } = barSkeleton();
    const built = buildShadowScene(spec(skinnedBar(4)), settings, variant);
    findShape(built.scene, 'arm').skeleton = skeleton;
    const renderer = new Renderer(device);
    try {
      for (const angle of [0.1, 0.2, 0.3]) {
        bendBar(joints, angle);
        renderLinear(device, renderer, built.scene, camera, size, size);
        assert.match(renderer.explain(), /1 deforming shape instance deformed in each draw's program/);
        assert.match(renderer.explain(), /renders the depth of 1 caster instance/);
      }
    } finally {
      renderer.dispose();
    }
  });

  test('a skinned shape drawn once a frame keeps deforming in its program: no posed buffers', () => {
    const mesh = skinnedBar(4, false, FINE);
    const { skeleton, joints } = barSkeleton();
    bendBar(joints, 0.2);
    const built = buildShadowScene(spec(mesh), settings, { shadowed: false, casting: false });
    findShape(built.scene, 'arm').skeleton = skeleton;
    const renderer = new Renderer(device);
    try {
      const bytes = () => device.resources.byteSize();
      renderLinear(device, renderer, built.scene, camera, size, size);
      const before = bytes();
      renderLinear(device, renderer, built.scene, camera, size, size);
      assert.match(renderer.explain(), /1 deforming shape instance deformed in each draw's program/);
      assert.doesNotMatch(renderer.explain(), /posed once/);
      assert.equal(bytes(), before, 'the second frame made buffers');
    } finally {
      renderer.dispose();
    }
  });
});
