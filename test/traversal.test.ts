import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mat4, vec3, type ReadonlyMat4 } from 'gl-matrix';
import {
  BeaconError,
  DirectionalLight,
  Group,
  Material,
  PointLight,
  SceneCycleError,
  Shape,
  Switch,
  Transform,
  box,
  type SceneNode,
} from '../src/scene/index.js';
import { Engine, type ActiveAttribute } from '../src/techniques/core/engine.js';
import { inspect } from '../src/techniques/core/inspection.js';
import type { RenderState, RenderStateChange, RenderStateStack } from '../src/gl/render-state.js';
import { RenderStateStackError } from '../src/gl/render-state.js';

const mesh = box();
const shapeNamed = (name: string, options = {}) => new Shape(mesh, { name, ...options });

/** Traverses and records, per shape name, what the callback extracts. */
function record<T>(root: SceneNode, pick: (engine: Engine, shape: Shape) => T): Map<string, T[]> {
  const seen = new Map<string, T[]>();
  new Engine().traverse(root, {
    shape(shape, engine) {
      const list = seen.get(shape.name) ?? [];
      list.push(pick(engine, shape));
      seen.set(shape.name, list);
    },
  });
  return seen;
}

const materialName = (e: Engine) => e.material?.name;
const lightNames = (e: Engine) => e.poly('light').map((a: ActiveAttribute) => a.attribute.name);

test('an attribute inside a group does not leak to siblings after the group', () => {
  const root = new Group([new Group([new Material({ name: 'inner' }), shapeNamed('inside')]), shapeNamed('after')]);
  const seen = record(root, materialName);
  assert.deepEqual(seen.get('inside'), ['inner']);
  assert.deepEqual(seen.get('after'), [undefined]);
});

test('an attribute affects only the siblings that follow it', () => {
  const root = new Group([shapeNamed('before'), new Material({ name: 'm' }), shapeNamed('after')]);
  const seen = record(root, materialName);
  assert.deepEqual(seen.get('before'), [undefined]);
  assert.deepEqual(seen.get('after'), ['m']);
});

test('a second mono attribute replaces the first; the first is back after the inner group', () => {
  const root = new Group([
    new Material({ name: 'first' }),
    shapeNamed('a'),
    new Group([new Material({ name: 'second' }), shapeNamed('b')]),
    shapeNamed('c'),
  ]);
  const seen = record(root, materialName);
  assert.deepEqual([seen.get('a'), seen.get('b'), seen.get('c')], [['first'], ['second'], ['first']]);
});

test('poly attributes accumulate and form a set', () => {
  const sun = new DirectionalLight({ name: 'sun' });
  const lamp = new PointLight({ name: 'lamp' });
  const root = new Group([sun, new Group([lamp, sun, shapeNamed('lit twice')]), shapeNamed('after')]);
  const seen = record(root, lightNames);
  assert.deepEqual(seen.get('lit twice'), [['sun', 'lamp']]);
  assert.deepEqual(seen.get('after'), [['sun']]);
});

test('a shared group under two transforms is visited twice with different world matrices', () => {
  const shared = new Group([shapeNamed('shared')], { name: 'shared' });
  const root = new Group([
    new Group([Transform.translate(1, 0, 0), shared]),
    new Group([Transform.translate(0, 5, 0), shared]),
  ]);
  const seen = record(root, (e) => [e.worldMatrix[12], e.worldMatrix[13], e.path.length]);
  assert.deepEqual(seen.get('shared'), [
    [1, 0, 4],
    [0, 5, 4],
  ]);
  const inspection = inspect(root);
  assert.equal(inspection.worldMatrices.get(shared)?.length, 2);
  assert.equal(inspection.shapes.length, 2);
  assert.deepEqual(Array.from(inspection.shapes[1]!.bounds.min), [-0.5, 4.5, -0.5]);
});

