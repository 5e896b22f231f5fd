/**
 * CSG trees of any depth: a left-deep chain of unions builds, saves, loads and is
 * brought to normal form in time linear in its length (each was recursive: a
 * 5,000-deep chain threw `RangeError` on save and load, and 15,000 on render), and a
 * tree whose normal form would explode (an intersection of unions multiplies their
 * products) is refused by name instead of exhausting memory.
 */
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { Renderer } from '../src/renderer.js';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { CSGIntersection, type CSGOperand, CSGPrimitive, CSGUnion } from '../src/scene/csg.js';
import { csgNormalForm, MAX_NORMAL_FORM_LITERALS } from '../src/scene/csg-normal-form.js';
import { SceneError, SceneFileError } from '../src/scene/errors.js';
import { box } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import { AmbientLight, DirectionalLight } from '../src/scene/light.js';
import { Scene } from '../src/scene/scene.js';
import { loadScene, saveScene } from '../src/scene/scene-file.js';
import { Shape } from '../src/scene/shape.js';
import { Transform } from '../src/scene/transform.js';

const cube = box({ width: 0.08, height: 0.08, depth: 0.08 });

/** Primitive `i`: a small cube on a 20 × 20 grid in the z = 0 plane. */
function placed(i: number): (Transform | Shape)[] {
  return [Transform.translate((i % 20) * 0.1, Math.floor(i / 20) * 0.1, 0), new Shape(cube)];
}

/** ((p0 ∪ p1) ∪ p2) ∪ … : `count` primitives, `count − 1` levels deep. */
function unionChain(count: number): CSGOperand {
  let solid: CSGOperand = new CSGPrimitive(placed(0));
  for (let i = 1; i < count; i++) solid = new CSGUnion(solid, new CSGPrimitive(placed(i % 400)));
  return solid;
}

test('a 10,000-deep chain of CSG unions builds, saves, loads and reaches normal form', () => {
  const depth = 10_000;
  let start = performance.now();
  const scene = new Scene([unionChain(depth + 1)]);
  const built = performance.now() - start;
  start = performance.now();
  const saved = saveScene(scene);
  const savedMs = performance.now() - start;
  start = performance.now();
  const loaded = loadScene(saved).scene;
  const loadedMs = performance.now() - start;
  start = performance.now();
  const products = csgNormalForm(loaded.children[0] as CSGOperand);
  const formMs = performance.now() - start;
  console.log(
    `${depth} deep: built ${built.toFixed(0)} ms, saved ${savedMs.toFixed(0)} ms, loaded ${loadedMs.toFixed(0)} ms, normal form ${formMs.toFixed(0)} ms`,
  );
  assert.equal(products.length, depth + 1, 'a chain of unions is one product per primitive');
  // In tree order, each product the primitive placed at that position (assert.deepEqual would recurse 10,000 deep).
  const misplaced = products.findIndex((product, i) => {
    const offset = (product[0]!.primitive.children[0] as Transform).matrix;
    return (
      product.length !== 1 || offset[12] !== ((i % 400) % 20) * 0.1 || offset[13] !== Math.floor((i % 400) / 20) * 0.1
    );
  });
  assert.equal(misplaced, -1, `product ${misplaced} is not the primitive the file has there`);
});

test('a 400-deep chain of unions renders like its primitives drawn as plain shapes', () => {
  const size = 64;
  const device = createHeadlessDevice(size, size);
  const renderer = new Renderer(device);
  const camera = new PerspectiveCamera({ position: [0.95, 0.95, 3.2], target: [0.95, 0.95, 0], near: 1, far: 10 });
  const lights = () => [new AmbientLight({ intensity: 0.3 }), new DirectionalLight({ direction: [-0.3, -0.5, -1] })];
  const image = (scene: Scene): Uint8Array => {
    renderer.render(scene, camera);
    return device.readPixels();
  };
  const plain = image(new Scene([...lights(), ...Array.from({ length: 400 }, (_, i) => new Group(placed(i)))]));
  const solid = image(new Scene([...lights(), unionChain(400)]));
  let off = 0,
    drawn = 0;
  for (let i = 0; i < plain.length; i += 4) {
    if (plain[i]! > 0) drawn++;
    if (Math.max(...[0, 1, 2].map((c) => Math.abs(plain[i + c]! - solid[i + c]!))) > 8) off++;
  }
  console.log(`400 primitives: ${off} of ${drawn} drawn px differ by > 8/255 from the plain shapes (limit 1 %)`);
  assert.ok(drawn > size * size * 0.2, 'the cubes cover the view');
  assert.ok(off <= drawn * 0.01, `${off} px differ`);
  renderer.dispose();
  device.dispose();
});

test('a CSG tree whose normal form would explode is refused by name', () => {
  // (a0 ∪ b0) ∩ (a1 ∪ b1) ∩ … : 2^24 products of 24 literals each.
  let solid: CSGOperand = new CSGUnion(new CSGPrimitive(placed(0)), new CSGPrimitive(placed(1)));
  for (let i = 1; i < 24; i++)
    solid = new CSGIntersection(
      solid,
      new CSGUnion(new CSGPrimitive(placed(2 * i)), new CSGPrimitive(placed(2 * i + 1))),
      { name: i === 23 ? 'bomb' : undefined },
    );
  const start = performance.now();
  assert.throws(
    () => csgNormalForm(solid),
    (error: unknown) =>
      error instanceof SceneError &&
      error.message.startsWith(`CSGIntersection "bomb": its normal form`) &&
      error.message.includes('would hold 4.03e+8 literals') &&
      error.message.includes(String(MAX_NORMAL_FORM_LITERALS)),
  );
  console.log(`refused in ${(performance.now() - start).toFixed(0)} ms`);
  // Shared operands: 200 primitives intersected, then 14 unions of the node with itself, each
  // expanding it again: 200 × 2^14 literals, refused before any is built.
  let shared: CSGOperand = new CSGPrimitive(placed(0));
  for (let i = 1; i < 200; i++) shared = new CSGIntersection(shared, new CSGPrimitive(placed(i)));
  for (let i = 0; i < 14; i++) shared = new CSGUnion(shared, shared, { name: i === 13 ? 'doubled' : undefined });
  const at = performance.now();
  assert.throws(
    () => csgNormalForm(shared),
    (error: unknown) =>
      error instanceof SceneError && /^CSGUnion "doubled": .* would hold 3\.28e\+6 literals/.test(error.message),
  );
  const sharedMs = performance.now() - at;
  console.log(`shared operands refused in ${sharedMs.toFixed(0)} ms`);
});

test('loading a CSG operation reports its left operand before anything in its right one', () => {
  const bad = { type: 'group', children: [{ type: 'nope' }] };
  const primitive = { type: 'csg-primitive', children: [{ type: 'shape', geometry: { type: 'box' } }] };
  for (const [operation, path, message] of [
    [{ type: 'csg-union', right: bad }, 'scene.children[0].left', /missing/],
    [{ type: 'csg-union', left: { type: 'group' }, right: bad }, 'scene.children[0].left', /expected a csg-primitive/],
    [{ type: 'csg-union', left: primitive, right: bad }, 'scene.children[0].right.children[0].type', /nope/],
  ] as const)
    assert.throws(
      () => loadScene({ children: [operation] }),
      (error: unknown) => error instanceof SceneFileError && error.path === path && message.test(error.message),
      `${JSON.stringify(operation)} should fail at ${path}`,
    );
});
