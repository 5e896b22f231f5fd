/**
 * CSG primitives whose transform mirrors (a negative scale): renderCSG takes their
 * winding on screen from the transform, so a solid stored mirrored (its mesh mirrored
 * and re-wound, its transform mirroring it back) gives the image of the solid drawn
 * plainly, against the ray tracer, with and without shading in the transfer; the
 * caller's `gl.frontFace` changes nothing; and in the scene graph a CSG solid under a
 * `scale [-1, 1, 1]` transform is drawn like its unmirrored twin on both shading paths,
 * also transparent, and in stencil, texture and environment mirrors.
 */
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { after, describe, test } from 'node:test';
import { mat4 } from 'gl-matrix';
import { clockwiseOnScreen, type Primitive } from '../src/csg/primitive.js';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { Renderer } from '../src/renderer.js';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { CSGPrimitive, CSGSubtraction } from '../src/scene/csg.js';
import { box, plane, sphere } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import { AmbientLight, DirectionalLight } from '../src/scene/light.js';
import { Material } from '../src/scene/material.js';
import { EnvironmentMirror, Mirrored, PlanarMirror } from '../src/scene/mirror.js';
import type { SceneNode } from '../src/scene/node.js';
import { PBRShading } from '../src/scene/pbr-shading.js';
import { Scene } from '../src/scene/scene.js';
import { Shape } from '../src/scene/shape.js';
import { Transform } from '../src/scene/transform.js';
import { reference, rig } from './csg-check.js';
import {
  csgSettings,
  gpuPrimitives,
  opencsgCases,
  releasePrimitives,
  type Mesh,
  type OpenCSGCaseName,
  type ScenePrimitive,
} from './csg-fixtures.js';
import { compare, compareIds, encodedDepth } from './csg-reference.js';
import { renderCSGSceneFile } from './helpers/csg-scene-file.js';
import { differingPixels, outputDir, writePng } from './helpers/image-compare.js';

/** `s` stored mirrored along `axis`: the mesh mirrored and re-wound, the model mirroring it back (the same solid). */
function storedMirrored(s: ScenePrimitive, axis: 0 | 1 | 2): ScenePrimitive {
  const scale: [number, number, number] = [1, 1, 1];
  scale[axis] = -1;
  const source = s.mesh.positions;
  const positions = new Float32Array(source.length);
  for (let t = 0; t < source.length; t += 9) {
    // Vertices 0, 2, 1: mirrored positions keep counter-clockwise winding seen from outside.
    for (const [to, from] of [
      [0, 0],
      [1, 2],
      [2, 1],
    ] as const) {
      for (let a = 0; a < 3; a++) positions[t + to * 3 + a] = source[t + from * 3 + a]! * (a === axis ? -1 : 1);
    }
  }
  const mesh: Mesh = { positions };
  return { ...s, name: `${s.name} stored mirrored`, mesh, model: mat4.scale(mat4.create(), s.model, scale) };
}

/** Pixels covered in one depth-encoded image only, and the largest depth difference where both are covered. */
function depthDifference(a: Uint8Array, b: Uint8Array): { coverage: number; depth: number } {
  let coverage = 0;
  let depth = 0;
  for (let i = 0; i < a.length; i += 4) {
    if (a[i + 3]! > 0 !== b[i + 3]! > 0) coverage++;
    else if (a[i + 3]! > 0) depth = Math.max(depth, Math.abs(encodedDepth(a, i) - encodedDepth(b, i)));
  }
  return { coverage, depth };
}

const settings = new Set(['GF', 'GF layered', 'GF layered+OQ', 'SCS', 'SCS+OQ', 'auto']);
const size = 128;

