/**
 * glTF LINES, LINE_STRIP, LINE_LOOP and POINTS, drawn unlit as three.js draws them, on
 * hand-built files. The rendered image is compared with a CPU rasterisation of the same
 * segments and points: a 1-px band around each ideal segment (every lit pixel's centre
 * lies within 1 px of a segment and has its colour; every point of a segment, 1 px from
 * its ends, has a lit pixel among the 3 × 3 around it), and points exactly. Also: a line
 * in a stencil mirror against the mirrored line drawn directly, a line cut by the near
 * plane, vertex colours, blending, scene files, and each refused combination.
 */
import assert from 'node:assert/strict';
import { after, describe, test } from 'node:test';
import { Document, WebIO } from '@gltf-transform/core';
import { mat4, vec4 } from 'gl-matrix';
import { PNG } from 'pngjs';
import { loadGLTF } from '../src/gltf-node.js';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { type Camera, OrthographicCamera, PerspectiveCamera } from '../src/scene/camera.js';
import { linearToSrgb, srgbToLinear } from '../src/scene/color.js';
import { CSGPrimitive, CSGSubtraction } from '../src/scene/csg.js';
import { GeometryError } from '../src/scene/errors.js';
import { Facet } from '../src/scene/facet.js';
import { box, plane } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import { Halo } from '../src/scene/halo.js';
import { DirectionalLight } from '../src/scene/light.js';
import { Material } from '../src/scene/material.js';
import { Mesh } from '../src/scene/mesh.js';
import { EnvironmentMirror, Mirrored, PlanarMirror } from '../src/scene/mirror.js';
import { EdgeEnhancement } from '../src/scene/npr-shading.js';
import { PBRShading } from '../src/scene/pbr-shading.js';
import { Scene } from '../src/scene/scene.js';
import { loadScene, saveScene } from '../src/scene/scene-file.js';
import { ShadowCasting, Shadowed } from '../src/scene/shadow.js';
import { Shape } from '../src/scene/shape.js';
import { Silhouette } from '../src/scene/silhouette.js';
import { TextureEdges } from '../src/scene/texture-edges.js';
import { Transform } from '../src/scene/transform.js';
import { Renderer } from '../src/renderer.js';
import { squarePoint, squareView } from './helpers/square-view.js';

const size = 64;
const device = createHeadlessDevice(size, size);
after(() => device.dispose());
const io = new WebIO();

type Rgb = readonly [number, number, number];
type Xy = readonly [number, number];

/** A glTF primitive to build: its mode, positions (xyz), optional indices and linear RGBA vertex colours, base colour. */
interface PrimitiveSpec {
  mode: 0 | 1 | 2 | 3;
  positions: number[];
  indices?: number[];
  colors?: number[];
  base: readonly [number, number, number, number];
  blend?: boolean;
}

async function linesFile(specs: PrimitiveSpec[], materials: 'pbr' | 'blinn-phong' = 'pbr') {
  const doc = new Document();
  const buffer = doc.createBuffer();
  const accessor = (type: 'VEC3' | 'VEC4' | 'SCALAR', array: Float32Array | Uint16Array) =>
    doc.createAccessor().setType(type).setBuffer(buffer).setArray(array);
  const mesh = doc.createMesh('wires');
  specs.forEach((spec, i) => {
    const material = doc
      .createMaterial(`paint ${i}`)
      .setBaseColorFactor([...spec.base])
      .setAlphaMode(spec.blend ? 'BLEND' : 'OPAQUE');
    const prim = doc
      .createPrimitive()
      .setMode(spec.mode)
      .setAttribute('POSITION', accessor('VEC3', new Float32Array(spec.positions)))
      .setMaterial(material);
    if (spec.indices) prim.setIndices(accessor('SCALAR', new Uint16Array(spec.indices)));
    if (spec.colors) prim.setAttribute('COLOR_0', accessor('VEC4', new Float32Array(spec.colors)));
    mesh.addPrimitive(prim);
  });
  doc.createScene('s').addChild(doc.createNode('wires').setMesh(mesh));
  const { json, resources } = await io.writeJSON(doc);
  return loadGLTF(json as unknown as Record<string, unknown>, { resources, materials });
}

