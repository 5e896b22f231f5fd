/**
 * glTF MASK (alpha cutoff) on LINES and POINTS, as three.js's LineBasicMaterial and
 * PointsMaterial honour `alphaTest`: a texel or vertex colour whose alpha (times the
 * base colour's) is below the cutoff leaves the pixel as it was, a texel above it is
 * drawn opaque. Every pixel of the line and every point is compared with the CPU's
 * texel lookup and cutoff, under both material mappings and in a stencil mirror. Under
 * `materials: 'blinn-phong'` the cutoff is baked into the texture's alpha, as for
 * surfaces, and a vertex colour's alpha blends: only the texels are compared there.
 */
import assert from 'node:assert/strict';
import { after, describe, test } from 'node:test';
import { Document, WebIO } from '@gltf-transform/core';
import { PNG } from 'pngjs';
import { loadGLTF } from '../src/gltf-node.js';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { linearToSrgb, srgbToLinear } from '../src/scene/color.js';
import { plane } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import { Material } from '../src/scene/material.js';
import { Mirrored, PlanarMirror } from '../src/scene/mirror.js';
import { Scene } from '../src/scene/scene.js';
import { Shape } from '../src/scene/shape.js';
import { Transform } from '../src/scene/transform.js';
import { Renderer } from '../src/renderer.js';
import { squarePoint, squareView } from './helpers/square-view.js';

const size = 64;
const device = createHeadlessDevice(size, size);
after(() => device.dispose());
const io = new WebIO();

/** An 8 × 1 texture: sRGB colours and alphas, some below the cutoff once multiplied by the factor's 0.8. */
const texels = [
  { rgb: [255, 255, 255], a: 255 },
  { rgb: [255, 64, 0], a: 40 },
  { rgb: [0, 255, 128], a: 230 },
  { rgb: [255, 255, 0], a: 150 },
  { rgb: [64, 128, 255], a: 200 },
  { rgb: [255, 0, 255], a: 0 },
  { rgb: [200, 200, 200], a: 170 },
  { rgb: [255, 128, 64], a: 100 },
] as const;
const factor = [0.9, 1, 0.7, 0.8] as const;
const cutoff = 0.5;
/** Vertex colour alphas of the two segments: the first cut whole, the second kept per texel. */
const segmentAlpha = [0.3, 1] as const;

/** The camera: the square −1…1 spans the 64 px; the view reaches z = −15 for the mirror test. */
const camera = squareView(20);
/** The world point at window position (x, y) at depth z. */
const at = (x: number, y: number, z = 0): number[] => squarePoint(size, x, y, z);

/**
 * A file with one MASK material on a LINES primitive (two segments along rows 20 and 30,
 * u from 0 to 1, COLOR_0 alpha per segment) and a POINTS primitive (one point per texel
 * along row 44, each at its texel's centre).
 */
async function maskedFile(z: number, materials: 'pbr' | 'blinn-phong') {
  const image = new PNG({ width: 8, height: 1 });
  for (const [i, t] of texels.entries()) image.data.set([...t.rgb, t.a], 4 * i);
  const doc = new Document();
  const buffer = doc.createBuffer();
  const accessor = (type: 'VEC2' | 'VEC3' | 'VEC4', values: number[]) =>
    doc.createAccessor().setType(type).setBuffer(buffer).setArray(new Float32Array(values));
  const texture = doc
    .createTexture('cut')
    .setImage(new Uint8Array(PNG.sync.write(image)))
    .setMimeType('image/png');
  const material = doc
    .createMaterial('stencilled')
    .setBaseColorFactor([...factor])
    .setAlphaMode('MASK')
    .setAlphaCutoff(cutoff)
    .setBaseColorTexture(texture);
  material.getBaseColorTextureInfo()!.setMagFilter(9728).setMinFilter(9728);
  const lines = doc
    .createPrimitive()
    .setMode(1)
    .setAttribute(
      'POSITION',
      accessor('VEC3', [...at(4, 20.5, z), ...at(60, 20.5, z), ...at(4, 30.5, z), ...at(60, 30.5, z)]),
    )
    .setAttribute('TEXCOORD_0', accessor('VEC2', [0, 0, 1, 0, 0, 0, 1, 0]))
    .setAttribute(
      'COLOR_0',
      accessor('VEC4', [
        1,
        1,
        1,
        segmentAlpha[0],
        1,
        1,
        1,
        segmentAlpha[0],
        1,
        1,
        1,
        segmentAlpha[1],
        1,
        1,
        1,
        segmentAlpha[1],
      ]),
    )
    .setMaterial(material);
  const points = doc
    .createPrimitive()
    .setMode(0)
    .setAttribute(
      'POSITION',
      accessor(
        'VEC3',
        texels.flatMap((_, i) => at(8.5 + 6 * i, 44.5, z)),
      ),
    )
    .setAttribute(
      'TEXCOORD_0',
      accessor(
        'VEC2',
        texels.flatMap((_, i) => [(i + 0.5) / 8, 0.5]),
      ),
    )
    .setMaterial(material);
  const mesh = doc.createMesh('masked').addPrimitive(lines).addPrimitive(points);
  doc.createScene('s').addChild(doc.createNode('masked').setMesh(mesh));
  const { json, resources } = await io.writeJSON(doc);
  return loadGLTF(json as unknown as Record<string, unknown>, { resources, materials });
}

