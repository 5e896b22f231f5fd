import assert from 'node:assert/strict';
import { after, test } from 'node:test';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { OrthographicCamera } from '../src/scene/camera.js';
import { box } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import { Scene } from '../src/scene/scene.js';
import { Shape } from '../src/scene/shape.js';
import { Transform } from '../src/scene/transform.js';
import { renderIdBuffer } from '../src/techniques/picking/id-pass.js';

const device = createHeadlessDevice(64, 64);
after(() => device.dispose());

// 20 × 20 boxes, one per 3 × 3 pixel cell of a 60 × 60 view: 400 instances, so ids
// above 255 test the second byte of the encoding.
const mesh = box({ size: 0.5 });
const cells: Group[] = [];
for (let row = 0; row < 20; row++) {
  for (let column = 0; column < 20; column++) {
    cells.push(new Group([Transform.translate(column - 9.5, row - 9.5, -row * 0.01), new Shape(mesh)]));
  }
}
const scene = new Scene(cells);
const camera = new OrthographicCamera({
  left: -10,
  right: 10,
  bottom: -10,
  top: 10,
  near: 1,
  far: 20,
  position: [0, 0, 10],
  target: [0, 0, 0],
});

test('every one of 400 instances is read back with its depth-first number and its view depth', () => {
  const buffer = renderIdBuffer(device, scene, camera, { width: 60, height: 60 });
  let checked = 0,
    worst = 0;
  for (let row = 0; row < 20; row++) {
    for (let column = 0; column < 20; column++) {
      const p = (row * 3 + 1) * 60 + column * 3 + 1;
      assert.equal(buffer.ids[p], row * 20 + column, `cell (${column}, ${row})`);
      // The box's front face is at z = 0.25 − row · 0.01; the eye at z = 10.
      worst = Math.max(worst, Math.abs(buffer.viewDepth[p]! - (10 - 0.25 + row * 0.01)));
      checked++;
    }
  }
  console.log(
    `id pass: ${checked} cells, ids up to ${Math.max(...buffer.ids)}, worst view depth error ${worst.toExponential(2)}`,
  );
  assert.ok(worst < 1e-5);
  assert.equal(buffer.ids[0], -1, 'the corner is background');
  assert.equal(buffer.viewDepth[0], Infinity);
});

test('renderIdBuffer frees what it made and leaves the render state as it found it', () => {
  const resources = device.resources.count();
  const depth = device.state.depth;
  const current = device.state.current;
  renderIdBuffer(device, scene, camera);
  assert.equal(device.resources.count(), resources);
  assert.equal(device.state.depth, depth);
  assert.deepEqual(device.state.current, current);
});