/** Window coordinates (pixels, y up) of world point `p` seen by `camera` at size². */
function project(camera: Camera, p: readonly number[]): Xy {
  const clip = vec4.transformMat4(
    vec4.create(),
    vec4.fromValues(p[0]!, p[1]!, p[2]!, 1),
    mat4.multiply(mat4.create(), camera.projectionMatrix(1), camera.viewMatrix()),
  );
  return [((clip[0]! / clip[3]! + 1) / 2) * size, ((clip[1]! / clip[3]! + 1) / 2) * size];
}

/** sRGB bytes a linear colour is written as. */
function bytes(linear: Rgb): Rgb {
  return linear.map((c) => 255 * linearToSrgb(c)) as unknown as Rgb;
}

function segmentDistance(q: Xy, a: Xy, b: Xy): number {
  const dx = b[0] - a[0],
    dy = b[1] - a[1];
  const t = Math.max(0, Math.min(1, ((q[0] - a[0]) * dx + (q[1] - a[1]) * dy) / (dx * dx + dy * dy || 1)));
  return Math.hypot(q[0] - a[0] - t * dx, q[1] - a[1] - t * dy);
}

interface Band {
  lit: number;
  /** Lit pixels farther than 1 px from every segment and point. */
  stray: number;
  /** Segment samples without a lit pixel among the 3 × 3 around them. */
  missing: number;
  /** Lit pixels of another colour than the nearest segment's, by more than `tolerance`. */
  wrongColour: number;
  worstColour: number;
}

/**
 * Compares `pixels` (RGBA, bottom row first, black background) with segments and
 * points in window coordinates, each with the sRGB bytes it must show.
 */
function compareBand(
  pixels: Uint8Array,
  segments: readonly { a: Xy; b: Xy; color: Rgb }[],
  points: readonly { at: Xy; color: Rgb }[] = [],
  tolerance = 2,
): Band {
  const lit = (x: number, y: number) =>
    x >= 0 &&
    y >= 0 &&
    x < size &&
    y < size &&
    pixels[4 * (y * size + x)]! + pixels[4 * (y * size + x) + 1]! + pixels[4 * (y * size + x) + 2]! > 0;
  const result: Band = { lit: 0, stray: 0, missing: 0, wrongColour: 0, worstColour: 0 };
  for (let y = 0; y < size; y++)
    for (let x = 0; x < size; x++) {
      if (!lit(x, y)) continue;
      result.lit++;
      const centre: Xy = [x + 0.5, y + 0.5];
      let best = Infinity;
      let color: Rgb = [0, 0, 0];
      for (const s of segments) {
        const d = segmentDistance(centre, s.a, s.b);
        if (d < best) [best, color] = [d, s.color];
      }
      for (const p of points) {
        const d = Math.max(Math.abs(centre[0] - p.at[0]), Math.abs(centre[1] - p.at[1]));
        if (d < best) [best, color] = [d, p.color];
      }
      if (best > 1) result.stray++;
      let off = 0;
      for (let c = 0; c < 3; c++) off = Math.max(off, Math.abs(pixels[4 * (y * size + x) + c]! - color[c]!));
      result.worstColour = Math.max(result.worstColour, off);
      if (off > tolerance) result.wrongColour++;
    }
  for (const s of segments) {
    const length = Math.hypot(s.b[0] - s.a[0], s.b[1] - s.a[1]);
    for (let d = 1; d <= length - 1; d += 0.5) {
      const q: Xy = [s.a[0] + ((s.b[0] - s.a[0]) * d) / length, s.a[1] + ((s.b[1] - s.a[1]) * d) / length];
      if (q[0] < 0 || q[1] < 0 || q[0] >= size || q[1] >= size) continue;
      let found = false;
      for (let dy = -1; dy <= 1 && !found; dy++)
        for (let dx = -1; dx <= 1 && !found; dx++) found = lit(Math.floor(q[0]) + dx, Math.floor(q[1]) + dy);
      if (!found) result.missing++;
    }
  }
  for (const p of points) if (!lit(Math.floor(p.at[0]), Math.floor(p.at[1]))) result.missing++;
  return result;
}

function assertBand(what: string, band: Band): void {
  console.log(
    `${what}: ${band.lit} lit px; ${band.stray} outside the 1-px band, ${band.missing} segment samples uncovered, ${band.wrongColour} of another colour (worst ${band.worstColour.toFixed(1)}/255)`,
  );
  assert.ok(band.lit > 0, `${what}: nothing drawn`);
  assert.equal(band.stray, 0, `${what}: pixels outside the band`);
  assert.equal(band.missing, 0, `${what}: parts of segments not drawn`);
  assert.equal(band.wrongColour, 0, `${what}: pixels of another colour`);
}

