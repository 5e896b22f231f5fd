/**
 * View-frustum culling per pass (§4.2, §6.5; docs/culling.md). Culling must change
 * nothing but the work: each scene is rendered with culling on (the bounding volume
 * hierarchy) and with `culling: false`, and the images must be identical (0 pixels
 * differ, printed) while the passes did cull (counted). The culled counts are checked
 * against an independent CPU test of every instance's box corners in clip space, the
 * hierarchy against testing every box, and the extended culling (§6.5) by passes that
 * are skipped and dynamic textures that are not rendered. State sorting of the main
 * pass must not change the images either. A static walkthrough renders
 * its shadow maps and environment cube once.
 */
import assert from 'node:assert/strict';
import { after, describe, test } from 'node:test';
import { mat4, vec4 } from 'gl-matrix';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { CSGPrimitive, CSGIntersection, CSGSubtraction } from '../src/scene/csg.js';
import { box, cylinder, plane, sphere, torus } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import { DepthOfField } from '../src/scene/accumulation-effects.js';
import { Halo } from '../src/scene/halo.js';
import { AmbientLight, DirectionalLight, PointLight, SpotLight } from '../src/scene/light.js';
import { Material } from '../src/scene/material.js';
import type { Bounds } from '../src/scene/mesh.js';
import { EnvironmentMirror, Mirrored, PlanarMirror } from '../src/scene/mirror.js';
import type { SceneNode } from '../src/scene/node.js';
import { Scene } from '../src/scene/scene.js';
import { ShadowCasting, Shadowed } from '../src/scene/shadow.js';
import { Shape } from '../src/scene/shape.js';
import { Switch } from '../src/scene/switch.js';
import { Silhouette } from '../src/scene/silhouette.js';
import { TextureEdges } from '../src/scene/texture-edges.js';
import { Transform } from '../src/scene/transform.js';
import { BoundsHierarchy } from '../src/techniques/culling/bounds-hierarchy.js';
import { inspect, transformBounds } from '../src/techniques/core/inspection.js';
import { CullingIndex } from '../src/techniques/culling/pass-culling.js';
import { passView } from '../src/techniques/core/pass-view.js';
import { Renderer, type RendererOptions } from '../src/renderer.js';
import { ViewFrustum } from '../src/techniques/culling/view-frustum.js';
import { join } from 'node:path';
import { outputDir, writePng, differingPixels } from './helpers/image-compare.js';

const width = 160,
  height = 120;
const device = createHeadlessDevice(width, height);
after(() => device.dispose());

function render(
  scene: Scene,
  camera: PerspectiveCamera,
  options: RendererOptions = {},
): { pixels: Uint8Array; renderer: Renderer } {
  const renderer = new Renderer(device, options);
  renderer.render(scene, camera);
  return { pixels: device.readPixels(), renderer };
}

/** Renders with culling on and off; asserts identical images; returns the culling renderer. */
function sameWithAndWithout(name: string, scene: Scene, camera: PerspectiveCamera): Renderer {
  const on = render(scene, camera);
  const off = render(scene, camera, { culling: false });
  const differ = differingPixels(on.pixels, off.pixels, { alpha: true });
  writePng(join(outputDir, `culling-${name}.png`), { width, height, data: on.pixels });
  console.log(
    `${name}: ${differ} of ${width * height} pixels differ with culling on vs off; ${on.renderer.stats.culledShapes} shape instances culled over ${on.renderer.stats.passes} passes, draw calls ${on.renderer.stats.drawCalls} vs ${off.renderer.stats.drawCalls}`,
  );
  assert.equal(differ, 0, `${name}: culling changed ${differ} pixels`);
  assert.equal(off.renderer.stats.culledShapes, 0);
  // State sorting of the main pass's opaque shapes (no coplanar faces here): the same image too.
  const sorted = render(scene, camera, { stateSorting: true });
  const sortedDiffer = differingPixels(sorted.pixels, off.pixels, { alpha: true });
  console.log(
    `  with state sorting: ${sortedDiffer} pixels differ; state changes ${sorted.renderer.stats.stateChanges} vs ${on.renderer.stats.stateChanges}`,
  );
  assert.equal(sortedDiffer, 0, `${name}: state sorting changed ${sortedDiffer} pixels`);
  const instanced = render(scene, camera, { instancing: true });
  const instancedDiffer = differingPixels(instanced.pixels, off.pixels, { alpha: true });
  console.log(
    `  with instancing: ${instancedDiffer} pixels differ; draw calls ${instanced.renderer.stats.drawCalls} vs ${sorted.renderer.stats.drawCalls} sorted`,
  );
  assert.equal(instancedDiffer, 0, `${name}: instancing changed ${instancedDiffer} pixels`);
  return on.renderer;
}

const matte = (r: number, g: number, b: number) => new Material({ diffuse: [r, g, b], shininess: 24 });

