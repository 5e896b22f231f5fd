/**
 * glTF import of skins and morph targets, from a small file made in the test with
 * @gltf-transform/core: the skinned bar of helpers/skinned-bar.ts (8 influences, so
 * JOINTS_1/WEIGHTS_1 too) hung from a joint chain under a non-joint node, with two
 * morph targets and mesh and node `weights`. The imported shape, posed through the
 * imported joints' Transforms, renders the ids and depths of the same mesh posed on
 * the CPU where glTF puts it (the joints' ancestor's frame; the skinned node's own
 * transform ignored).
 */
import assert from 'node:assert/strict';
import { after, test } from 'node:test';
import { Document, WebIO } from '@gltf-transform/core';
import { mat4 } from 'gl-matrix';
import { loadGLTF } from '../src/gltf-node.js';
import { AnimationPlayer } from '../src/scene/animation-player.js';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { posedMesh } from '../src/scene/deformation.js';
import { Group } from '../src/scene/group.js';
import { Scene } from '../src/scene/scene.js';
import { Shape } from '../src/scene/shape.js';
import { Transform } from '../src/scene/transform.js';
import { renderIdBuffer } from '../src/techniques/picking/id-pass.js';
import { BAR, barMorphTargets, skinnedBar } from './helpers/skinned-bar.js';

const device = createHeadlessDevice(64, 64);
after(() => device.dispose());
const size = 192;
const camera = new PerspectiveCamera({ fovY: 0.9, near: 0.5, far: 40, position: [2.2, 3, 7.5], target: [0.2, 2.5, 0] });

/** The bar as a glTF file: nodes root → armature → j0 → … → j7, and a skinned node "body" far away. */
async function barFile(animate = false): Promise<Uint8Array> {
  const source = skinnedBar(8);
  const doc = new Document();
  const buffer = doc.createBuffer();
  const accessor = (type: 'SCALAR' | 'VEC3' | 'VEC4' | 'MAT4', array: Float32Array | Uint16Array) =>
    doc.createAccessor().setType(type).setBuffer(buffer).setArray(array);
  const skin = source.skin!;
  const count = source.vertexCount;
  const half = (array: ArrayLike<number>, set: number, make: (n: number) => Float32Array | Uint16Array) => {
    const out = make(4 * count);
    for (let v = 0; v < count; v++) for (let k = 0; k < 4; k++) out[4 * v + k] = array[8 * v + 4 * set + k]!;
    return out;
  };
  const targets = barMorphTargets([...source.positions]);
  const primitive = doc
    .createPrimitive()
    .setAttribute('POSITION', accessor('VEC3', source.positions))
    .setAttribute('NORMAL', accessor('VEC3', source.normals!))
    .setAttribute(
      'JOINTS_0',
      accessor(
        'VEC4',
        half(skin.joints, 0, (n) => new Uint16Array(n)),
      ),
    )
    .setAttribute(
      'WEIGHTS_0',
      accessor(
        'VEC4',
        half(skin.weights, 0, (n) => new Float32Array(n)),
      ),
    )
    .setAttribute(
      'JOINTS_1',
      accessor(
        'VEC4',
        half(skin.joints, 1, (n) => new Uint16Array(n)),
      ),
    )
    .setAttribute(
      'WEIGHTS_1',
      accessor(
        'VEC4',
        half(skin.weights, 1, (n) => new Float32Array(n)),
      ),
    )
    .setIndices(accessor('SCALAR', Uint16Array.from(source.indices!)));
  for (const t of targets)
    primitive.addTarget(
      doc.createPrimitiveTarget().setAttribute('POSITION', accessor('VEC3', Float32Array.from(t.positions))),
    );
  const mesh = doc.createMesh('bar').addPrimitive(primitive).setWeights([0.5, 0]);
  const spacing = BAR.length / BAR.joints;
  const joints = Array.from({ length: BAR.joints }, (_, j) =>
    doc.createNode(`j${j}`).setTranslation([0, j === 0 ? 0 : spacing, 0]),
  );
  for (let j = 1; j < joints.length; j++) joints[j - 1]!.addChild(joints[j]!);
  const inverse = new Float32Array(16 * BAR.joints);
  for (let j = 0; j < BAR.joints; j++) inverse.set(mat4.fromTranslation(mat4.create(), [0, -j * spacing, 0]), 16 * j);
  const gltfSkin = doc.createSkin('rig').setInverseBindMatrices(accessor('MAT4', inverse));
  for (const j of joints) gltfSkin.addJoint(j);
  const armature = doc.createNode('armature').setTranslation([0, 0.5, 0]).addChild(joints[0]!);
  const root = doc.createNode('root').setTranslation([1, 0, 0]).addChild(armature);
  const body = doc.createNode('body').setMesh(mesh).setSkin(gltfSkin).setTranslation([100, 0, 0]).setWeights([1, 0.25]);
  doc.createScene('scene').addChild(root).addChild(body);
  if (animate) {
    // "bend": every joint turns 0 → 0.4 rad about z, and the body's weights go [1, 0.25] → [0, 1], over 2 s.
    const times = accessor('SCALAR', Float32Array.from([0, 2]));
    const bend = doc.createAnimation('bend');
    const sampler = (output: Float32Array) =>
      doc
        .createAnimationSampler()
        .setInput(times)
        .setOutput(accessor(output.length === 8 ? 'VEC4' : 'SCALAR', output));
    const turn = sampler(Float32Array.from([0, 0, 0, 1, 0, 0, Math.sin(0.2), Math.cos(0.2)]));
    bend.addSampler(turn);
    for (const joint of joints)
      bend.addChannel(doc.createAnimationChannel().setTargetNode(joint).setTargetPath('rotation').setSampler(turn));
    const weights = sampler(Float32Array.from([1, 0.25, 0, 1]));
    bend.addSampler(weights);
    bend.addChannel(doc.createAnimationChannel().setTargetNode(body).setTargetPath('weights').setSampler(weights));
  }
  return new WebIO().writeBinary(doc);
}