/** World units per pixel of `camera2d`: the square −1…1 spans the 64 px. */
const camera2d = squareView();
/** The world point at window position (x, y) of camera2d. */
const at = (x: number, y: number): number[] => squarePoint(size, x, y);
const red: Rgb = [0.8, 0.1, 0.1];
const green: Rgb = [0.1, 0.7, 0.1];
const blue: Rgb = [0.15, 0.2, 0.9];
const yellow: Rgb = [0.9, 0.8, 0.1];

describe('glTF lines and points drawn against a CPU rasterisation', () => {
  test('LINES, LINE_STRIP, LINE_LOOP and POINTS: every pixel in a 1-px band of its segment, in its colour', async () => {
    const lines = [at(4, 60.3), at(28, 44.7), at(6, 40.2), at(29.5, 58.1)];
    const strip = [at(36, 60), at(60, 52.4), at(38.2, 38)];
    const loop = [at(6, 6.5), at(28.3, 10), at(16, 30.6)];
    const points = [at(40.5, 10.5), at(50.5, 20.5), at(58.5, 6.5)];
    const model = await linesFile([
      { mode: 1, positions: lines.flat(), base: [...red, 1] },
      { mode: 3, positions: strip.flat(), base: [...green, 1] },
      // Indexed, so the loop's closing segment comes from the indices.
      { mode: 2, positions: loop.flat(), indices: [0, 1, 2], base: [...blue, 1] },
      { mode: 0, positions: points.flat(), base: [...yellow, 1] },
    ]);
    assert.deepEqual(model.warnings, []);
    assert.deepEqual(
      model.shapes.map((s) => s.geometry.primitive),
      ['lines', 'lines', 'lines', 'points'],
    );
    // The strip has 2 segments, the loop 3 (closed), the points stay 3 points.
    assert.deepEqual(
      model.shapes.map((s) => s.geometry.elementCount),
      [4, 4, 6, 3],
    );
    const renderer = new Renderer(device);
    try {
      // A light changes nothing: lines and points are unlit.
      renderer.render(new Scene([new DirectionalLight({ direction: [0, 0, -1], intensity: 3 }), model.root]), camera2d);
      const pixels = device.readPixels();
      const w = (p: number[]) => project(camera2d, p);
      const segments = [
        { a: w(lines[0]!), b: w(lines[1]!), color: bytes(red) },
        { a: w(lines[2]!), b: w(lines[3]!), color: bytes(red) },
        { a: w(strip[0]!), b: w(strip[1]!), color: bytes(green) },
        { a: w(strip[1]!), b: w(strip[2]!), color: bytes(green) },
        { a: w(loop[0]!), b: w(loop[1]!), color: bytes(blue) },
        { a: w(loop[1]!), b: w(loop[2]!), color: bytes(blue) },
        { a: w(loop[2]!), b: w(loop[0]!), color: bytes(blue) },
      ];
      assertBand(
        'four modes',
        compareBand(
          pixels,
          segments,
          points.map((p) => ({ at: w(p), color: bytes(yellow) })),
        ),
      );
      // The strip is open: nothing near the segment that would close it, in the middle of that gap.
      const gap = [(36 + 38.2) / 2, (60 + 38) / 2];
      const closed = compareBand(pixels, [
        { a: [gap[0]! - 0.5, gap[1]! - 4], b: [gap[0]! + 0.5, gap[1]! + 4], color: bytes(green) },
      ]);
      assert.ok(closed.missing > 0, 'the strip was drawn closed');
      // A 1-px point is the one pixel its centre is in.
      for (const p of points) {
        const [x, y] = w(p).map(Math.floor) as [number, number];
        let around = 0;
        for (let dy = -1; dy <= 1; dy++)
          for (let dx = -1; dx <= 1; dx++) if (pixels[4 * ((y + dy) * size + x + dx)]! > 0) around++;
        assert.equal(around, 1, `point at ${x}, ${y} covers ${around} px`);
      }
    } finally {
      renderer.dispose();
    }
  });

  test('a point of pointSize 5 covers exactly the 5 × 5 pixels around its centre', () => {
    const renderer = new Renderer(device);
    try {
      const mesh = new Mesh({ positions: [...at(20.5, 30.5), ...at(44.5, 12.5)], primitive: 'points', pointSize: 5 });
      renderer.render(new Scene([new Shape(mesh, { material: new Material({ diffuse: [1, 1, 1] }) })]), camera2d);
      const pixels = device.readPixels();
      let wrong = 0;
      for (let y = 0; y < size; y++)
        for (let x = 0; x < size; x++) {
          const inside = [
            [20, 30],
            [44, 12],
          ].some(([cx, cy]) => Math.abs(x - cx!) <= 2 && Math.abs(y - cy!) <= 2);
          if ((pixels[4 * (y * size + x)] === 255) !== inside) wrong++;
        }
      console.log(`pointSize 5: ${wrong} px differ from two 5 × 5 squares`);
      assert.equal(wrong, 0);
    } finally {
      renderer.dispose();
    }
  });

  test('a baseColorTexture on a line is sampled at its uvs and multiplies the base colour', async () => {
    // A 2 × 1 image, red then blue, sampled NEAREST along the line: its left half red, its right half blue.
    const image = new PNG({ width: 2, height: 1 });
    image.data.set([255, 0, 0, 255, 0, 0, 255, 255]);
    const doc = new Document();
    const buffer = doc.createBuffer();
    const texture = doc
      .createTexture('stripes')
      .setImage(new Uint8Array(PNG.sync.write(image)))
      .setMimeType('image/png');
    const material = doc.createMaterial('inked').setBaseColorFactor([0.5, 1, 1, 1]).setBaseColorTexture(texture);
    material.getBaseColorTextureInfo()!.setMagFilter(9728).setMinFilter(9728);
    const prim = doc
      .createPrimitive()
      .setMode(1)
      .setAttribute(
        'POSITION',
        doc
          .createAccessor()
          .setType('VEC3')
          .setBuffer(buffer)
          .setArray(new Float32Array([...at(4, 40.5), ...at(60, 40.5)])),
      )
      .setAttribute(
        'TEXCOORD_0',
        doc
          .createAccessor()
          .setType('VEC2')
          .setBuffer(buffer)
          .setArray(new Float32Array([0, 0, 1, 0])),
      )
      .setMaterial(material);
    doc.createScene('s').addChild(doc.createNode('n').setMesh(doc.createMesh('m').addPrimitive(prim)));
    const { json, resources } = await io.writeJSON(doc);
    const model = await loadGLTF(json as unknown as Record<string, unknown>, { resources });
    assert.deepEqual(model.warnings, []);
    const renderer = new Renderer(device);
    try {
      renderer.render(new Scene([model.root]), camera2d);
      const pixels = device.readPixels();
      let wrong = 0;
      for (let x = 5; x < 59; x++) {
        // Texel edge at u = 0.5, the line's middle (x = 32); the pixel on it is left out.
        if (x === 31 || x === 32) continue;
        const want = x < 32 ? bytes([0.5, 0, 0]) : [0, 0, 255];
        const p = 4 * (40 * size + x);
        if ([0, 1, 2].some((c) => Math.abs(pixels[p + c]! - want[c]!) > 1)) wrong++;
      }
      console.log(`textured line: ${wrong} of 52 px differ from the texel × base colour by more than 1/255`);
      assert.equal(wrong, 0);
    } finally {
      renderer.dispose();
    }
  });

  test('COLOR_0 on a line is interpolated along it and multiplies the base colour', async () => {
    const a = at(4, 32.5),
      b = at(60, 32.5);
    const model = await linesFile([
      { mode: 1, positions: [...a, ...b], colors: [1, 0, 0, 1, 0, 0, 1, 1], base: [0.5, 1, 0.8, 1] },
    ]);
    const renderer = new Renderer(device);
    try {
      renderer.render(new Scene([model.root]), camera2d);
      const pixels = device.readPixels();
      let worst = 0;
      let drawn = 0;
      for (let x = 5; x < 59; x++) {
        const t = (x + 0.5 - 4) / 56;
        const want = bytes([0.5 * (1 - t), 0, 0.8 * t]);
        const p = 4 * (32 * size + x);
        if (pixels[p]! + pixels[p + 2]! > 0) drawn++;
        for (let c = 0; c < 3; c++) worst = Math.max(worst, Math.abs(pixels[p + c]! - want[c]!));
      }
      console.log(
        `vertex colours along a line: worst ${worst.toFixed(2)}/255 from the interpolation, ${drawn} of 54 px drawn`,
      );
      assert.equal(drawn, 54);
      assert.ok(worst <= 2, `${worst}/255`);
    } finally {
      renderer.dispose();
    }
  });

  test("under materials: 'blinn-phong' a metallic line shows its whole base colour, as under 'pbr'", async () => {
    // glTF's default metallic factor is 1: the Blinn-Phong mapping's diffuse of a surface would be black.
    const model = await linesFile(
      [{ mode: 1, positions: [...at(4, 26.5), ...at(60, 26.5)], base: [...red, 1] }],
      'blinn-phong',
    );
    const renderer = new Renderer(device);
    try {
      renderer.render(new Scene([model.root]), camera2d);
      const pixels = device.readPixels();
      const want = bytes(red);
      let worst = 0;
      for (let x = 5; x < 59; x++)
        for (let c = 0; c < 3; c++) worst = Math.max(worst, Math.abs(pixels[4 * (26 * size + x) + c]! - want[c]!));
      console.log(`metallic line under Blinn-Phong: worst ${worst.toFixed(2)}/255 from its base colour`);
      assert.ok(worst <= 1, `${worst}/255`);
    } finally {
      renderer.dispose();
    }
  });

  for (const technique of ['sorted', 'depth-peeling'] as const)
    test(`a BLEND line of alpha 0.5 is blended once over the background, in linear light (${technique})`, async () => {
      const model = await linesFile([
        { mode: 1, positions: [...at(4, 20.5), ...at(60, 20.5)], base: [...yellow, 0.5], blend: true },
      ]);
      const renderer = new Renderer(device);
      try {
        const background = [0.2, 0.3, 0.4, 1] as const;
        renderer.render(
          new Scene([model.root], { background: [...background], transparency: { technique, layers: 3 } }),
          camera2d,
        );
        const pixels = device.readPixels();
        const want = bytes(yellow.map((c, i) => 0.5 * c + 0.5 * srgbToLinear(background[i]!)) as unknown as Rgb);
        let worst = 0;
        for (let x = 5; x < 59; x++)
          for (let c = 0; c < 3; c++) worst = Math.max(worst, Math.abs(pixels[4 * (20 * size + x) + c]! - want[c]!));
        console.log(`blended line (${technique}): worst ${worst.toFixed(2)}/255 from the linear-light blend`);
        assert.ok(worst <= 2, `${worst}/255`);
      } finally {
        renderer.dispose();
      }
    });

  for (const depthConvention of ['conventional', 'reversed-fragment-depth', 'logarithmic'] as const)
    test(`a line the near plane cuts is drawn up to the near plane, as the CPU clips and projects it (${depthConvention} depth)`, () => {
      const camera = new PerspectiveCamera({ fovY: 1, near: 1, far: 100, position: [0, 0, 0], target: [0, 0, -1] });
      // From 5 in front of the camera to 3 behind it: the near plane (z = −1) cuts it halfway.
      const from = [-1.5, -0.8, -5],
        to = [1.5, 0.8, 3];
      const t = (-1 - from[2]!) / (to[2]! - from[2]!);
      const cut = from.map((v, i) => v + t * (to[i]! - v));
      const renderer = new Renderer(device, { depthConvention });
      try {
        const mesh = new Mesh({ positions: [...from, ...to], primitive: 'lines' });
        renderer.render(new Scene([new Shape(mesh, { material: new Material({ diffuse: [1, 1, 1] }) })]), camera);
        const pixels = device.readPixels();
        const a = project(camera, from),
          b = project(camera, cut);
        // Just in front of the plane, to keep the far end inside the frame's band.
        assertBand(
          `cut by the near plane, ${depthConvention}`,
          compareBand(pixels, [{ a, b, color: [255, 255, 255] }]),
        );
      } finally {
        renderer.dispose();
      }
    });
});

