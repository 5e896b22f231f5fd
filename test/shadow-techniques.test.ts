/**
 * The shadow techniques as a user meets them, beside the mask comparisons of
 * shadows.test.ts: which technique a light gets and why, refusals that name the
 * shape or camera at fault and leave the renderer usable, shadow maps merged into
 * the main pass agreeing with separate light passes, dynamic textures reused while
 * nothing they depend on changed, and soft shadows that soften only inwards and
 * widen with the distance from caster to receiver.
 */
import assert from 'node:assert/strict';
import { after, describe, test } from 'node:test';
import { RenderTarget } from '../src/gl/framebuffer.js';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { OrthographicCamera, PerspectiveCamera, type Camera } from '../src/scene/camera.js';
import { box, plane, sphere } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import { AmbientLight, DirectionalLight, SpotLight, type PlacedLight } from '../src/scene/light.js';
import { Scene } from '../src/scene/scene.js';
import { ShadowCasting, Shadowed } from '../src/scene/shadow.js';
import type { ShadowSettings } from '../src/scene/shadow-settings.js';
import { Shape } from '../src/scene/shape.js';
import { Transform } from '../src/scene/transform.js';
import { Renderer } from '../src/renderer.js';
import { ShadowTechniqueError } from '../src/techniques/shadows/technique-choice.js';

const size = 160;
const device = createHeadlessDevice(size, size);
after(() => device.dispose());

const camera = new PerspectiveCamera({ fovY: 0.8, near: 0.1, far: 50, position: [4, 5, 7], target: [0, 0.5, 0] });

/** A floor that receives, a box and a ball that cast and receive; `floorCasts` makes the open floor a caster too. */
function shadowScene(light: PlacedLight, options: { floorCasts?: boolean; ballHeight?: number } = {}) {
  const ball = Transform.translate(1.5, options.ballHeight ?? 1.2, 1);
  const floor = new Group([
    Transform.rotate(-Math.PI / 2, [1, 0, 0]),
    new Shape(plane({ width: 10, height: 10 }), { name: 'floor' }),
  ]);
  const scene = new Scene([
    new AmbientLight({ intensity: 0.1 }),
    light,
    new Shadowed({ light }),
    ...(options.floorCasts ? [new ShadowCasting({ light }), floor] : [floor, new ShadowCasting({ light })]),
    new Group([
      Transform.translate(0, 0.5, 0),
      new Shape(box(), { name: 'box', material: { diffuse: [0.9, 0.3, 0.2] } }),
    ]),
    new Group([ball, new Shape(sphere({ radius: 0.5 }), { name: 'ball', material: { diffuse: [0.2, 0.5, 0.9] } })]),
  ]);
  return { scene, ball };
}

function sun(shadow: Partial<ShadowSettings> = {}): DirectionalLight {
  return new DirectionalLight({ name: 'sun', direction: [-0.5, -1, -0.3], shadow });
}

/** Linear RGB of a render into a half-float target (blendable without EXT_float_blend). */
function render(renderer: Renderer, scene: Scene, view: Camera = camera): Float32Array {
  const target = new RenderTarget(device, {
    width: size,
    height: size,
    color: ['rgba16f'],
    depth: { format: 'depth32f-stencil8' },
  });
  try {
    renderer.render(scene, view, { target });
    const { gl } = device;
    gl.bindFramebuffer(gl.FRAMEBUFFER, target.handle);
    const out = new Float32Array(size * size * 4);
    gl.readPixels(0, 0, size, size, gl.RGBA, gl.FLOAT, out);
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    return out;
  } finally {
    target.dispose();
  }
}

function largestDifference(a: Float32Array, b: Float32Array): number {
  let max = 0;
  for (let i = 0; i < a.length; i++) max = Math.max(max, Math.abs(a[i]! - b[i]!));
  return max;
}