test('a glTF skin and morph targets are imported and posed through the joints’ Transforms like the CPU pose', async () => {
  const model = await loadGLTF(await barFile());
  assert.ok(
    !model.warnings.some((w) => /skin|morph|JOINTS|WEIGHTS/.test(w)),
    `warnings about what is now imported: ${model.warnings.join('; ')}`,
  );
  const shape = model.shapes.find((s) => s.name === 'body')!;
  const skeleton = shape.skeleton;
  assert.ok(skeleton, 'the skinned node has no skeleton');
  assert.equal(skeleton.joints.length, BAR.joints);
  assert.equal(shape.geometry.skin?.influences, 8);
  assert.deepEqual([...shape.geometry.defaultMorphWeights], [0.5, 0], "the mesh's weights are its default");
  assert.deepEqual([...shape.morphWeights], [1, 0.25], "the node's weights override the mesh's");
  // The joints are the nodes' own Transforms: posing them is what an animation does.
  const nodeIndex = (name: string) => model.nodes.findIndex((g) => g?.name === name);
  for (let j = 0; j < BAR.joints; j++) {
    const transform = model.transforms[nodeIndex(`j${j}`)]!;
    assert.equal(skeleton.joints[j], transform, `joint ${j} is not node j${j}'s Transform`);
    const m = mat4.fromTranslation(new Float64Array(16), [0, j === 0 ? 0 : BAR.length / BAR.joints, 0]);
    mat4.rotateZ(m, m, 0.2);
    transform.matrix = m;
  }
  const gpu = renderIdBuffer(device, new Scene([model.root]), camera, { width: size, height: size });
  // glTF: the skinned vertices are in the joints' ancestor's frame (root × armature); the body's transform is ignored.
  const reference = new Group([
    Transform.translate(1, 0.5, 0),
    new Shape(posedMesh(shape.geometry, skeleton, shape.morphWeights)),
  ]);
  const cpu = renderIdBuffer(device, new Scene([reference]), camera, { width: size, height: size });
  let covered = 0,
    differ = 0,
    worst = 0;
  for (let p = 0; p < gpu.ids.length; p++) {
    const a = gpu.ids[p]! >= 0,
      b = cpu.ids[p]! >= 0;
    if (a || b) covered++;
    if (a !== b) differ++;
    else if (a) worst = Math.max(worst, Math.abs(gpu.viewDepth[p]! - cpu.viewDepth[p]!));
  }
  console.log(
    `glTF skin (8 influences) + 2 morph targets: ${differ} of ${covered} covered pixels differ in coverage, worst view depth difference ${worst.toExponential(2)}`,
  );
  assert.ok(covered > 2000, `only ${covered} pixels covered`);
  assert.ok(differ <= 0.005 * covered, `${differ} pixels differ`);
  assert.ok(worst < 1e-3, `view depth differs by ${worst}`);
});

test('a glTF animation poses the imported skin through its joints and plays its morph weights', async () => {
  const model = await loadGLTF(await barFile(true));
  assert.ok(!model.warnings.some((w) => /not imported/.test(w)), `warnings: ${model.warnings.join('; ')}`);
  const [clip] = model.animations;
  assert.ok(clip, 'the animation is imported');
  const shape = model.shapes.find((s) => s.name === 'body')!;
  const player = new AnimationPlayer();
  player.action(clip, { loop: 'once' }).play();
  player.time = 1;
  // Halfway: weights lerped, each joint turned 0.2 rad (slerp halfway).
  const weights = [...shape.morphWeights];
  assert.ok(Math.abs(weights[0]! - 0.5) < 1e-6 && Math.abs(weights[1]! - 0.625) < 1e-6, `weights ${weights}`);
  const joint = shape.skeleton!.joints[3]!.matrix;
  assert.ok(Math.abs(Math.atan2(joint[1]!, joint[0]!) - 0.2) < 1e-6, 'joint 3 is turned 0.2 rad');
  const gpu = renderIdBuffer(device, new Scene([model.root]), camera, { width: size, height: size });
  const cpu = renderIdBuffer(
    device,
    new Scene([
      new Group([
        Transform.translate(1, 0.5, 0),
        new Shape(posedMesh(shape.geometry, shape.skeleton!, shape.morphWeights)),
      ]),
    ]),
    camera,
    { width: size, height: size },
  );
  const rest = renderIdBuffer(
    device,
    new Scene([new Group([Transform.translate(1, 0.5, 0), new Shape(shape.geometry)])]),
    camera,
    { width: size, height: size },
  );
  const coverageDiffers = (a: { ids: Int32Array }, b: { ids: Int32Array }) =>
    a.ids.reduce((n, id, p) => n + (id >= 0 !== b.ids[p]! >= 0 ? 1 : 0), 0);
  const off = coverageDiffers(gpu, cpu),
    fromRest = coverageDiffers(gpu, rest);
  console.log(`animated glTF skin at 1 s: ${off} px differ from the CPU pose, ${fromRest} from the rest pose`);
  assert.ok(fromRest > 500, 'the animation moves the bar');
  assert.ok(off <= 0.005 * gpu.ids.length, `${off} px differ from the CPU pose`);
});