describe('lines in reflections', () => {
  for (const technique of ['stencil', 'texture'] as const)
    test(`a line in a ${technique} mirror draws the mirrored line, as drawn directly`, () => {
      const camera = new PerspectiveCamera({ fovY: 0.9, near: 0.1, far: 50, position: [0, 0, 4], target: [0, 0, 0] });
      // The mirror is the plane z = −2, facing +Z; the line stands behind the camera, out of its view.
      const from = [-3, -2, 5],
        to = [3.2, 2.3, 4.5];
      const mirrored = (p: number[]) => [p[0]!, p[1]!, -4 - p[2]!];
      const wire = (positions: number[]) =>
        new Shape(new Mesh({ positions, primitive: 'lines' }), {
          name: 'wire',
          material: new Material({ diffuse: [0.2, 0.9, 0.4] }),
        });
      const wall = () =>
        new Shape(plane({ width: 8, height: 8 }), {
          name: 'wall',
          material: new Material({ diffuse: [0, 0, 0], specular: [0, 0, 0] }),
        });
      const mirror = new PlanarMirror({ brightness: 1, technique });
      const renderer = new Renderer(device);
      try {
        renderer.render(
          new Scene([
            new Mirrored({ mirror }),
            wire([...from, ...to]),
            new Group([Transform.translate(0, 0, -2), mirror, wall()]),
          ]),
          camera,
        );
        const reflected = device.readPixels();
        // The wall is black: drawn directly, the mirrored line is all the mirror shows.
        renderer.render(new Scene([wire([...mirrored(from), ...mirrored(to)])]), camera);
        const direct = device.readPixels();
        let differ = 0;
        let lit = 0;
        for (let p = 0; p < size * size; p++) {
          if (direct[4 * p + 1]! > 0) lit++;
          if (Math.max(...[0, 1, 2].map((c) => Math.abs(reflected[4 * p + c]! - direct[4 * p + c]!))) > 2) differ++;
        }
        console.log(
          `${technique} mirror: ${differ} of ${size * size} px differ from the mirrored line drawn directly (${lit} px lit)`,
        );
        assert.ok(lit > 20, 'the mirrored line is not in view');
        assertBand(
          `line in the ${technique} mirror`,
          compareBand(reflected, [
            {
              a: project(camera, mirrored(from)),
              b: project(camera, mirrored(to)),
              color: bytes([0.2, 0.9, 0.4].map(srgbToLinear) as unknown as Rgb),
            },
          ]),
        );
        assert.ok(differ <= 2, `${differ} px differ`);
      } finally {
        renderer.dispose();
      }
    });
});

