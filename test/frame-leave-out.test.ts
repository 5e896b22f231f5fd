/**
 * What an effect-free frame leaves out, asserted by counting GL calls (not by timing):
 * no framebuffer but the canvas, no stencil clear, no vertex stream its program does not
 * read, no program beyond the standard one. And the image is the one the sRGB frame
 * target gave.
 */
import assert from 'node:assert/strict';
import { after, describe, test } from 'node:test';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { box, plane, sphere } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import { Mirrored, PlanarMirror } from '../src/scene/mirror.js';
import { AmbientLight, DirectionalLight, PointLight, type PlacedLight } from '../src/scene/light.js';
import type { SceneNode } from '../src/scene/node.js';
import { Scene } from '../src/scene/scene.js';
import { ShadowCasting, Shadowed } from '../src/scene/shadow.js';
import { Shape } from '../src/scene/shape.js';
import { Silhouette } from '../src/scene/silhouette.js';
import { Bumpmap } from '../src/scene/surface-shading.js';
import { Texture } from '../src/scene/texture.js';
import { Transform } from '../src/scene/transform.js';
import { Renderer } from '../src/renderer.js';
import { compareImages } from './helpers/image-compare.js';

const size = 96;
const device = createHeadlessDevice(size, size);
after(() => device.dispose());
// A far/near ratio of 500, as the bench scenes have: the canvas's 24-bit depth serves it (1e3 and less).
const camera = new PerspectiveCamera({ position: [2.5, 2, 3.5], target: [0, 0.2, 0], fovY: 0.8, near: 0.1, far: 50 });
const { gl } = device;

/** The GL calls of one frame that the leave-out rules are about. */
interface FrameCalls {
  /** Framebuffers bound (null is the canvas). */
  framebuffers: (WebGLFramebuffer | null)[];
  /** Buffer bits of every clear. */
  clears: number[];
  /** Attribute locations enabled. */
  enabled: Set<number>;
  /** Programs linked. */
  linked: number;
  /** Sources of the shaders compiled. */
  shaderSources: string[];
}

/** Records the calls `frame` makes on the device's context. */
function recordCalls(frame: () => void): FrameCalls {
  const calls: FrameCalls = { framebuffers: [], clears: [], enabled: new Set(), linked: 0, shaderSources: [] };
  const context = gl as unknown as Record<string, unknown>;
  const wrap = <A extends unknown[]>(name: string, record: (...args: A) => void) => {
    const original = context[name] as (...args: A) => unknown;
    context[name] = (...args: A) => {
      record(...args);
      return original.apply(gl, args);
    };
    // headless-gl's context holds its methods as own, bound properties: put the original back.
    return () => {
      context[name] = original;
    };
  };
  const restores = [
    wrap('bindFramebuffer', (_target: number, fb: WebGLFramebuffer | null) => calls.framebuffers.push(fb)),
    wrap('clear', (mask: number) => calls.clears.push(mask)),
    wrap('enableVertexAttribArray', (location: number) => calls.enabled.add(location)),
    wrap('linkProgram', () => calls.linked++),
    wrap('shaderSource', (_shader: WebGLShader, source: string) => calls.shaderSources.push(source)),
  ];
  try {
    frame();
  } finally {
    for (const restore of restores) restore();
  }
  return calls;
}

/** A floor (its generator gives it tangents and uvs), a sphere and a box, three lights. */
function effectFree(extra: SceneNode[] = []): Scene {
  return new Scene(
    [
      new AmbientLight({ intensity: 0.2 }),
      new DirectionalLight({ direction: [-0.4, -1, -0.5], intensity: 0.8 }),
      new PointLight({ position: [-2, 2, 2], intensity: 6, color: [0.4, 0.6, 1] }),
      new Group([Transform.rotate(-Math.PI / 2, [1, 0, 0]), new Shape(plane({ width: 4, height: 4 }))]),
      new Group([
        Transform.translate(0, 0.5, 0),
        new Shape(sphere({ radius: 0.5 }), { material: { diffuse: [0.8, 0.3, 0.2], shininess: 40 } }),
      ]),
      new Group([
        Transform.translate(1, 0.25, 0.4),
        new Shape(box({ size: 0.5 }), { material: { diffuse: [0.2, 0.6, 0.9] } }),
      ]),
      ...extra,
    ],
    { background: [0.1, 0.1, 0.14, 1] },
  );
}

