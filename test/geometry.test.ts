import { test } from 'node:test';
import assert from 'node:assert/strict';
import { vec3 } from 'gl-matrix';
import { Facet, GeometryError, Mesh, box, cone, cylinder, plane, sphere, torus } from '../src/scene/index.js';

const closedGenerators = {
  box: () => box({ width: 2, height: 1, depth: 0.5 }),
  sphere: () => sphere({ radius: 1, widthSegments: 12, heightSegments: 7 }),
  cylinder: () => cylinder({ radius: 0.5, height: 2, radialSegments: 9 }),
  cone: () => cone({ radius: 0.5, height: 1, radialSegments: 7 }),
  torus: () => torus({ radius: 1, tube: 0.25, radialSegments: 8, tubularSegments: 13 }),
  'default sphere': () => sphere(),
  'default torus': () => torus(),
};

// Tessellation makes the meshes a little smaller than the solids they approximate.
const analyticVolume: Record<string, number> = {
  box: 2 * 1 * 0.5,
  sphere: (4 / 3) * Math.PI,
  cylinder: Math.PI * 0.25 * 2,
  cone: (Math.PI * 0.25 * 1) / 3,
  torus: 2 * Math.PI * Math.PI * 1 * 0.25 * 0.25,
  'default sphere': (4 / 3) * Math.PI * 0.5 ** 3,
  'default torus': 2 * Math.PI * Math.PI * 0.35 * 0.15 * 0.15,
};

const vertex = (array: Float32Array, i: number, size = 3) =>
  Array.from(array.subarray(size * i, size * i + 3)) as [number, number, number];

for (const [name, make] of Object.entries(closedGenerators)) {
  test(`${name} is closed and consistently oriented`, () => {
    const t = make().topology();
    assert.deepEqual(
      { closed: t.closed, open: t.openEdges, nonManifold: t.nonManifoldEdges, inconsistent: t.inconsistentEdges },
      { closed: true, open: 0, nonManifold: 0, inconsistent: 0 },
    );
  });

  test(`${name} has no zero-area triangles, and each faces where its vertex normals point`, () => {
    const mesh = make();
    const p = mesh.positions,
      n = mesh.normals!;
    const e1 = vec3.create(),
      e2 = vec3.create(),
      face = vec3.create();
    for (let t = 0; t < mesh.triangleCount; t++) {
      const [a, b, c] = [0, 1, 2].map((k) => mesh.vertexIndex(3 * t + k));
      vec3.sub(e1, vertex(p, b!), vertex(p, a!));
      vec3.sub(e2, vertex(p, c!), vertex(p, a!));
      vec3.cross(face, e1, e2);
      assert.ok(vec3.length(face) > 1e-6, `triangle ${t} has zero area`);
      const average = vec3.add(vec3.create(), vec3.add(vec3.create(), vertex(n, a!), vertex(n, b!)), vertex(n, c!));
      assert.ok(vec3.dot(face, average) > 0, `triangle ${t} winds clockwise seen from outside`);
    }
    assert.equal(mesh.topology().degenerateTriangles, 0);
  });

  test(`${name} encloses a positive volume (faces wind outwards), close to the analytic one`, () => {
    // Divergence theorem: V = Σ (a · (b × c)) / 6 over CCW-outward triangles.
    const mesh = make();
    const p = mesh.positions;
    let volume = 0;
    for (let t = 0; t < mesh.triangleCount; t++) {
      const [a, b, c] = [0, 1, 2].map((k) => vertex(p, mesh.vertexIndex(3 * t + k)));
      volume += vec3.dot(a!, vec3.cross(vec3.create(), b!, c!)) / 6;
    }
    const expected = analyticVolume[name]!;
    console.log(`${name}: mesh volume ${volume.toFixed(4)}, analytic ${expected.toFixed(4)}`);
    assert.ok(volume > 0, `${name} is inside out (volume ${volume})`);
    assert.ok(Math.abs(volume - expected) / expected < 0.25, `${name}: volume ${volume} is far from ${expected}`);
  });

  test(`${name} has unit normals and unit tangents orthogonal to them`, () => {
    const mesh = make();
    const n = mesh.normals!,
      t = mesh.tangents!;
    for (let v = 0; v < mesh.vertexCount; v++) {
      const normal = vertex(n, v),
        tangent = vertex(t, v, 4);
      assert.ok(Math.abs(vec3.length(normal) - 1) < 1e-5, `normal ${v}`);
      assert.ok(Math.abs(vec3.length(tangent) - 1) < 1e-5, `tangent ${v}`);
      assert.ok(Math.abs(vec3.dot(normal, tangent)) < 1e-5, `tangent ${v} not orthogonal`);
      assert.ok(Math.abs(t[4 * v + 3]!) === 1, `handedness ${v}`);
    }
  });
}

for (const [name, mesh] of Object.entries({ sphere: sphere(), box: box() })) {
  test(`${name} normals point outwards from the centre`, () => {
    for (let v = 0; v < mesh.vertexCount; v++) {
      assert.ok(vec3.dot(vertex(mesh.normals!, v), vertex(mesh.positions, v)) > 0, `vertex ${v}`);
    }
  });
}

test('an uncapped cylinder and a plane are open', () => {
  const tube = cylinder({ radialSegments: 8, capped: false }).topology();
  assert.equal(tube.closed, false);
  assert.equal(tube.openEdges, 16);
  const p = plane({ widthSegments: 2, heightSegments: 3 }).topology();
  assert.equal(p.closed, false);
  assert.equal(p.openEdges, 2 * (2 + 3));
});