/** What glTF's MASK shows of texel i under vertex alpha `vertexAlpha`: its sRGB bytes, or null where it is cut. */
function expected(i: number, vertexAlpha: number): readonly number[] | null {
  const t = texels[i]!;
  if ((factor[3] * t.a) / 255 < cutoff || vertexAlpha < cutoff) return null;
  return t.rgb.map((c, k) => 255 * linearToSrgb(srgbToLinear(c / 255) * factor[k]!));
}

interface Comparison {
  compared: number;
  kept: number;
  wrong: number;
  worst: number;
}

/**
 * Every pixel of the segments (but those on a texel edge) and every point, against
 * `expected`; `vertexAlpha` false leaves out the segment whose vertex colours are cut.
 */
function compare(pixels: Uint8Array, vertexAlpha = true): Comparison {
  const result: Comparison = { compared: 0, kept: 0, wrong: 0, worst: 0 };
  const check = (x: number, y: number, want: readonly number[] | null) => {
    const p = 4 * (y * size + x);
    const target = want ?? [0, 0, 0];
    const off = Math.max(...[0, 1, 2].map((c) => Math.abs(pixels[p + c]! - target[c]!)));
    result.compared++;
    if (want) result.kept++;
    result.worst = Math.max(result.worst, off);
    if (off > 1.5) result.wrong++;
  };
  for (const [segment, y] of [20, 30].entries())
    for (let x = 5; x < 59 && (vertexAlpha || segment > 0); x++) {
      const u = (x + 0.5 - 4) / 56;
      // A pixel whose centre lies within 0.1 texel of a texel edge may sample either texel.
      if (Math.abs(u * 8 - Math.round(u * 8)) < 0.1) continue;
      check(x, y, expected(Math.floor(u * 8), segmentAlpha[segment]!));
    }
  for (let i = 0; i < texels.length; i++) check(8 + 6 * i, 44, expected(i, 1));
  return result;
}

function report(what: string, c: Comparison): void {
  console.log(
    `${what}: ${c.compared} px compared (${c.kept} kept, ${c.compared - c.kept} cut), ${c.wrong} off by more than 1.5/255, worst ${c.worst.toFixed(2)}/255`,
  );
  assert.ok(c.kept > 20 && c.compared - c.kept > 15, 'the scene cuts and keeps too few pixels');
  assert.equal(c.wrong, 0, `${what}: ${c.wrong} px differ from the cutoff`);
}

describe('glTF MASK on lines and points', () => {
  for (const materials of ['pbr', 'blinn-phong'] as const)
    test(`texels and vertex colours below alphaCutoff are cut, the others drawn opaque (materials: '${materials}')`, async () => {
      const model = await maskedFile(0, materials);
      assert.deepEqual(model.warnings, []);
      const renderer = new Renderer(device);
      try {
        renderer.render(new Scene([model.root]), camera);
        // Blinn-Phong bakes the cutoff into the texture, as for surfaces; vertex alpha blends there.
        report(`MASK, ${materials}`, compare(device.readPixels(), materials === 'pbr'));
      } finally {
        renderer.dispose();
      }
    });

  test('a masked line and point in a stencil mirror are cut as drawn directly', async () => {
    // Behind the camera at z = 6, seen only in the mirror z = −2 (at z = −10, straight behind it).
    const model = await maskedFile(6, 'pbr');
    const mirror = new PlanarMirror({ brightness: 1, technique: 'stencil' });
    const wall = new Shape(plane({ width: 8, height: 8 }), {
      name: 'wall',
      material: new Material({ diffuse: [0, 0, 0], specular: [0, 0, 0] }),
    });
    const renderer = new Renderer(device);
    try {
      renderer.render(
        new Scene([new Mirrored({ mirror }), model.root, new Group([Transform.translate(0, 0, -2), mirror, wall])]),
        camera,
      );
      report('MASK in a stencil mirror', compare(device.readPixels()));
    } finally {
      renderer.dispose();
    }
  });
});