describe('renderCSG with mirroring transforms', () => {
  test("a cube's faces toward the eye are clockwise on screen exactly where clockwiseOnScreen says, mirrored or not, perspective or orthographic", () => {
    let seed = 7;
    const random = () => {
      seed = (seed * 16807) % 2147483647;
      return seed / 2147483647 - 0.5;
    };
    // Each face of the unit cube, counter-clockwise seen from outside, with its outward normal.
    const faces: { corners: [number, number, number][]; normal: [number, number, number] }[] = [];
    for (let axis = 0; axis < 3; axis++)
      for (const sign of [-1, 1]) {
        const [u, v] = [(axis + 1) % 3, (axis + 2) % 3];
        const corner = (a: number, b: number): [number, number, number] => {
          const c: [number, number, number] = [0, 0, 0];
          c[axis] = sign;
          c[u] = a;
          c[v] = b;
          return c;
        };
        const normal: [number, number, number] = [0, 0, 0];
        normal[axis] = sign;
        faces.push({
          corners:
            sign > 0 ? [corner(-1, -1), corner(1, -1), corner(1, 1)] : [corner(-1, -1), corner(1, 1), corner(1, -1)],
          normal,
        });
      }
    const eye = [0.3, 0.4, 6] as const;
    const projections = [
      { name: 'perspective', matrix: mat4.perspective(mat4.create(), 0.8, 1, 0.1, 100), orthographic: false },
      { name: 'orthographic', matrix: mat4.ortho(mat4.create(), -3, 3, -3, 3, 0.1, 100), orthographic: true },
    ];
    let checked = 0;
    for (const projection of projections)
      for (let i = 0; i < 100; i++) {
        const angle = random() * 6;
        const model = mat4.fromRotation(mat4.create(), angle, [random(), random(), random() + 0.6]);
        const scale: [number, number, number] = [1 + random(), 1 + random(), 1 + random()];
        if (i % 2 === 1) scale[i % 3] *= -1;
        mat4.scale(model, model, scale);
        const view = mat4.lookAt(mat4.create(), eye, [0, 0, 0], [0, 1, 0]);
        const transform = mat4.multiply(mat4.create(), projection.matrix, mat4.multiply(mat4.create(), view, model));
        const clockwise = clockwiseOnScreen({ transform } as unknown as Primitive);
        const normalMatrix = mat4.transpose(mat4.create(), mat4.invert(mat4.create(), model)!);
        for (const face of faces) {
          const screen = face.corners.map((c) => {
            const p = [0, 0, 0, 0];
            for (let r = 0; r < 4; r++)
              p[r] = transform[r]! * c[0] + transform[4 + r]! * c[1] + transform[8 + r]! * c[2] + transform[12 + r]!;
            return [p[0]! / p[3]!, p[1]! / p[3]!];
          });
          const area =
            (screen[1]![0]! - screen[0]![0]!) * (screen[2]![1]! - screen[0]![1]!) -
            (screen[2]![0]! - screen[0]![0]!) * (screen[1]![1]! - screen[0]![1]!);
          // Faces the eye: the world normal points toward the eye (from the face's centre), or against the view direction.
          const n = [0, 1, 2].map(
            (r) =>
              normalMatrix[r]! * face.normal[0] +
              normalMatrix[4 + r]! * face.normal[1] +
              normalMatrix[8 + r]! * face.normal[2],
          );
          const centre = [0, 1, 2].map(
            (r) =>
              model[r]! * face.normal[0] +
              model[4 + r]! * face.normal[1] +
              model[8 + r]! * face.normal[2] +
              model[12 + r]!,
          );
          const toEye = projection.orthographic ? [...eye] : [0, 1, 2].map((r) => eye[r]! - centre[r]!);
          const facing = n[0]! * toEye[0]! + n[1]! * toEye[1]! + n[2]! * toEye[2]!;
          if (Math.abs(facing) < 1e-6 || Math.abs(area) < 1e-9) continue;
          if (facing > 0) assert.equal(area < 0, clockwise, `${projection.name} model ${i}: a face toward the eye`);
          checked++;
        }
      }
    console.log(`${checked} cube faces checked`);
    assert.ok(checked > 1000);
  });

  for (const name of ['widget', 'pipe', 'concave', 'near cut'] as const satisfies readonly OpenCSGCaseName[]) {
    test(`${name}: every other primitive stored mirrored (x, y, z in turn) gives the plain image, ≤ 0.1 % against the ray tracer, with the EQUAL pass and shading in the transfer`, () => {
      const c = opencsgCases[name];
      const { device, harness } = rig(size);
      const products = c.products();
      const view = c.camera();
      const ref = reference(products, view, size);
      let n = 0;
      const mirrored = products.map((p) => p.map((s) => (n++ % 2 === 0 ? storedMirrored(s, (n % 3) as 0 | 1 | 2) : s)));
      const plain = products.map((p) => gpuPrimitives(device, p, view));
      const flipped = mirrored.map((p) => gpuPrimitives(device, p, view));
      const clockwise = flipped.flat().filter(clockwiseOnScreen).length;
      try {
        assert.ok(clockwise >= products.flat().length / 2 - 1, `${clockwise} primitives clockwise on screen`);
        for (const s of csgSettings.filter((x) => settings.has(x.label))) {
          if (c.concave && (s.label.startsWith('SCS') || s.label === 'GF')) continue;
          const expected = harness.render(plain, s.options);
          const equal = harness.render(flipped, s.options);
          const fused = harness.renderShadingInTransfer(flipped, s.options);
          const error = compare(equal.shaded, ref);
          const ids = compareIds(equal.ids, ref);
          const fusedError = compare(fused.shaded, ref);
          const fromPlain = depthDifference(expected.shaded, equal.shaded);
          const fusedFromPlain = depthDifference(expected.shaded, fused.shaded);
          console.log(
            `${name} ${s.label}, ${clockwise} of ${flipped.flat().length} primitives mirrored: EQUAL pass against the plain image ${fromPlain.coverage} px of coverage and depth ${fromPlain.depth.toExponential(1)} apart, mismatch ${(error.mismatch * 100).toFixed(3)} %, ID mismatch ${(ids.mismatch * 100).toFixed(3)} %; in the transfer ${fusedFromPlain.coverage} px and ${fusedFromPlain.depth.toExponential(1)}, mismatch ${(fusedError.mismatch * 100).toFixed(3)} %`,
          );
          assert.ok(error.mismatch <= 0.001, `mismatch ${error.mismatch}`);
          assert.ok(ids.mismatch <= 0.001, `ID mismatch ${ids.mismatch}`);
          assert.ok(fusedError.mismatch <= 0.001, `in the transfer: mismatch ${fusedError.mismatch}`);
          // The same clip coordinates, triangle by triangle; only the vertex order, so the depth within a few 24-bit steps, differs.
          for (const [label, d] of [
            ['EQUAL pass', fromPlain],
            ['in the transfer', fusedFromPlain],
          ] as const) {
            assert.ok(d.coverage <= 4, `${label}: ${d.coverage} px covered in one image only`);
            assert.ok(d.depth <= 2 ** -19, `${label}: depth ${d.depth} apart`);
          }
        }
      } finally {
        for (const p of [...plain, ...flipped]) releasePrimitives(device.gl, p);
      }
    });
  }

  test("the caller's gl.frontFace does not change the image", () => {
    const c = opencsgCases.widget;
    const { device, harness } = rig(size);
    const view = c.camera();
    const plain = c.products().map((p) => gpuPrimitives(device, p, view));
    try {
      for (const s of csgSettings.filter((x) => settings.has(x.label))) {
        const expected = harness.render(plain, s.options);
        device.state.push({ cull: { frontFace: 'cw' } });
        let underClockwise: ReturnType<typeof harness.render>;
        try {
          underClockwise = harness.render(plain, s.options);
        } finally {
          device.state.pop();
        }
        const differ = differingPixels(expected.shaded, underClockwise.shaded, { alpha: true });
        console.log(`widget ${s.label} under gl.frontFace(CW): ${differ} px differ`);
        assert.equal(differ, 0);
      }
    } finally {
      for (const p of plain) releasePrimitives(device.gl, p);
    }
  });
});