describe('lines in environment mirrors', () => {
  test("a line shows in an environment mirror's cube faces", () => {
    const camera = new PerspectiveCamera({ fovY: 0.8, near: 0.1, far: 50, position: [0, 0, 4], target: [0, 0, 0] });
    const chrome = new EnvironmentMirror({ brightness: 1, size: 64 });
    const ball = new Group([
      chrome,
      new Shape(box({ size: 1.6 }), {
        name: 'ball',
        material: new Material({ diffuse: [0, 0, 0], specular: [0, 0, 0] }),
      }),
    ]);
    // A ring of lines around the box, out of the camera's view (behind it), seen only in the box's faces.
    const ring: number[] = [];
    for (let k = 0; k < 24; k++) {
      const a = (k / 24) * 2 * Math.PI,
        b = ((k + 1) / 24) * 2 * Math.PI;
      ring.push(0.9 * Math.cos(a), 0.9 * Math.sin(a), 5, 0.9 * Math.cos(b), 0.9 * Math.sin(b), 5);
    }
    const wire = new Shape(new Mesh({ positions: ring, primitive: 'lines' }), {
      material: new Material({ diffuse: [1, 0.2, 0.2] }),
    });
    const renderer = new Renderer(device);
    try {
      renderer.render(new Scene([new Mirrored({ mirror: chrome }), wire, ball]), camera);
      const red = device.readPixels();
      renderer.render(new Scene([ball]), camera);
      const none = device.readPixels();
      let shown = 0;
      for (let p = 0; p < size * size; p++) if (red[4 * p]! > none[4 * p]! + 40) shown++;
      console.log(`environment mirror: the ring shows at ${shown} px of the box's front face`);
      assert.ok(shown > 10, `${shown} px`);
    } finally {
      renderer.dispose();
    }
  });
});