/** `count` small objects on a ring of `radius` around the origin, all around the camera. */
function ring(count: number, radius: number, ...roles: SceneNode[]): Group {
  const meshes = [
    box({ size: 0.6 }),
    sphere({ radius: 0.35, widthSegments: 16, heightSegments: 10 }),
    torus({ radius: 0.3, tube: 0.1 }),
  ];
  const items: SceneNode[] = [];
  for (let i = 0; i < count; i++) {
    const a = (2 * Math.PI * i) / count;
    items.push(
      new Group([
        Transform.translate(radius * Math.cos(a), 0.4 + 0.3 * (i % 3), radius * Math.sin(a)),
        new Shape(meshes[i % 3]!, {
          name: `ring ${i}`,
          material: matte(0.3 + (0.7 * ((i * 7) % 10)) / 10, 0.4, 0.9 - (0.6 * ((i * 3) % 10)) / 10),
        }),
      ]),
    );
  }
  return new Group([...roles, ...items]);
}

describe('culling changes no pixel', () => {
  test('mirrors (stencil, texture, environment), a directional and a point-light shadow map', () => {
    const sun = new DirectionalLight({ name: 'sun', direction: [-0.3, -1, -0.4], intensity: 0.7 });
    sun.shadow = { technique: 'shadow-map', mapSize: 512 };
    const lamp = new PointLight({ name: 'lamp', position: [1.5, 2.5, 1], intensity: 6, range: 20 });
    lamp.shadow = { technique: 'shadow-map', mapSize: 256 };
    const wall = new PlanarMirror({ name: 'wall', technique: 'stencil', brightness: 0.8 });
    const pane = new PlanarMirror({ name: 'pane', technique: 'texture', brightness: 0.8 });
    const ball = new EnvironmentMirror({ name: 'ball', size: 64, brightness: 0.8 });
    const roles = [
      new ShadowCasting({ light: sun }),
      new Shadowed({ light: sun }),
      new ShadowCasting({ light: lamp }),
      new Shadowed({ light: lamp }),
      new Mirrored({ mirror: wall }),
      new Mirrored({ mirror: pane }),
      new Mirrored({ mirror: ball }),
    ];
    const scene = new Scene(
      [
        new AmbientLight({ intensity: 0.2 }),
        sun,
        lamp,
        new Group([
          ...roles,
          Transform.rotate(-Math.PI / 2, [1, 0, 0]),
          new Shape(plane({ width: 30, height: 30 }), { name: 'floor', material: matte(0.6, 0.6, 0.55) }),
        ]),
        ring(36, 4, ...roles),
        ring(24, 9, ...roles),
        new Group([
          Transform.translate(0, 1.5, -7),
          wall,
          new Shape(plane({ width: 6, height: 3 }), { name: 'wall', material: matte(0.5, 0.5, 0.5) }),
        ]),
        new Group([
          Transform.translate(-2.2, 1.5, -5),
          Transform.rotate(Math.PI / 5, [0, 1, 0]),
          pane,
          new Shape(plane({ width: 3, height: 3 }), { name: 'pane', material: matte(0.5, 0.5, 0.5) }),
        ]),
        new Group([
          ...roles.slice(0, 6),
          Transform.translate(1.2, 1, -2.5),
          ball,
          new Shape(sphere({ radius: 0.6 }), { name: 'ball', material: matte(0.8, 0.8, 0.8) }),
        ]),
      ],
      { background: [0.3, 0.4, 0.6, 1] },
    );
    const camera = new PerspectiveCamera({
      fovY: 0.8,
      near: 0.1,
      far: 40,
      position: [0.5, 1.6, 1.5],
      target: [-0.5, 1.1, -6],
    });
    const renderer = sameWithAndWithout('mirrors-shadows', scene, camera);
    const text = renderer.explain();
    // Every kind of pass culled by its own volume.
    for (const pass of [
      'main',
      'mirror:Shape "wall"#1',
      'mirror-texture:Shape "pane"#1',
      'environment-map:Shape "ball"#1:+x',
      'shadow-map:PointLight "lamp":-y',
    ]) {
      const line = text.split('\n').findIndex((l) => l.includes(` ${pass} [`));
      assert.ok(line >= 0, `no pass ${pass} in\n${text}`);
      const figures = text.split('\n')[line + 1]!;
      console.log(`  ${pass}: ${figures.trim()}`);
      assert.match(figures, /drew \d+ of \d+ shapes, culled \d+ outside/, `${pass} culled nothing: ${figures}`);
    }
  });

  test('CSG: a primitive reaching off-screen still subtracts, and solids cast shadow maps', () => {
    const sun = new DirectionalLight({ name: 'sun', direction: [-0.5, -1, -0.2], intensity: 0.8 });
    sun.shadow = { technique: 'shadow-map', mapSize: 512 };
    const roles = [new ShadowCasting({ light: sun }), new Shadowed({ light: sun })];
    const scene = new Scene(
      [
        new AmbientLight({ intensity: 0.25 }),
        sun,
        new Group([
          ...roles,
          Transform.rotate(-Math.PI / 2, [1, 0, 0]),
          new Shape(plane({ width: 30, height: 30 }), { name: 'floor', material: matte(0.6, 0.6, 0.55) }),
        ]),
        new Group([
          ...roles,
          Transform.translate(0, 0.8, 0),
          new CSGSubtraction(
            new CSGPrimitive([new Shape(box({ size: 1.6 }), { name: 'block', material: matte(0.8, 0.5, 0.3) })]),
            // A long drill whose bounds reach far to the right, out of the view.
            new CSGPrimitive([
              Transform.translate(6, 0.3, 0),
              Transform.rotate(Math.PI / 2, [0, 0, 1]),
              new Shape(cylinder({ radius: 0.4, height: 14 }), { name: 'drill' }),
            ]),
          ),
        ]),
        ring(24, 6, ...roles),
      ],
      { background: [0.3, 0.4, 0.6, 1] },
    );
    const camera = new PerspectiveCamera({
      fovY: 0.7,
      near: 0.1,
      far: 30,
      position: [0.5, 2.2, 4],
      target: [0, 0.7, 0],
    });
    const renderer = sameWithAndWithout('csg', scene, camera);
    assert.ok(renderer.stats.culledShapes > 0, 'the ring around the camera is partly culled');
  });

  test('CSG: an intersected primitive wholly outside the view still bounds the product (culling it would draw the other one)', () => {
    const beam = new Shape(box({ width: 14, height: 0.8, depth: 0.8 }), {
      name: 'beam',
      material: new Material({ diffuse: [0, 0, 0], specular: [0, 0, 0], emissive: [1, 0, 0] }),
    });
    const knot = new Shape(box({ size: 1 }), {
      name: 'knot',
      material: new Material({ diffuse: [0, 0, 0], specular: [0, 0, 0], emissive: [0, 1, 0] }),
    });
    const scene = new Scene(
      [
        // The beam runs from x = -1 far out to the right; the knot, out of the view, cuts its far end: the product lies off-screen.
        new Group([
          Transform.translate(0, 0.5, 0),
          new CSGIntersection(
            new CSGPrimitive([Transform.translate(6, 0, 0), beam]),
            new CSGPrimitive([Transform.translate(11, 0, 0), knot]),
          ),
        ]),
      ],
      { background: [0, 0, 0, 1] },
    );
    const camera = new PerspectiveCamera({ fovY: 0.7, near: 0.1, far: 30, position: [0, 1, 4], target: [0, 0.5, 0] });
    const { pixels } = render(scene, camera);
    let red = 0;
    for (let i = 0; i < pixels.length; i += 4) if (pixels[i]! > 100) red++;
    console.log(`CSG intersection with its bounding primitive off-screen: ${red} px of the beam drawn (0 expected)`);
    assert.equal(red, 0, 'the beam alone must not be drawn: its intersection with the knot is off-screen');
    sameWithAndWithout('csg-intersection', scene, camera);
  });

  test('highlighting: outlines, glows and strokes of shapes just outside the view spill into it, also in a texture mirror', () => {
    const pane = new PlanarMirror({ name: 'pane', technique: 'texture', brightness: 0.9 });
    const mirrored = new Mirrored({ mirror: pane });
    const scene = new Scene(
      [
        new AmbientLight({ intensity: 0.3 }),
        new DirectionalLight({ direction: [-0.3, -1, -0.5], intensity: 0.7 }),
        // Just left of the view: its outline (12 px) and glow reach in.
        new Group([
          mirrored,
          Transform.translate(-2.75, 0.5, 0),
          new Silhouette({ color: [1, 0.6, 0], width: 12 }),
          new Shape(box(), { name: 'outlined', material: matte(0.2, 0.5, 0.9) }),
        ]),
        new Group([
          mirrored,
          Transform.translate(2.75, 0.5, 0),
          new Halo({ color: [0.2, 1, 0.4], width: 14 }),
          new TextureEdges({ width: 6, color: [0, 0, 0] }),
          new Shape(box(), { name: 'glowing', material: matte(0.9, 0.4, 0.4) }),
        ]),
        new Group([
          mirrored,
          Transform.translate(0, 0.5, 0),
          new Silhouette({ color: [1, 0.6, 0], width: 4 }),
          new Shape(sphere({ radius: 0.5 }), { name: 'centre', material: matte(0.7, 0.7, 0.2) }),
        ]),
        ring(20, 8, mirrored),
        new Group([
          Transform.translate(0, 1.2, -3),
          pane,
          new Shape(plane({ width: 9, height: 2.4 }), { name: 'pane', material: matte(0.5, 0.5, 0.5) }),
        ]),
      ],
      { background: [0.3, 0.4, 0.6, 1] },
    );
    const camera = new PerspectiveCamera({
      fovY: 0.6,
      near: 0.1,
      far: 30,
      position: [0, 1.2, 4.5],
      target: [0, 0.6, 0],
    });
    const renderer = sameWithAndWithout('highlighting', scene, camera);
    assert.ok(renderer.stats.culledShapes > 0);
    // The outlined box is outside the camera's frustum, yet its outline is in the image, at the left edge.
    const frustum = ViewFrustum.ofView(passView(camera, renderer.depthConvention, width, height, 'linear'));
    assert.equal(
      frustum.intersects(transformBounds(box().bounds, mat4.fromTranslation(mat4.create(), [-2.75, 0.5, 0]))),
      false,
    );
    const { pixels } = render(scene, camera);
    let orange = 0;
    for (let y = 0; y < height; y++) {
      for (let x = 0; x < 8; x++) {
        const i = 4 * (y * width + x);
        if (pixels[i]! > 230 && Math.abs(pixels[i + 1]! - 153) < 40 && pixels[i + 2]! < 60) orange++;
      }
    }
    console.log(`  outline pixels along the left edge, of a box outside the view: ${orange}`);
    assert.ok(orange > 0);
  });

  test("a spot light's shadow map culls casters outside its cone, and a caster behind the camera still casts", () => {
    const spot = new SpotLight({
      name: 'spot',
      position: [0, 5, 5],
      direction: [0, -1, -1],
      angle: 0.5,
      intensity: 30,
      range: 40,
    });
    spot.shadow = { technique: 'shadow-map', mapSize: 512 };
    const roles = [new ShadowCasting({ light: spot }), new Shadowed({ light: spot })];
    const scene = new Scene(
      [
        new AmbientLight({ intensity: 0.2 }),
        spot,
        new Group([
          ...roles,
          Transform.rotate(-Math.PI / 2, [1, 0, 0]),
          new Shape(plane({ width: 30, height: 30 }), { name: 'floor', material: matte(0.7, 0.7, 0.7) }),
        ]),
        // Between the light and the floor, behind and above the camera: outside the view, inside the cone.
        new Group([
          ...roles,
          Transform.translate(0, 3.6, 3.2),
          new Shape(box({ size: 0.8 }), { name: 'overhead', material: matte(0.8, 0.3, 0.3) }),
        ]),
        ring(24, 5, ...roles),
      ],
      { background: [0.3, 0.4, 0.6, 1] },
    );
    const camera = new PerspectiveCamera({ fovY: 0.7, near: 0.1, far: 40, position: [0, 2.2, 3], target: [0, 0, -1] });
    const renderer = sameWithAndWithout('spot-shadow', scene, camera);
    const map = renderer
      .explain()
      .split('\n')
      .find((l) => l.includes('drew') && l.includes("light's frustum"));
    console.log(`  shadow map: ${map?.trim()}`);
    assert.match(map ?? '', /culled \d+ outside the light's frustum/);
  });

  test('shadow volumes: a caster outside the view casts into it', () => {
    const lamp = new PointLight({ name: 'lamp', position: [0, 6, 6], intensity: 40, range: 40 });
    lamp.shadow = { technique: 'shadow-volume' };
    const scene = new Scene(
      [
        new AmbientLight({ intensity: 0.2 }),
        lamp,
        new Group([
          new Shadowed({ light: lamp }),
          Transform.rotate(-Math.PI / 2, [1, 0, 0]),
          new Shape(plane({ width: 30, height: 30 }), { name: 'floor', material: matte(0.7, 0.7, 0.7) }),
        ]),
        // Above and behind the camera: outside the view, its shadow falls in front of it.
        new Group([
          new ShadowCasting({ light: lamp }),
          Transform.translate(0, 4.5, 4.4),
          new Shape(box({ size: 1.2 }), { name: 'overhead', material: matte(0.8, 0.3, 0.3) }),
        ]),
        ring(16, 7),
      ],
      { background: [0.3, 0.4, 0.6, 1] },
    );
    const camera = new PerspectiveCamera({
      fovY: 0.7,
      near: 0.1,
      far: 40,
      position: [0, 2.5, 3.5],
      target: [0, 0, -1],
    });
    const renderer = sameWithAndWithout('shadow-volumes', scene, camera);
    assert.match(renderer.explain(), /culls nothing \(shadow volumes reach/);
    assert.ok(renderer.stats.culledShapes > 0);
  });

  test('depth of field: every lens sample culls by its own camera', () => {
    const scene = new Scene(
      [
        new AmbientLight({ intensity: 0.3 }),
        new DirectionalLight({ direction: [-0.3, -1, -0.5] }),
        new Group([
          Transform.rotate(-Math.PI / 2, [1, 0, 0]),
          new Shape(plane({ width: 30, height: 30 }), { name: 'floor', material: matte(0.6, 0.6, 0.55) }),
        ]),
        ring(30, 3),
        ring(20, 7),
      ],
      { background: [0.3, 0.4, 0.6, 1] },
    );
    scene.effects = [new DepthOfField({ aperture: 0.4, focusDistance: 3, samples: 6 })];
    const camera = new PerspectiveCamera({
      fovY: 0.8,
      near: 0.1,
      far: 30,
      position: [0, 1.2, 0],
      target: [0, 0.6, -3],
    });
    const renderer = sameWithAndWithout('depth-of-field', scene, camera);
    assert.equal(renderer.stats.sceneEvaluations, 6);
    assert.ok(renderer.stats.culledShapes > 0);
  });

  test('transparent shapes around the camera are sorted among the visible ones alone', () => {
    const glass = (i: number) => new Material({ diffuse: [0.9, 0.3 + 0.025 * i, 0.2], alpha: 0.5 });
    const scene = new Scene(
      [
        new AmbientLight({ intensity: 0.3 }),
        new DirectionalLight({ direction: [-0.3, -1, -0.5] }),
        ...Array.from(
          { length: 24 },
          (_, i) =>
            new Group([
              Transform.translate(4 * Math.cos(i / 3.8), 0.6, 4 * Math.sin(i / 3.8)),
              new Shape(sphere({ radius: 0.5 }), { attributes: [glass(i)] }),
            ]),
        ),
        ring(12, 2),
      ],
      { background: [0.3, 0.4, 0.6, 1] },
    );
    const camera = new PerspectiveCamera({ fovY: 0.8, near: 0.1, far: 30, position: [0, 1, 0], target: [0, 0.6, -4] });
    const renderer = sameWithAndWithout('transparency', scene, camera);
    assert.ok(renderer.stats.culledShapes > 0);
  });
});

/** Independent count: instances whose 8 box corners all fail one clip inequality (x < −w, x > w, y…, z…). */
function outsideByCorners(bounds: readonly Bounds[], clip: mat4): number {
  let outside = 0;
  const p = vec4.create();
  for (const b of bounds) {
    const fails = [0, 0, 0, 0, 0, 0];
    for (let i = 0; i < 8; i++) {
      vec4.set(p, i & 1 ? b.max[0]! : b.min[0]!, i & 2 ? b.max[1]! : b.min[1]!, i & 4 ? b.max[2]! : b.min[2]!, 1);
      vec4.transformMat4(p, p, clip);
      for (let k = 0; k < 3; k++) {
        if (p[k]! < -p[3]) fails[2 * k]!++;
        if (p[k]! > p[3]) fails[2 * k + 1]!++;
      }
    }
    if (fails.some((f) => f === 8)) outside++;
  }
  return outside;
}

function grid(side: number): Scene {
  const mesh = box({ size: 0.5 });
  const nodes: SceneNode[] = [
    new AmbientLight({ intensity: 0.4 }),
    new DirectionalLight({ direction: [-0.2, -1, -0.4] }),
  ];
  for (let i = 0; i < side; i++) {
    for (let j = 0; j < side; j++)
      nodes.push(
        new Group([
          Transform.translate(i - side / 2, 0.25 * ((i * j) % 3), j - side / 2),
          new Shape(mesh, { material: matte(0.5, 0.6, 0.7) }),
        ]),
      );
  }
  return new Scene(nodes);
}

describe('culled counts', () => {
  test("the main pass culls exactly the instances whose box is outside the camera's clip volume", () => {
    const scene = grid(30);
    const camera = new PerspectiveCamera({ fovY: 0.7, near: 0.5, far: 12, position: [2, 2, 6], target: [-3, 0, -2] });
    const inspection = inspect(scene);
    const view = passView(camera, new Renderer(device).depthConvention, width, height, 'linear');
    const clip = mat4.multiply(mat4.create(), Float64Array.from(view.projection) as unknown as mat4, view.view);
    const expected = outsideByCorners(
      inspection.shapes.map((s) => s.bounds),
      clip,
    );
    for (const culling of [true, 'brute-force'] as const) {
      const { renderer } = render(scene, camera, { culling });
      console.log(
        `culling ${culling}: main pass culled ${renderer.stats.culledShapes} of ${inspection.shapes.length}; the corner test finds ${expected} outside`,
      );
      assert.equal(renderer.stats.culledShapes, expected);
      assert.match(
        renderer.explain(),
        new RegExp(
          `drew ${inspection.shapes.length - expected} of ${inspection.shapes.length} shapes, culled ${expected} outside the camera's view`,
        ),
      );
    }
    assert.ok(
      expected > 100 && expected < inspection.shapes.length - 50,
      `the view sees part of the grid (${expected} outside)`,
    );
  });

  test('shared subgraphs and switches: each instance is culled on its own', () => {
    // One group of 8 shapes reached three times (two places out of view), inside a switch whose other child is out of view too.
    const cluster = new Group(
      Array.from(
        { length: 8 },
        (_, i) =>
          new Group([
            Transform.translate((i % 4) - 1.5, 0.3, Math.floor(i / 4) - 0.5),
            new Shape(box({ size: 0.5 }), { material: matte(0.2 + i / 10, 0.5, 0.6) }),
          ]),
      ),
    );
    const scene = new Scene(
      [
        new AmbientLight({ intensity: 0.3 }),
        new DirectionalLight({ direction: [-0.3, -1, -0.5] }),
        new Group([Transform.translate(0, 0, -3), cluster]),
        new Group([Transform.translate(0, 0, 12), cluster]),
        new Switch(
          [new Group([Transform.translate(-30, 0, 0), cluster]), new Group([Transform.translate(3, 0, -4), cluster])],
          { active: 1 },
        ),
        new Group([Transform.translate(30, 0, 0), cluster]),
      ],
      { background: [0.3, 0.4, 0.6, 1] },
    );
    const camera = new PerspectiveCamera({ fovY: 0.8, near: 0.1, far: 30, position: [0, 2, 3], target: [0, 0, -3] });
    const renderer = sameWithAndWithout('shared', scene, camera);
    const inspection = inspect(scene);
    const view = passView(camera, renderer.depthConvention, width, height, 'linear');
    const expected = outsideByCorners(
      inspection.shapes.map((x) => x.bounds),
      mat4.multiply(mat4.create(), Float64Array.from(view.projection) as unknown as mat4, view.view),
    );
    console.log(
      `  ${inspection.shapes.length} instances, ${renderer.stats.culledShapes} culled, corner test ${expected}`,
    );
    assert.equal(inspection.shapes.length, 32);
    assert.equal(renderer.stats.culledShapes, expected);
    assert.ok(
      expected >= 16 && expected < 24,
      `the two clusters behind the camera and far to the side, and little of the others (${expected})`,
    );
  });

  test('the hierarchy answers like testing every box, for random boxes and views', () => {
    let seed = 7;
    const random = () => (seed = (seed * 16807) % 2147483647) / 2147483647;
    const bounds: Bounds[] = Array.from({ length: 3000 }, () => {
      const c = [random() * 200 - 100, random() * 40 - 20, random() * 200 - 100],
        e = [random() * 3, random() * 3, random() * 3];
      return {
        min: [c[0]! - e[0]!, c[1]! - e[1]!, c[2]! - e[2]!],
        max: [c[0]! + e[0]!, c[1]! + e[1]!, c[2]! + e[2]!],
      } as unknown as Bounds;
    });
    const hierarchy = BoundsHierarchy.build(bounds);
    const check = (label: string) => {
      let totalTests = 0;
      for (let v = 0; v < 20; v++) {
        const camera = new PerspectiveCamera({
          fovY: 0.3 + random(),
          near: 0.1 + random(),
          far: 20 + random() * 150,
          position: [random() * 100 - 50, random() * 20, random() * 100 - 50],
          target: [random() * 100 - 50, 0, random() * 100 - 50],
        });
        const view = passView(camera, new Renderer(device).depthConvention, 4, 3, 'linear');
        const frustum = ViewFrustum.ofView(view);
        const visible = new Uint8Array(bounds.length);
        const tests = { count: 0 };
        const found = hierarchy.query(frustum, visible, tests);
        totalTests += tests.count;
        for (let i = 0; i < bounds.length; i++)
          assert.equal(visible[i], frustum.intersects(bounds[i]!) ? 1 : 0, `${label} view ${v} box ${i}`);
        assert.equal(
          found,
          visible.reduce((a, b) => a + b, 0),
        );
      }
      console.log(
        `${label}: 20 views × ${bounds.length} boxes agree; ${Math.round(totalTests / 20)} box-plane tests a view against ${bounds.length} boxes tested one by one`,
      );
    };
    check('built');
    // Move every box: the refitted tree must still answer exactly.
    for (const b of bounds)
      for (let k = 0; k < 3; k++) {
        const d = random() * 30 - 15;
        (b.min as number[])[k]! += d;
        (b.max as number[])[k]! += d;
      }
    hierarchy.refit(bounds);
    check('refitted');
  });

  test('the index is kept while the scene stands still, refitted when transforms move, rebuilt when shapes change', () => {
    const scene = grid(10);
    const index = new CullingIndex();
    const first = inspect(scene);
    index.update(first, 'hierarchy');
    index.update(first, 'hierarchy');
    assert.deepEqual(index.counters, { builds: 1, refits: 0 });
    const mover = (scene.children[2] as Group).children[0] as Transform;
    mover.matrix = mat4.fromTranslation(mat4.create(), [40, 0, 0]);
    index.update(inspect(scene), 'hierarchy');
    assert.deepEqual(index.counters, { builds: 1, refits: 1 });
    scene.add(new Shape(box()));
    index.update(inspect(scene), 'hierarchy');
    assert.deepEqual(index.counters, { builds: 2, refits: 1 });
  });
});

describe('extended culling (§6.5)', () => {
  function behindScene(technique: 'stencil' | 'texture' | 'environment'): { scene: Scene; camera: PerspectiveCamera } {
    const mirror =
      technique === 'environment'
        ? new EnvironmentMirror({ name: 'ball', size: 32 })
        : new PlanarMirror({ name: 'rear', technique });
    const shape =
      technique === 'environment'
        ? new Group([
            Transform.translate(0, 1, 5),
            mirror,
            new Shape(sphere({ radius: 0.6 }), { name: 'rear', material: matte(0.8, 0.8, 0.8) }),
          ])
        : new Group([
            Transform.translate(0, 1, 5),
            Transform.rotate(Math.PI, [0, 1, 0]),
            mirror,
            new Shape(plane({ width: 4, height: 2 }), { name: 'rear', material: matte(0.6, 0.6, 0.6) }),
          ]);
    const scene = new Scene(
      [
        new AmbientLight({ intensity: 0.3 }),
        new DirectionalLight({ direction: [-0.3, -1, -0.5] }),
        ring(12, 3, new Mirrored({ mirror })),
        shape,
      ],
      { background: [0.3, 0.4, 0.6, 1] },
    );
    // At the origin looking down −z: the mirror at z = 5 is behind, facing the camera's back.
    return {
      scene,
      camera: new PerspectiveCamera({ fovY: 0.8, near: 0.1, far: 30, position: [0, 1.2, 0.5], target: [0, 0.8, -4] }),
    };
  }

  for (const technique of ['stencil', 'texture', 'environment'] as const) {
    test(`a ${technique} mirror behind the camera: its reflection is skipped, the image is the same`, () => {
      const { scene, camera } = behindScene(technique);
      const renderer = sameWithAndWithout(`behind-${technique}`, scene, camera);
      const lines = renderer.explain().split('\n');
      // The skip note follows the pass line it belongs to: that pass must be the rear mirror's.
      const skipped = lines.flatMap((l, i) => (l.includes('skipped: the ') ? [`${lines[i - 1] ?? ''} ${l}`] : []));
      console.log(`  ${skipped.length} pass(es) skipped: ${skipped[0]?.trim()}`);
      assert.ok(
        skipped.some((l) => l.includes('Shape "rear"')),
        renderer.explain(),
      );
      if (technique === 'environment')
        assert.equal(renderer.stats.dynamicTextureRenders, 0, 'the cube is not rendered');
      else assert.ok(renderer.stats.drawCalls < render(scene, camera, { culling: false }).renderer.stats.drawCalls);
    });
  }

  test('a shadow map whose receivers are all off-screen is not rendered', () => {
    const sun = new DirectionalLight({ name: 'sun', direction: [-0.3, -1, -0.4] });
    sun.shadow = { technique: 'shadow-map', mapSize: 256 };
    const scene = new Scene(
      [
        new AmbientLight({ intensity: 0.3 }),
        sun,
        ring(12, 3),
        // Caster and receiver behind the camera.
        new Group([
          Transform.translate(0, 0, 8),
          new ShadowCasting({ light: sun }),
          new Shape(box(), { name: 'caster' }),
          new Shadowed({ light: sun }),
          Transform.rotate(-Math.PI / 2, [1, 0, 0]),
          new Shape(plane({ width: 6, height: 6 }), { name: 'patio' }),
        ]),
      ],
      { background: [0.3, 0.4, 0.6, 1] },
    );
    const camera = new PerspectiveCamera({
      fovY: 0.8,
      near: 0.1,
      far: 30,
      position: [0, 1.2, 0.5],
      target: [0, 0.8, -4],
    });
    const renderer = sameWithAndWithout('shadow-unseen', scene, camera);
    assert.equal(renderer.stats.dynamicTextureRenders, 0);
    assert.match(
      renderer.explain(),
      /skipped: none of the 1 receiver instance\(s\) is in the camera's view or a mirror's/,
    );
    assert.equal(render(scene, camera, { culling: false }).renderer.stats.dynamicTextureRenders, 1);
    // Turning round: the receiver comes into view and the map is rendered then.
    const back = new PerspectiveCamera({ fovY: 0.8, near: 0.1, far: 30, position: [0, 3, 2], target: [0, 0, 8] });
    renderer.render(scene, back);
    assert.equal(renderer.stats.dynamicTextureRenders, 1);
  });
});

test('a shadow map whose receivers are seen only in a stencil mirror is rendered; one whose receivers nobody sees is not', () => {
  const sun = new DirectionalLight({ name: 'sun', direction: [-0.3, -1, 0.4] });
  sun.shadow = { technique: 'shadow-map', mapSize: 256 };
  const wall = new PlanarMirror({ name: 'wall', technique: 'stencil' });
  const patio = (x: number, z: number) =>
    new Group([
      Transform.translate(x, 0, z),
      new Mirrored({ mirror: wall }),
      new ShadowCasting({ light: sun }),
      new Shape(box(), { name: 'caster' }),
      new Shadowed({ light: sun }),
      Transform.rotate(-Math.PI / 2, [1, 0, 0]),
      new Shape(plane({ width: 6, height: 6 }), { name: 'patio' }),
    ]);
  const scene = (x: number, z: number) =>
    new Scene(
      [
        new AmbientLight({ intensity: 0.3 }),
        sun,
        ring(12, 3),
        // A mirror ahead of the camera, facing it: it shows what is behind the camera.
        new Group([
          Transform.translate(0, 1.5, -6),
          wall,
          new Shape(plane({ width: 8, height: 3 }), { name: 'wall', material: matte(0.5, 0.5, 0.5) }),
        ]),
        patio(x, z),
      ],
      { background: [0.3, 0.4, 0.6, 1] },
    );
  const camera = new PerspectiveCamera({
    fovY: 0.8,
    near: 0.1,
    far: 40,
    position: [0, 1.5, 0.5],
    target: [0, 1.2, -6],
  });
  // Behind the camera, in the mirror: rendered, and the same image as without culling.
  const seen = sameWithAndWithout('shadow-in-mirror', scene(0, 6), camera);
  assert.equal(seen.stats.dynamicTextureRenders, 1);
  const patioBounds = transformBounds(
    plane({ width: 6, height: 6 }).bounds,
    mat4.rotateX(mat4.create(), mat4.fromTranslation(mat4.create(), [0, 0, 6]), -Math.PI / 2),
  );
  assert.equal(
    ViewFrustum.ofView(passView(camera, seen.depthConvention, width, height, 'linear')).intersects(patioBounds),
    false,
    'the camera itself does not see the patio',
  );
  // Far to the side: neither the camera nor the mirror sees it.
  const unseen = sameWithAndWithout('shadow-nowhere', scene(60, 0), camera);
  assert.equal(unseen.stats.dynamicTextureRenders, 0);
});

test('a static walkthrough renders its shadow maps and environment cube once (§6.5)', () => {
  const sun = new DirectionalLight({ name: 'sun', direction: [-0.3, -1, -0.4], intensity: 0.7 });
  sun.shadow = { technique: 'shadow-map', mapSize: 512 };
  const lamp = new PointLight({ name: 'lamp', position: [1, 2.5, -1], intensity: 6, range: 20 });
  lamp.shadow = { technique: 'shadow-map', mapSize: 256 };
  const ball = new EnvironmentMirror({ name: 'ball', size: 64 });
  const roles = [
    new ShadowCasting({ light: sun }),
    new Shadowed({ light: sun }),
    new ShadowCasting({ light: lamp }),
    new Shadowed({ light: lamp }),
    new Mirrored({ mirror: ball }),
  ];
  const scene = new Scene(
    [
      new AmbientLight({ intensity: 0.2 }),
      sun,
      lamp,
      new Group([
        ...roles,
        Transform.rotate(-Math.PI / 2, [1, 0, 0]),
        new Shape(plane({ width: 30, height: 30 }), { name: 'floor', material: matte(0.6, 0.6, 0.55) }),
      ]),
      ring(30, 4, ...roles),
      new Group([
        ...roles.slice(0, 4),
        Transform.translate(0, 1, -1),
        ball,
        new Shape(sphere({ radius: 0.6 }), { name: 'ball', material: matte(0.8, 0.8, 0.8) }),
      ]),
    ],
    { background: [0.3, 0.4, 0.6, 1] },
  );
  const camera = new PerspectiveCamera({ fovY: 0.8, near: 0.1, far: 40, position: [0, 1.6, 6], target: [0, 1, -1] });
  const renderer = new Renderer(device);
  const renders: number[] = [];
  for (let frame = 0; frame < 10; frame++) {
    const a = -0.5 + frame * 0.1;
    camera.position = [6 * Math.sin(a), 1.4 + 0.05 * frame, 6 * Math.cos(a)];
    renderer.render(scene, camera);
    renders.push(renderer.stats.dynamicTextureRenders);
  }
  console.log(`dynamic texture renders per frame: ${renders.join(', ')}`);
  // Frame 1: the sun's map, the lamp's cube, the ball's cube.
  assert.equal(renders[0], 3);
  assert.deepEqual(renders.slice(1), Array(9).fill(0));
  // A caster moving invalidates what it is in: both maps and the cube.
  const moved = ((scene.children[4] as Group).children[5] as Group).children[0] as Transform;
  moved.matrix = mat4.fromTranslation(mat4.create(), [0, 2, 3]);
  renderer.render(scene, camera);
  console.log(`after a caster moved: ${renderer.stats.dynamicTextureRenders}`);
  assert.equal(renderer.stats.dynamicTextureRenders, 3);
});

describe("instancing (state sorting's runs of one mesh and material in one draw)", () => {
  test('a grid of boxes sharing mesh and material: one instanced draw per run, the same image with merged shadows, a light pass and a stencil mirror', () => {
    const cube = box({ size: 0.5 });
    const paint = new Material({
      name: 'shared paint',
      diffuse: [0.8, 0.5, 0.3],
      specular: [0.4, 0.4, 0.4],
      shininess: 30,
    });
    for (const merge of [true, false]) {
      const sun = new DirectionalLight({
        name: 'sun',
        direction: [-0.4, -1, -0.3],
        intensity: 0.8,
        shadow: { technique: 'shadow-map', mapSize: 512 },
      });
      const wall = new PlanarMirror({ name: 'wall', technique: 'stencil', brightness: 0.7 });
      const roles = [new ShadowCasting({ light: sun }), new Shadowed({ light: sun }), new Mirrored({ mirror: wall })];
      const boxes: SceneNode[] = [];
      for (let i = 0; i < 15; i++)
        for (let j = 0; j < 15; j++) {
          // Every third box mirrored (negative determinant): its own run, since its winding flips.
          const flip = (i + j) % 3 === 0 ? [Transform.scale(-1, 1, 1)] : [];
          boxes.push(
            new Group([
              Transform.translate(i - 7, 0.3 + 0.2 * ((i * j) % 3), -j - 1),
              ...flip,
              new Shape(cube, { name: `box ${i},${j}`, material: paint }),
            ]),
          );
        }
      const scene = new Scene(
        [
          new AmbientLight({ intensity: 0.2 }),
          sun,
          new Group([
            ...roles,
            Transform.rotate(-Math.PI / 2, [1, 0, 0]),
            new Shape(plane({ width: 40, height: 40 }), { name: 'floor', material: matte(0.6, 0.6, 0.55) }),
          ]),
          new Group([...roles, ...boxes]),
          new Group([
            Transform.translate(0, 1.5, -17),
            wall,
            new Shape(plane({ width: 16, height: 3 }), { name: 'wall', material: matte(0.5, 0.5, 0.5) }),
          ]),
        ],
        { background: [0.3, 0.4, 0.6, 1] },
      );
      const camera = new PerspectiveCamera({
        fovY: 0.9,
        near: 0.1,
        far: 60,
        position: [0, 3, 4],
        target: [0, 0.5, -8],
      });
      const plain = render(scene, camera, { mergeShadowLookups: merge });
      const instanced = render(scene, camera, { mergeShadowLookups: merge, instancing: true });
      const differ = differingPixels(plain.pixels, instanced.pixels, { alpha: true });
      writePng(join(outputDir, `instancing-${merge ? 'merged' : 'light-pass'}.png`), {
        width,
        height,
        data: instanced.pixels,
      });
      console.log(
        `instancing (${merge ? 'merged shadow' : 'light pass'}): ${differ} of ${width * height} px differ; draw calls ${instanced.renderer.stats.drawCalls} vs ${plain.renderer.stats.drawCalls}, triangles ${instanced.renderer.stats.triangles} vs ${plain.renderer.stats.triangles}`,
      );
      assert.equal(differ, 0, 'instanced draws give the image of one draw per shape');
      assert.equal(instanced.renderer.stats.triangles, plain.renderer.stats.triangles, 'the same triangles are drawn');
      assert.ok(
        instanced.renderer.stats.drawCalls < plain.renderer.stats.drawCalls - 100,
        'the main pass draws the boxes in a few instanced draws',
      );
    }
  });
});