describe('a CSG solid under a mirroring transform in the scene graph', () => {
  const sceneSize = 160;
  const device = createHeadlessDevice(sceneSize, sceneSize);
  after(() => device.dispose());

  /** A block with a corner cut away by a smaller box at `cornerX`, under `transform`; `surface` shades it. */
  function render(name: string, cornerX: number, transform: object[], surface: object[]) {
    const file = {
      name,
      background: [0.1, 0.11, 0.14, 1],
      camera: { type: 'perspective', fovY: 0.8, near: 0.1, far: 100, position: [1.2, 2.6, 4.2], target: [0, 0.4, 0] },
      children: [
        { type: 'ambient-light', intensity: 0.15 },
        { type: 'directional-light', direction: [-0.4, -1, -0.6], intensity: 1 },
        {
          type: 'group',
          children: [
            ...surface,
            { type: 'material', diffuse: [0.9, 0.6, 0.2], specular: [0.3, 0.3, 0.3], shininess: 30 },
            { type: 'transform', translate: [0, 0.4, 0] },
            ...transform,
            {
              type: 'csg-subtraction',
              name: 'cut block',
              left: {
                type: 'csg-primitive',
                name: 'block',
                children: [{ type: 'shape', geometry: { type: 'box', size: 1.4 } }],
              },
              right: {
                type: 'csg-primitive',
                name: 'corner',
                children: [
                  { type: 'transform', translate: [cornerX, 0.45, 0.45] },
                  { type: 'shape', geometry: { type: 'box', size: 0.9 } },
                ],
              },
            },
          ],
        },
      ],
    };
    return renderCSGSceneFile(device, file, join('csg-mirroring-transform', `${name}.png`));
  }

  const paths = [
    { label: 'shaded in the transfer', surface: [], inTransfer: 1 },
    // An alpha cutoff makes the PBR program one that may discard: shaded with depth EQUAL after renderCSG.
    {
      label: 'shaded after renderCSG',
      surface: [{ type: 'pbr-shading', roughness: 0.5, alphaCutoff: 0 }],
      inTransfer: 0,
    },
  ];
  for (const path of paths) {
    test(`scale [-1, 1, 1] around the solid, ${path.label}: the image of the unmirrored solid cut at -x`, () => {
      const slug = path.inTransfer ? 'in-transfer' : 'equal-pass';
      const mirrored = render(`mirrored-${slug}`, 0.45, [{ type: 'transform', scale: [-1, 1, 1] }], path.surface);
      const plain = render(`plain-${slug}`, -0.45, [], path.surface);
      const differ = differingPixels(mirrored.pixels, plain.pixels, { alpha: true });
      const background = [26, 28, 36];
      let solid = 0;
      for (let i = 0; i < plain.pixels.length; i += 4)
        if ([0, 1, 2].some((c) => Math.abs(plain.pixels[i + c]! - background[c]!) > 4)) solid++;
      console.log(
        `${path.label}: ${differ} px differ from the unmirrored solid, which covers ${solid} px; ${mirrored.inTransfer} product(s) shaded in the transfer`,
      );
      assert.equal(mirrored.inTransfer, path.inTransfer);
      assert.ok(solid > 4000, `the solid shows (${solid} px)`);
      // Boxes mirrored are the same boxes; a quad split along the other diagonal could move an edge pixel.
      assert.ok(differ <= 4, `${differ} px differ`);
    });
  }
});