test('a cycle is rejected at insertion, names both nodes and leaves the group unchanged', () => {
  const a = new Group([], { name: 'a' });
  const b = new Group([], { name: 'b' });
  a.add(b);
  const before = b.version;
  assert.throws(
    () => b.add(shapeNamed('x'), a),
    (error: unknown) => {
      assert.ok(error instanceof SceneCycleError);
      assert.equal(
        error.message,
        'adding Group "a" under Group "b" would create a cycle: Group "b" is inside Group "a"',
      );
      return true;
    },
  );
  assert.equal(b.children.length, 0);
  assert.equal(b.version, before);
  assert.throws(() => a.insert(0, a), /under itself/);
  const deep = new Group([new Group([a])], { name: 'deep' });
  assert.throws(() => b.add(deep), SceneCycleError);
});

test('the traversal guards against a cycle made behind the API', () => {
  const a = new Group([], { name: 'a' });
  (a.children as SceneNode[]).push(a);
  assert.throws(
    () => new Engine().traverse(a, {}),
    (e: unknown) => e instanceof SceneCycleError && /Group "a" contains itself/.test(e.message),
  );
});

test('a Switch visits only its active child and none for -1', () => {
  const sw = new Switch([shapeNamed('zero'), shapeNamed('one')]);
  assert.equal(sw.active, 0);
  sw.active = 1;
  assert.deepEqual([...record(sw, () => 1).keys()], ['one']);
  sw.active = -1;
  assert.equal(record(sw, () => 1).size, 0);
  assert.throws(() => {
    sw.active = 2;
  }, /Switch #\d+\.active: expected integer in \[-1,1\], got 2/);
});

test('shape-local attributes apply to that shape only', () => {
  const local = new Material({ name: 'local' });
  const root = new Group([
    new Material({ name: 'outer' }),
    shapeNamed('own', { attributes: [local] }),
    shapeNamed('next'),
  ]);
  const seen = record(root, materialName);
  assert.deepEqual(seen.get('own'), ['local']);
  assert.deepEqual(seen.get('next'), ['outer']);
  const withShorthand = shapeNamed('s', { material: { diffuse: [1, 0, 0] } });
  assert.deepEqual(withShorthand.material?.diffuse, [1, 0, 0]);
});

test('enter returning false skips a subtree or an attribute', () => {
  const filtered = new Material({ name: 'filtered' });
  const root = new Group([filtered, new Group([shapeNamed('hidden')], { name: 'skip' }), shapeNamed('seen')]);
  const names: string[] = [];
  new Engine().traverse(root, {
    enter: (node) => (node === filtered || node.name === 'skip' ? false : undefined),
    shape: (shape, e) => names.push(`${shape.name}:${e.material?.name}`),
  });
  assert.deepEqual(names, ['seen:undefined']);
});

test('nested transforms compose as parent × child', () => {
  const root = new Group([
    Transform.translate(10, 0, 0),
    Transform.rotate(Math.PI / 2, [0, 0, 1]),
    new Group([Transform.scale(2, 2, 2), shapeNamed('leaf')]),
  ]);
  const [matrix] = record(root, (e) => mat4.clone(e.worldMatrix)).get('leaf')!;
  // Hand computation: p = (1, 0, 0) → scale → (2, 0, 0) → rotate 90° about z → (0, 2, 0) → translate → (10, 2, 0).
  const p = vec3.transformMat4(vec3.create(), [1, 0, 0], matrix!);
  assert.ok(vec3.distance(p, [10, 2, 0]) < 1e-6, `got ${Array.from(p)}`);
  const e = new Engine();
  e.traverse(new Group([Transform.scale(2, 1, 1), shapeNamed('n')]), {
    shape: (_s, engine) => {
      const n = engine.normalMatrix();
      assert.ok(Math.abs(n[0]! - 0.5) < 1e-7 && Math.abs(n[4]! - 1) < 1e-7);
    },
  });
});

test('a beacon gives the light its frame; scope stays where the light stands', () => {
  const beacon = Transform.translate(0, 10, 0, { name: 'beacon' });
  const lamp = new PointLight({ name: 'lamp', position: [1, 0, 0], beacon });
  const root = new Group([
    new Group([Transform.translate(5, 0, 0), lamp, shapeNamed('lit')]),
    new Group([beacon]),
    shapeNamed('unlit'),
  ]);
  const inspection = inspect(root);
  assert.equal(inspection.lights.length, 1);
  assert.deepEqual(Array.from(inspection.lights[0]!.worldPosition!), [1, 10, 0]);
  const seen = record(root, lightNames);
  assert.deepEqual(seen.get('lit'), [['lamp']]);
  assert.deepEqual(seen.get('unlit'), [[]]);
  const where: ReadonlyMat4 = mat4.create();
  assert.equal(inspection.lightFrame(lamp, where)[13], 10);
});

test('a beacon reached twice or not at all is an error naming light and beacon', () => {
  const beacon = new Group([], { name: 'b' });
  const sun = new DirectionalLight({ name: 'sun', beacon });
  assert.throws(
    () => inspect(new Group([sun, beacon, beacon])),
    (e: unknown) => e instanceof BeaconError && /DirectionalLight "sun".*Group "b".*reached 2 times/.test(e.message),
  );
  assert.throws(() => inspect(new Group([sun])), /DirectionalLight "sun".*Group "b", which is not reached/);
});

test('deepVersion changes when anything reachable changes, and only then', () => {
  const material = new Material();
  const leaf = new Shape(box(), { attributes: [material] });
  const inner = new Group([leaf]);
  const root = new Group([inner]);
  let last = root.deepVersion();
  const changed = (what: string, change: () => void) => {
    change();
    assert.notEqual(root.deepVersion(), last, what);
    last = root.deepVersion();
  };
  assert.equal(root.deepVersion(), last);
  changed('material', () => {
    material.alpha = 0.5;
  });
  changed('mesh', () => leaf.geometry.markChanged());
  changed('removal', () => inner.remove(leaf));
  changed('re-add', () => inner.add(leaf));
  changed('name', () => {
    leaf.name = 'x';
  });
  const unrelated = new Material();
  unrelated.alpha = 0.3;
  assert.equal(root.deepVersion(), last);
});

class RecordingStack implements RenderStateStack {
  depth = 0;
  push(_change: RenderStateChange): void {
    this.depth++;
  }
  pop(): void {
    this.depth--;
  }
  get current(): RenderState {
    throw new Error('not needed');
  }
}

test('render-state pushes must balance within a traversal', () => {
  const stack = new RecordingStack();
  const engine = new Engine({ stateStack: stack });
  engine.traverse(new Group([shapeNamed('s')]), {
    shape: (_s, e) => {
      e.pushState({ depth: { func: 'always' } });
      e.popState();
    },
  });
  assert.throws(
    () =>
      engine.traverse(new Group([shapeNamed('s')]), {
        shape: (_s, e) => e.pushState({ depth: { func: 'always' } }),
      }),
    RenderStateStackError,
  );
  assert.equal(stack.depth, 0, 'leaked states are restored');
  assert.throws(() => new Engine().pushState({}), /no render-state stack/);
});

test('a nested traversal from a visitor starts from the current state and restores it', () => {
  const inner = new Group([shapeNamed('inner')], { name: 'inner' });
  const root = new Group([new Material({ name: 'm' }), Transform.translate(1, 2, 3), inner, shapeNamed('after')]);
  const names: string[] = [];
  new Engine().traverse(root, {
    enter(node, e) {
      if (node !== inner) return;
      for (let i = 0; i < 2; i++)
        e.traverse(inner, {
          shape: (s, e2) => names.push(`${s.name}:${e2.material?.name}:${e2.worldMatrix[12]}:${e2.path.length}`),
        });
      return false;
    },
    shape: (s, e) => names.push(`${s.name}:${e.worldMatrix[12]}`),
  });
  assert.deepEqual(names, ['inner:m:1:3', 'inner:m:1:3', 'after:1']);
});