describe('left out where a scene has none', () => {
  test('a scene without lines or points links no program for them; one with a line links one more', () => {
    const renderer = new Renderer(device);
    try {
      const block = new Shape(box({ size: 1 }), { material: new Material({ diffuse: [0.5, 0.5, 0.5] }) });
      renderer.render(new Scene([block]), camera2d);
      assert.equal(renderer.stats.programs, 1);
      const line = new Shape(new Mesh({ positions: [...at(4, 60.5), ...at(60, 60.5)], primitive: 'lines' }));
      renderer.render(new Scene([block, line]), camera2d);
      console.log(`programs: ${renderer.stats.programs} with a line beside the box`);
      assert.equal(renderer.stats.programs, 2);
    } finally {
      renderer.dispose();
    }
  });
});

describe('scene files', () => {
  test('primitive and pointSize are saved and loaded', () => {
    const mesh = new Mesh({ positions: [0, 0, 0, 1, 0, 0, 0, 1, 0], primitive: 'points', pointSize: 4, name: 'dots' });
    const lines = new Mesh({ positions: [0, 0, 0, 1, 0, 0], primitive: 'lines', name: 'stick' });
    const loaded = loadScene(saveScene(new Scene([new Shape(mesh), new Shape(lines)]))).scene;
    const shapes = loaded.children.filter((c): c is Shape => c instanceof Shape);
    assert.deepEqual(
      shapes.map((s) => [s.geometry.primitive, s.geometry.pointSize]),
      [
        ['points', 4],
        ['lines', 1],
      ],
    );
  });
});