describe('a CSG solid under a mirroring transform, seen in mirrors', () => {
  const viewSize = 160;
  const device = createHeadlessDevice(viewSize, viewSize);
  after(() => device.dispose());
  const camera = new PerspectiveCamera({
    fovY: 0.8,
    near: 0.1,
    far: 50,
    position: [-1.6, 1.9, 3.2],
    target: [0.2, 1.0, -2],
  });

  /** A notched block under `scale [-1, 1, 1]` (the notch placed so the world solid is the same) or not. */
  function solid(mirrored: boolean, shading: 'standard' | 'pbr', alpha: number): Group {
    const material = () => new Material({ diffuse: [0.9, 0.6, 0.2], specular: [0.3, 0.3, 0.3], shininess: 30, alpha });
    return new Group([
      ...(shading === 'pbr' ? [new PBRShading({ roughness: 0.5, alphaCutoff: 0 })] : []),
      Transform.translate(0.9, 1.0, -0.9),
      ...(mirrored ? [Transform.scale(-1, 1, 1)] : []),
      new CSGSubtraction(
        new CSGPrimitive([new Shape(box({ size: 1.0 }), { name: 'block', attributes: [material()] })]),
        new CSGPrimitive([
          Transform.translate(mirrored ? 0.35 : -0.35, 0.35, 0),
          new Shape(box({ width: 0.6, height: 0.6, depth: 2 }), { name: 'notch', attributes: [material()] }),
        ]),
        { name: 'notched' },
      ),
    ]);
  }

  type View = 'camera only' | 'stencil mirror' | 'texture mirror' | 'environment mirror';
  function scene(view: View, content: SceneNode[], alpha: number): Scene {
    const black = new Material({ diffuse: [0, 0, 0], specular: [0, 0, 0] });
    const lights = [new AmbientLight({ intensity: 0.15 }), new DirectionalLight({ direction: [-0.4, -1, -0.6] })];
    const options = {
      background: [0.55, 0.62, 0.7, 1] as [number, number, number, number],
      ...(alpha < 1 ? { transparency: { technique: 'depth-peeling' as const, layers: 8 } } : {}),
    };
    if (view === 'camera only') return new Scene([...lights, ...content], options);
    if (view === 'environment mirror') {
      const mirror = new EnvironmentMirror({ brightness: 1, size: 128 });
      const ball = new Shape(sphere({ radius: 0.7, widthSegments: 64, heightSegments: 32 }), {
        name: 'chrome',
        attributes: [black],
      });
      return new Scene(
        [
          ...lights,
          new Mirrored({ mirror }),
          ...content,
          new Group([Transform.translate(0.3, 1.1, -2.6), mirror, ball]),
        ],
        options,
      );
    }
    const mirror = new PlanarMirror({ brightness: 1, technique: view === 'stencil mirror' ? 'stencil' : 'texture' });
    const pane = new Shape(plane({ width: 6, height: 3 }), { name: 'mirror', attributes: [black] });
    return new Scene(
      [...lights, new Mirrored({ mirror }), ...content, new Group([Transform.translate(0, 1.5, -2), mirror, pane])],
      options,
    );
  }

  function render(s: Scene, png: string): Uint8Array {
    const renderer = new Renderer(device);
    try {
      renderer.render(s, camera);
      const pixels = device.readPixels();
      writePng(join(outputDir, 'csg-mirroring-transform', `${png}.png`), {
        width: viewSize,
        height: viewSize,
        data: pixels,
      });
      return pixels;
    } finally {
      renderer.dispose();
    }
  }

  const paths = [
    { label: 'shaded in the transfer', shading: 'standard', alpha: 1 },
    { label: 'shaded after renderCSG', shading: 'pbr', alpha: 1 },
    { label: 'transparent, peeled', shading: 'standard', alpha: 0.5 },
  ] as const;
  /** Per pixel, whether `a` and `b` differ by more than 8 levels in a colour channel. */
  const changed = (a: Uint8Array, b: Uint8Array) =>
    Array.from({ length: a.length / 4 }, (_, p) => [0, 1, 2].some((c) => Math.abs(a[p * 4 + c]! - b[p * 4 + c]!) > 8));
  for (const path of paths) {
    const seenDirectly = () => {
      const slug = `camera-only-${path.shading}-${path.alpha}`;
      return changed(
        render(scene('camera only', [solid(false, path.shading, path.alpha)], path.alpha), `view-${slug}-plain`),
        render(scene('camera only', [], path.alpha), `view-${slug}-empty`),
      );
    };
    for (const view of ['camera only', 'stencil mirror', 'texture mirror', 'environment mirror'] as const)
      test(`${view}, ${path.label}: the image of the unmirrored twin${view === 'camera only' ? '' : ', the solid reflected'}`, () => {
        const slug = `${view.replace(/ /g, '-')}-${path.shading}-${path.alpha}`;
        const mirrored = render(
          scene(view, [solid(true, path.shading, path.alpha)], path.alpha),
          `view-${slug}-mirrored`,
        );
        const plain = render(scene(view, [solid(false, path.shading, path.alpha)], path.alpha), `view-${slug}-plain`);
        const empty = render(scene(view, [], path.alpha), `view-${slug}-empty`);
        const differ = differingPixels(mirrored, plain, { alpha: true });
        const direct = seenDirectly();
        // Pixels the solid changes in this view where the camera does not see it itself: its reflection.
        const reflected = changed(plain, empty).filter((c, p) => c && !direct[p]).length;
        const directPixels = direct.filter(Boolean).length;
        console.log(
          `${view}, ${path.label}: ${differ} px differ from the twin; the solid covers ${directPixels} px, its reflection ${reflected}`,
        );
        assert.ok(directPixels > 1500, `the solid shows (${directPixels} px)`);
        // The ball, a convex mirror, shows the block small.
        const least = { 'camera only': 0, 'stencil mirror': 500, 'texture mirror': 500, 'environment mirror': 30 }[
          view
        ];
        assert.ok(reflected >= least, `the reflection shows (${reflected} px, at least ${least})`);
        assert.ok(differ <= 4, `${differ} px differ`);
      });
  }
});