test('bounds match the requested sizes', () => {
  const b = box({ width: 2, height: 4, depth: 6 }).bounds;
  assert.deepEqual(
    [Array.from(b.min), Array.from(b.max)],
    [
      [-1, -2, -3],
      [1, 2, 3],
    ],
  );
  const s = sphere({ radius: 2 }).bounds;
  assert.ok(Math.abs(s.max[1] - 2) < 1e-6 && Math.abs(s.min[1] + 2) < 1e-6);
  const c = cone({ radius: 1, height: 3 }).bounds;
  assert.ok(Math.abs(c.max[1] - 1.5) < 1e-6 && Math.abs(c.min[1] + 1.5) < 1e-6 && Math.abs(c.max[0] - 1) < 1e-6);
  const t = torus({ radius: 1, tube: 0.25 }).bounds;
  assert.ok(Math.abs(t.max[0] - 1.25) < 1e-6 && Math.abs(t.max[1] - 0.25) < 1e-6);
});

test('flipping one triangle makes a closed mesh inconsistent', () => {
  const mesh = box();
  const i = mesh.indices!;
  [i[0], i[1]] = [i[1]!, i[0]!];
  mesh.markChanged();
  const t = mesh.topology();
  assert.equal(t.closed, false);
  assert.equal(t.inconsistentEdges, 3);
});

test('NaN, bad lengths and out-of-range indices are rejected naming the mesh', () => {
  const positions = new Float32Array(18 * 3);
  positions[17 * 3 + 1] = NaN;
  assert.throws(
    () => new Mesh({ positions, name: 'x' }),
    (e: unknown) => e instanceof GeometryError && e.message === 'mesh "x": position 17 is NaN',
  );
  assert.throws(
    () => new Mesh({ positions: [0, 0, 0, 1, 0, 0, 0, 1, 0], indices: [0, 1, 3], name: 'y' }),
    /^GeometryError: mesh "y": index 2 is 3, out of range for 3 vertices$/,
  );
  assert.throws(
    () => new Mesh({ positions: [0, 0, 0, 1, 0, 0, 0, 1, 0], indices: [0, 1], name: 'z' }),
    /mesh "z": 2 indices/,
  );
  assert.throws(
    () => new Mesh({ positions: [0, 0, 0, 1, 0, 0, 0, 1, 0], normals: [0, 0, 1], name: 'w' }),
    /mesh "w": normals has 3 values; expected 3 per vertex \(9 for 3 vertices\)/,
  );
  assert.throws(() => new Mesh({ positions: [0, 0, 0, 1, 0, 0, 0, 1, Infinity] }), /mesh #\d+: position 2 is Infinity/);
  const edited = box({ name: 'edited' });
  edited.positions[4] = NaN;
  assert.throws(() => edited.markChanged(), /mesh "edited": position 1 is NaN/);
});

test('generator options are validated', () => {
  assert.throws(
    () => sphere({ radius: -1 }),
    /^InvalidValueError: sphere\.radius: expected positive finite number, got -1$/,
  );
  assert.throws(() => torus({ radius: 1, tube: 2 }), /torus\.tube/);
  assert.throws(() => cylinder({ radialSegments: 2 }), /cylinder\.radialSegments: expected integer in \[3,/);
});

test('a facet exposes its plane with the normal on the front side', () => {
  const wall = plane({ width: 2, height: 3 });
  assert.ok(wall instanceof Facet);
  assert.deepEqual(wall.plane, [0, 0, 1, 0]);
  const tilted = new Facet({ positions: [0, 0, 1, 1, 0, 1, 0, 1, 1], name: 'tilted' });
  assert.deepEqual(tilted.plane, [0, 0, 1, -1]);
  const back = new Facet({ positions: [0, 0, 1, 0, 1, 1, 1, 0, 1] });
  assert.deepEqual(back.plane, [0, 0, -1, 1]);
});

test('a non-planar facet is rejected naming it', () => {
  assert.throws(
    () => new Facet({ positions: [0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0.5], indices: [0, 1, 2, 0, 2, 3], name: 'bent' }),
    (e: unknown) => e instanceof GeometryError && /^facet "bent": vertex \d is .* off the plane/.test(e.message),
  );
  assert.throws(
    () =>
      new Facet({
        positions: [0, 0, 0, 1, 0, 0, 0, 1, 0, 2, 0, 0, 2.5, 0, 0, 2, 0.5, 0],
        indices: [0, 1, 2, 3, 5, 4],
        name: 'folded',
      }),
    /facet "folded": triangle 1 faces the other way/,
  );
});

test('computeNormals is area-weighted and computeTangents follows u', () => {
  // Two triangles sharing vertex 0: a big one facing +z, a small one facing +x.
  const mesh = new Mesh({
    positions: [0, 0, 0, 10, 0, 0, 0, 10, 0, 0, 0, -0.1, 0, 0.1, 0],
    uvs: [0, 0, 1, 0, 0, 1, 0, 0, 0, 1],
    indices: [0, 1, 2, 0, 3, 4],
  }).computeNormals();
  const n0 = vertex(mesh.normals!, 0);
  assert.ok(n0[2] > 0.99 && n0[0] > 0, `got ${n0}`);
  mesh.computeTangents();
  assert.deepEqual(vertex(mesh.tangents!, 1, 4), [1, 0, 0]);
  assert.equal(mesh.tangents![4 * 1 + 3], 1);
});