describe('what a line or a point is not', () => {
  const wire = (name = 'wire') =>
    new Shape(new Mesh({ positions: [0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0], primitive: 'lines' }), { name });
  const camera = new PerspectiveCamera({ position: [0, 0, 5], target: [0, 0, 0] });
  const refused = (nodes: ConstructorParameters<typeof Scene>[0], pattern: RegExp) => {
    const renderer = new Renderer(device);
    try {
      assert.throws(
        () => renderer.render(new Scene(nodes), camera),
        (error: Error) => {
          console.log(`refused: ${error.message}`);
          return pattern.test(error.message);
        },
      );
    } finally {
      renderer.dispose();
    }
  };

  test('a CSG primitive: refused naming the shape and the solid', () => {
    refused(
      [
        new CSGSubtraction(
          new CSGPrimitive([new Shape(box({ size: 1 }), { name: 'block' })]),
          new CSGPrimitive([wire()]),
        ),
      ],
      /Shape "wire" draws lines and is a primitive of the CSG solid .*closed surface/,
    );
  });

  test('a PlanarMirror or an EnvironmentMirror on lines: refused naming the mirror and the shape', () => {
    refused(
      [new PlanarMirror({ name: 'glass' }), wire()],
      /PlanarMirror "glass" is on Shape "wire", which draws lines/,
    );
    refused(
      [new EnvironmentMirror({ name: 'chrome', size: 16 }), wire()],
      /EnvironmentMirror "chrome" is on Shape "wire", which draws lines/,
    );
  });

  test('Silhouette, Halo and TextureEdges on lines: refused naming the highlight and the shape', () => {
    refused([new Silhouette({ name: 'sel' }), wire()], /Silhouette "sel" is on Shape "wire", which draws lines/);
    refused([new Halo({ name: 'glow' }), wire()], /Halo "glow" is on Shape "wire", which draws lines/);
    refused([new TextureEdges({ name: 'ink' }), wire()], /TextureEdges "ink" is on Shape "wire", which draws lines/);
  });

  test('a Facet of lines and a pointSize on lines: GeometryError', () => {
    assert.throws(
      () => new Facet({ positions: [0, 0, 0, 1, 0, 0], primitive: 'lines', name: 'edge' }),
      (e: Error) =>
        e instanceof GeometryError && /facet "edge": draws lines; a facet is a planar surface/.test(e.message),
    );
    assert.throws(
      () => new Mesh({ positions: [0, 0, 0, 1, 0, 0], primitive: 'lines', pointSize: 3 }),
      /has a pointSize but draws lines/,
    );
    assert.throws(
      () => new Mesh({ positions: [0, 0, 0, 1, 0, 0, 0, 1, 0], primitive: 'lines' }),
      /not a multiple of 2/,
    );
  });

  test('under ShadowCasting, Shadowed and PBRShading a line casts and receives nothing and stays unlit', () => {
    const sun = new DirectionalLight({ direction: [0, 0, -1], intensity: 2, shadow: { technique: 'shadow-volume' } });
    const renderer = new Renderer(device);
    try {
      const line = new Shape(new Mesh({ positions: [...at(4, 30.5), ...at(60, 30.5)], primitive: 'lines' }), {
        material: new Material({ diffuse: [0.5, 0.5, 0.5] }),
      });
      // With the line as the only caster the light has no shadow technique, and no program is made for one.
      renderer.render(
        new Scene([
          sun,
          new ShadowCasting({ light: sun }),
          new Shadowed({ light: sun }),
          new PBRShading({ metallic: 1 }),
          line,
        ]),
        camera2d,
      );
      const pixels = device.readPixels();
      const want = Math.round(255 * linearToSrgb(srgbToLinear(0.5)));
      let worst = 0;
      for (let x = 5; x < 59; x++) worst = Math.max(worst, Math.abs(pixels[4 * (30 * size + x)]! - want));
      console.log(`unlit under PBRShading and a shadowing light: worst ${worst}/255 from the base colour`);
      assert.ok(worst <= 1);
      assert.ok(
        !/shadow/i.test(
          renderer
            .explain()
            .split('\n')
            .filter((l) => /^\d+\./.test(l))
            .join('\n'),
        ),
      );
    } finally {
      renderer.dispose();
    }
  });
});