const stencilBit = () => gl.STENCIL_BUFFER_BIT;

describe('an effect-free frame leaves the machinery out', () => {
  test('it binds only the canvas, clears no stencil, enables the position and normal streams only and links one program', () => {
    const renderer = new Renderer(device);
    const scene = effectFree();
    const first = recordCalls(() => renderer.render(scene, camera));
    const second = recordCalls(() => renderer.render(scene, camera));
    console.log(
      `first frame: ${first.framebuffers.length} framebuffer binds (${first.framebuffers.filter((f) => f !== null).length} not the canvas), clears [${first.clears.map((c) => `0x${c.toString(16)}`).join(', ')}], attributes enabled [${[...first.enabled].join(', ')}], ${first.linked} program(s) linked; second frame: ${second.linked} linked, ${second.enabled.size} attributes enabled`,
    );
    console.log(renderer.explain());
    for (const calls of [first, second]) {
      assert.deepEqual(
        calls.framebuffers.filter((f) => f !== null),
        [],
        'no framebuffer but the canvas is bound',
      );
      assert.ok(calls.clears.length > 0, 'the frame is cleared');
      assert.ok(
        calls.clears.every((mask) => (mask & stencilBit()) === 0),
        'no clear touches the stencil: no pass uses it',
      );
    }
    assert.deepEqual(
      [...first.enabled].sort(),
      [0, 1],
      "only the position and normal streams the standard program reads are enabled, not the floor's uvs and tangents",
    );
    assert.equal(first.linked, 1, 'one program: the standard one, no copy program');
    assert.ok(first.shaderSources.length > 0, 'the standard program is compiled in the first frame');
    assert.ok(
      first.shaderSources.every((source) => !/#define FRAGMENT_DEPTH_/.test(source)),
      "no shader writes gl_FragDepth: the canvas's 24-bit depth is rasterised, keeping early depth rejection",
    );
    assert.ok(
      first.shaderSources.some((source) => /#define INVERSE_SQUARE_FALLOFF$/m.test(source)),
      'the point light has no range and decay 2: its 1/d² falloff is compiled in, without per-light branches',
    );
    if (!device.capabilities.clipControl) assert.match(renderer.explain(), /depth: conventional/);
    assert.equal(second.linked, 0, 'nothing is compiled in a steady frame');
    assert.equal(renderer.stats.programs, 1);
    assert.match(renderer.explain(), /frame: draws into the canvas directly/);
    renderer.dispose();
  });

  test('drawn into the canvas directly, it shows the image the sRGB frame target gave', () => {
    const scene = effectFree();
    const direct = new Renderer(device);
    direct.render(scene, camera);
    const image = device.readPixels();
    direct.dispose();
    // A technique of one's own (taking no part) keeps the frame in the sRGB target.
    const throughTarget = new Renderer(device, { techniques: [() => null] });
    throughTarget.render(scene, camera);
    assert.match(throughTarget.explain(), /frame: draws into an sRGB frame target .*techniques of your own/);
    const reference = device.readPixels();
    throughTarget.dispose();
    compareImages(
      { width: size, height: size, data: image },
      { width: size, height: size, data: reference },
      { name: 'direct-vs-frame-target', maxRmse: 1, maxMismatchFraction: 0.002 },
    );
  });

  test('a point light with a range or another decay keeps the falloff read from uniforms', () => {
    for (const light of [
      new PointLight({ position: [2, 2, 1], intensity: 4, range: 6 }),
      new PointLight({ position: [2, 2, 1], intensity: 4, decay: 1 }),
    ]) {
      const renderer = new Renderer(device);
      // A light lights what follows it: first in the scene, it reaches every shape.
      const scene = new Scene([light, ...effectFree().children], { background: [0.1, 0.1, 0.14, 1] });
      const calls = recordCalls(() => renderer.render(scene, camera));
      // Shapes the ranged light cannot reach are lit by the other lights alone, which may assume 1/d².
      const lit = calls.shaderSources.filter((source) => /#define NUM_POINT_LIGHTS 2$/m.test(source));
      assert.ok(lit.length > 0, 'a program for both point lights is compiled');
      assert.ok(
        lit.every((source) => !/#define INVERSE_SQUARE_FALLOFF$/m.test(source)),
        `range ${light.range}, decay ${light.decay}: no program shading this light assumes 1/d²`,
      );
      renderer.dispose();
    }
  });

  test('texture and stencil mirror frames draw into the canvas, with the image of the frame target; a stencil mirror before a clear background keeps the target', () => {
    const mirrorScene = (technique: 'texture' | 'stencil', background: [number, number, number, number]) => {
      const mirror = new PlanarMirror({ brightness: 0.8, technique });
      const [ambient, directional, point, ...objects] = effectFree().children;
      return new Scene(
        [
          ambient!,
          directional!,
          point!,
          new Mirrored({ mirror }),
          ...objects,
          new Group([
            Transform.translate(0, 0.8, -1.2),
            mirror,
            new Shape(plane({ width: 3, height: 1.6 }), { name: 'wall mirror' }),
          ]),
        ],
        { background },
      );
    };
    for (const technique of ['texture', 'stencil'] as const) {
      const direct = new Renderer(device);
      const scene = mirrorScene(technique, [0.1, 0.1, 0.14, 1]);
      // The second frame: the first makes the copy texture (its target binds a framebuffer once).
      direct.render(scene, camera);
      const calls = recordCalls(() => direct.render(scene, camera));
      const image = device.readPixels();
      console.log(technique, direct.explain().split('\n')[1]);
      assert.match(direct.explain(), /frame: draws into the canvas directly/);
      // The texture mirror's reflection has a target of its own; the stencil mirror's is drawn into the canvas and copied.
      assert.equal(
        calls.framebuffers.some((f) => f !== null),
        technique === 'texture',
        technique === 'texture'
          ? "the reflection's own texture is bound for its pass"
          : 'a stencil mirror frame binds no target',
      );
      direct.dispose();
      const throughTarget = new Renderer(device, { techniques: [() => null] });
      throughTarget.render(mirrorScene(technique, [0.1, 0.1, 0.14, 1]), camera);
      assert.match(throughTarget.explain(), /frame: draws into an sRGB frame target/);
      const reference = device.readPixels();
      throughTarget.dispose();
      compareImages(
        { width: size, height: size, data: image },
        { width: size, height: size, data: reference },
        { name: `${technique}-mirror-direct-vs-frame-target`, maxRmse: 1, maxMismatchFraction: 0.002 },
      );
    }
    const clear = new Renderer(device);
    clear.render(mirrorScene('stencil', [0.1, 0.1, 0.14, 0.5]), camera);
    assert.match(clear.explain(), /frame: draws into an sRGB frame target .*blend colour over colour/);
    clear.dispose();
  });

  test('a camera whose far/near ratio exceeds what 24-bit depth resolves keeps the float-depth frame target', () => {
    const renderer = new Renderer(device);
    renderer.render(effectFree(), new PerspectiveCamera({ position: [2.5, 2, 3.5], target: [0, 0.2, 0], near: 0.01 }));
    console.log(renderer.explain().split('\n')[1]);
    assert.match(renderer.explain(), /frame: draws into an sRGB frame target .*far\/near ratio 1e\+5/);
    renderer.dispose();
  });

  test('a frame whose passes use the stencil clears it, and a bump-mapped shape enables its tangents', () => {
    const texel = new Uint8Array([128, 128, 255, 255]);
    const normalMap = new Texture({ width: 1, height: 1, data: texel }, { colorSpace: 'linear', mipmaps: false });
    const renderer = new Renderer(device);
    const scene = effectFree([
      new Silhouette({ color: [1, 0.5, 0] }),
      new Group([
        Transform.translate(-1, 0.3, 0.5),
        new Bumpmap({ normalMap }),
        new Shape(sphere({ radius: 0.3 }), { name: 'bumped' }),
      ]),
    ]);
    const calls = recordCalls(() => renderer.render(scene, camera));
    console.log(
      `with a Silhouette and a Bumpmap: clears [${calls.clears.map((c) => `0x${c.toString(16)}`).join(', ')}], attributes enabled [${[...calls.enabled].join(', ')}]`,
    );
    assert.ok(
      calls.clears.some((mask) => (mask & stencilBit()) !== 0),
      'the Silhouette marks the stencil: it is cleared',
    );
    assert.ok(calls.enabled.has(2) && calls.enabled.has(3), 'the bumped sphere reads its uv and tangent streams');
    renderer.dispose();
  });

  test('a shadow-map frame whose lookups are merged into the main pass draws into the canvas, with the image of the frame target', () => {
    // Every shape receives the light's shadow; the closed ones (sphere, box) cast it, so shadow volumes could draw it too.
    const shadowed = (light: PlacedLight) =>
      effectFree().children.map((child) => {
        if (!(child instanceof Group)) return child;
        const closed = child.children.some((c) => c instanceof Shape && c.geometry.topology().closed);
        return new Group([
          ...(closed ? [new ShadowCasting({ light })] : []),
          new Shadowed({ light }),
          ...child.children,
        ]);
      });
    const sun = new DirectionalLight({ name: 'sun', direction: [-0.4, -1, -0.5], intensity: 0.8 });
    sun.shadow = { technique: 'shadow-map', mapSize: 256 };
    const scene = new Scene([sun, ...shadowed(sun)], { background: [0.1, 0.1, 0.14, 1] });
    const renderer = new Renderer(device);
    const calls = recordCalls(() => renderer.render(scene, camera));
    const image = device.readPixels();
    const mapTargets = new Set(calls.framebuffers.filter((f) => f !== null));
    console.log(
      `merged shadow map: ${calls.framebuffers.length} framebuffer binds, ${mapTargets.size} framebuffer(s) besides the canvas, ${calls.linked} program(s) linked`,
    );
    console.log(renderer.explain());
    assert.match(renderer.explain(), /frame: draws into the canvas directly/);
    assert.equal(mapTargets.size, 1, "one framebuffer besides the canvas: the light's shadow map, no frame target");
    assert.equal(calls.linked, 2, 'two programs: the shadow depth program and the standard one, no copy program');
    assert.equal(calls.framebuffers.at(-1), null, 'the frame ends on the canvas');
    renderer.dispose();
    // The same scene through the sRGB frame target: a technique of one's own keeps it.
    const throughTarget = new Renderer(device, { techniques: [() => null] });
    throughTarget.render(scene, camera);
    assert.match(throughTarget.explain(), /frame: draws into an sRGB frame target/);
    const reference = device.readPixels();
    throughTarget.dispose();
    compareImages(
      { width: size, height: size, data: image },
      { width: size, height: size, data: reference },
      { name: 'merged-shadow-direct-vs-frame-target', maxRmse: 1, maxMismatchFraction: 0.002 },
    );
    // Controls: a light pass of its own (lookups not merged) and shadow volumes blend in linear light.
    const unmerged = new Renderer(device, { mergeShadowLookups: false });
    unmerged.render(scene, camera);
    assert.match(unmerged.explain(), /frame: draws into an sRGB frame target .*light passes/);
    unmerged.dispose();
    const volumes = new Renderer(device);
    sun.shadow = { technique: 'shadow-volume' };
    volumes.render(scene, camera);
    assert.match(volumes.explain(), /frame: draws into an sRGB frame target .*light passes/);
    volumes.dispose();
  });
});