describe('choosing a shadow technique', () => {
  test('auto takes exact shadow volumes for closed casters and says why; an open caster gets a shadow map', () => {
    const renderer = new Renderer(device);
    renderer.render(shadowScene(sun()).scene, camera);
    const closed = renderer.explain();
    console.log(
      closed
        .split('\n')
        .filter((l) => l.startsWith('shadow:') || l.startsWith('projection:'))
        .join('\n'),
    );
    assert.match(
      closed,
      /shadow: DirectionalLight "sun" by ShadowVolumeTechnique \(auto: exact shadow volumes, the 2 caster instances are closed \(\d+ triangles\)\)/,
    );
    assert.match(closed, /projection: no far plane/);
    renderer.render(shadowScene(sun(), { floorCasts: true }).scene, camera);
    assert.match(
      renderer.explain(),
      /by ShadowMapTechnique \(auto: shadow map because caster Shape "floor" is not a closed mesh \(4 open edges\)/,
    );
    renderer.dispose();
  });

  test('shadow volumes asked for an open caster or an orthographic camera are refused, naming it; the renderer still works after', () => {
    const renderer = new Renderer(device);
    const light = sun({ technique: 'shadow-volume' });
    const { scene } = shadowScene(light, { floorCasts: true });
    assert.throws(
      () => renderer.render(scene, camera),
      (e: unknown) =>
        e instanceof ShadowTechniqueError &&
        /DirectionalLight "sun" asks for shadow volumes, but caster Shape "floor" is not a closed mesh \(4 open edges\)/.test(
          e.message,
        ),
    );
    const ortho = new OrthographicCamera({
      position: [4, 5, 7],
      target: [0, 0.5, 0],
      left: -4,
      right: 4,
      bottom: -4,
      top: 4,
    });
    assert.throws(
      () => renderer.render(shadowScene(sun({ technique: 'shadow-volume' })).scene, ortho),
      /asks for shadow volumes, but OrthographicCamera[^,]* is orthographic/,
    );
    light.shadow = { technique: 'shadow-map' };
    const image = render(renderer, scene);
    assert.ok(
      image.some((v) => v > 0.1),
      'the same renderer draws the scene once the light asks for a shadow map',
    );
    assert.equal(device.gl.getError(), device.gl.NO_ERROR);
    renderer.dispose();
  });
});

describe('shadow maps merged into the main pass (§6.5)', () => {
  for (const technique of ['shadow-map', 'soft-shadow-map'] as const) {
    test(`${technique}: the merged main pass gives the image of a separate light pass, with fewer passes`, () => {
      const { scene } = shadowScene(sun({ technique }));
      const merged = new Renderer(device);
      const separate = new Renderer(device, { mergeShadowLookups: false });
      const a = render(merged, scene),
        b = render(separate, scene);
      const mergedPasses = merged.stats.passes,
        separatePasses = separate.stats.passes;
      const difference = largestDifference(a, b);
      console.log(
        `${technique}: largest linear difference ${difference.toExponential(2)}; passes ${mergedPasses} merged vs ${separatePasses} separate`,
      );
      assert.match(merged.explain(), /applying 1 merged shadow map\(s\) itself/);
      assert.match(separate.explain(), /shadow-light:DirectionalLight "sun"/);
      // The same lookup and lighting, once inside the shader and once added by blending: half-float rounding (2⁻¹¹ relative) only.
      assert.ok(difference < 2e-3, `merged and separate differ by ${difference}`);
      assert.equal(mergedPasses, separatePasses - 1);
      merged.dispose();
      separate.dispose();
    });
  }
});

describe('dynamic textures are reused while nothing they depend on changed (§6.5)', () => {
  test('a walkthrough re-renders no shadow map and builds no shadow volume; moving a caster does', () => {
    for (const technique of ['shadow-map', 'shadow-volume'] as const) {
      const renderer = new Renderer(device);
      const resources = (
        renderer as unknown as { resources: { shadowMaps: { renders: number }; shadowVolumes: { builds: number } } }
      ).resources;
      const { scene, ball } = shadowScene(sun({ technique }));
      const walk = new PerspectiveCamera({ fovY: 0.8, near: 0.1, far: 50, position: [4, 5, 7], target: [0, 0.5, 0] });
      renderer.render(scene, walk);
      const first = { maps: resources.shadowMaps.renders, volumes: resources.shadowVolumes.builds };
      for (let i = 1; i <= 10; i++) {
        walk.position = [4 * Math.cos(i * 0.3), 5, 7 * Math.sin(i * 0.3) + 1];
        walk.lookAt([0, 0.5, 0]);
        renderer.render(scene, walk);
      }
      const walked = {
        maps: resources.shadowMaps.renders - first.maps,
        volumes: resources.shadowVolumes.builds - first.volumes,
      };
      // Turned, so the light's direction in the ball's object space changes too.
      ball.matrix = Transform.compose({ translation: [1.4, 1.2, 1], rotation: [0, 0.38, 0, 0.92] }).matrix;
      renderer.render(scene, walk);
      const moved = {
        maps: resources.shadowMaps.renders - first.maps,
        volumes: resources.shadowVolumes.builds - first.volumes,
      };
      console.log(
        `${technique}: first frame ${JSON.stringify(first)}; 10 walkthrough frames added ${JSON.stringify(walked)}; after moving the ball ${JSON.stringify(moved)}`,
      );
      assert.deepEqual(walked, { maps: 0, volumes: 0 });
      if (technique === 'shadow-map') {
        assert.equal(first.maps, 1);
        assert.equal(moved.maps, 1);
        assert.match(renderer.explain(), /renders the depth of 2 caster instances/);
      } else {
        assert.equal(first.volumes, 2);
        // The ball's volume is rebuilt for the light's new place in its object space; the box's is kept.
        assert.equal(moved.volumes, 1);
      }
      renderer.dispose();
    }
  });

  test('explain() says when a map is reused', () => {
    const renderer = new Renderer(device);
    const { scene } = shadowScene(sun({ technique: 'shadow-map' }));
    renderer.render(scene, camera);
    renderer.render(scene, camera);
    assert.match(renderer.explain(), /reused: the light, its frustum and its casters are unchanged/);
    renderer.dispose();
  });
});

describe('soft shadows (§3.4.3)', () => {
  /** The floor's light under a spot light, as a fraction of what it gets without the ball's shadow (1 = lit). */
  function floorLight(technique: ShadowSettings['technique'], ballHeight: number, casts = true): Float32Array {
    const light = new SpotLight({
      name: 'spot',
      position: [0, 6, 1],
      direction: [1.5, -6, 0],
      angle: 0.6,
      intensity: 40,
      shadow: { technique, lightSize: 0.25 },
    });
    const scene = new Scene([
      light,
      new Shadowed({ light }),
      new Group([
        Transform.rotate(-Math.PI / 2, [1, 0, 0]),
        new Shape(plane({ width: 10, height: 10 }), { material: { diffuse: [1, 1, 1], specular: [0, 0, 0] } }),
      ]),
      ...(casts ? [new ShadowCasting({ light })] : []),
      new Group([
        Transform.translate(1.5, ballHeight, 1),
        new Shape(sphere({ radius: 0.6, widthSegments: 48, heightSegments: 24 })),
      ]),
    ]);
    // From above, beside the ball, so its shadow on the floor is in view.
    const top = new PerspectiveCamera({
      fovY: 0.6,
      near: 0.1,
      far: 50,
      position: [2.5, 9, 1.001],
      target: [2.5, 0, 1],
    });
    const renderer = new Renderer(device);
    const image = render(renderer, scene, top);
    renderer.dispose();
    const out = new Float32Array(size * size);
    if (!casts) {
      for (let p = 0; p < out.length; p++) out[p] = image[4 * p]!;
      return out;
    }
    const lit = floorLight(technique, ballHeight, false);
    // Only the floor where the spot reaches it is compared: the ball itself is lit alike in both.
    for (let p = 0; p < out.length; p++) out[p] = lit[p]! > 1e-3 ? image[4 * p]! / lit[p]! : 1;
    return out;
  }

  /** Pixels below 95 % and below 5 % of their unshadowed light: the whole shadow, and its core. */
  function measure(light: Float32Array): { shadow: number; core: number } {
    let shadow = 0,
      core = 0;
    for (const v of light) {
      if (v < 0.95) shadow++;
      if (v < 0.05) core++;
    }
    return { shadow, core };
  }

  test("lighter than the hard shadow only inside it, and the penumbra widens with the caster's height", () => {
    const hard = floorLight('shadow-map', 1.5),
      soft = floorLight('soft-shadow-map', 1.5);
    const softHigh = floorLight('soft-shadow-map', 3);
    let outside = 0,
      lighter = 0;
    for (let p = 0; p < hard.length; p++) {
      if (soft[p]! < hard[p]! - 0.02) outside++;
      if (soft[p]! > hard[p]! + 0.02) lighter++;
    }
    const h = measure(hard),
      s = measure(soft),
      sh = measure(softHigh);
    console.log(
      `soft spot shadow: hard ${JSON.stringify(h)}, soft at 1.5 ${JSON.stringify(s)}, soft at 3 ${JSON.stringify(sh)}; soft darker than hard at ${outside} px, lighter at ${lighter} px`,
    );
    assert.ok(h.core > 1000, `the hard shadow's core is only ${h.core} px; the scene proves nothing`);
    // Single-sample soft shadows soften inwards: never darker than the hard shadow (filtering aside).
    assert.ok(outside <= h.shadow * 0.02, `soft shadow darker than the hard one at ${outside} px`);
    assert.ok(
      lighter > h.shadow * 0.2,
      `soft shadow lighter than the hard one at only ${lighter} of ${h.shadow} shadow px: nothing was softened`,
    );
    // Farther from the receiver, the penumbra takes a larger share of the shadow.
    assert.ok(
      sh.core / sh.shadow < s.core / s.shadow,
      `core share ${sh.core}/${sh.shadow} at height 3 is not below ${s.core}/${s.shadow} at 1.5`,
    );
  });
});