test('EdgeEnhancement finds no edges in lines: a line under it, or in front of an enhanced surface, is drawn as it is', () => {
  const view = new OrthographicCamera({
    left: -1,
    right: 1,
    bottom: -1,
    top: 1,
    position: [0, 0, 5],
    near: 1,
    far: 10,
  });
  const line = () =>
    new Shape(new Mesh({ positions: [-0.8, 0.03, 1, 0.8, 0.03, 1], primitive: 'lines', name: 'wire' }), {
      material: new Material({ diffuse: [1, 1, 1] }),
    });
  const enhanced = (...children: Shape[]) =>
    new Group([new EdgeEnhancement({ color: [1, 0, 0], width: 2 }), ...children]);
  const wall = () =>
    new Shape(plane({ width: 1.2, height: 1.2 }), {
      material: new Material({ diffuse: [0, 0, 0], specular: [0, 0, 0], emissive: [0, 0, 1] }),
    });
  const frame = (...nodes: (Group | Shape)[]) => {
    const renderer = new Renderer(device);
    renderer.render(new Scene(nodes, { background: [0, 0, 0, 1] }), view);
    const pixels = device.readPixels();
    renderer.dispose();
    return pixels;
  };
  const differingAt = (a: Uint8Array, b: Uint8Array) => {
    const at: number[] = [];
    for (let i = 0; i < a.length; i += 4) if ([0, 1, 2].some((c) => a[i + c] !== b[i + c])) at.push(i / 4);
    return at;
  };
  const differing = (a: Uint8Array, b: Uint8Array) => differingAt(a, b).length;
  const alone = frame(line());
  const lit = alone.filter((_, i) => i % 4 === 0 && alone[i]! > 200).length;
  const under = differing(frame(enhanced(line())), alone);
  // In front of an enhanced wall: the wall's frame with the line's pixels over it.
  const wallOnly = frame(enhanced(wall()));
  const expected = wallOnly.slice();
  for (let i = 0; i < alone.length; i += 4) if (alone[i]! > 200) expected.set(alone.subarray(i, i + 4), i);
  const crossing = differingAt(frame(enhanced(wall()), line()), expected);
  const before = crossing.length;
  // Where the line crosses the wall's outline (x = ±0.6, pixels 12.8 and 51.2) the 2-px stroke, drawn over the frame, covers it.
  const onOutline = crossing.filter((p) => [12.8, 51.2].some((edge) => Math.abs((p % size) + 0.5 - edge) <= 1.5));
  console.log(
    `# line of ${lit} px: under EdgeEnhancement ${under} px differ from it alone; in front of an enhanced wall ${before} px differ from the wall's frame with the line over it, ${onOutline.length} of them where the line crosses the wall's 2-px outline`,
  );
  assert.ok(lit > 40, 'the line is drawn');
  assert.equal(under, 0);
  assert.equal(before, onOutline.length, "only the wall's outline strokes cover the line");
  assert.ok(before <= 4, 'two pixels of stroke at each crossing');
});
