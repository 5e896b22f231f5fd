import assert from 'node:assert/strict';
import { after, describe, test } from 'node:test';
import { mat4, vec3, vec4 } from 'gl-matrix';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { OrthographicCamera, PerspectiveCamera, type Camera } from '../src/scene/camera.js';
import { linearToSrgb, srgbToLinear } from '../src/scene/color.js';
import { box, plane, sphere } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import { DirectionalLight } from '../src/scene/light.js';
import { Mirrored, PlanarMirror } from '../src/scene/mirror.js';
import type { SceneNode } from '../src/scene/node.js';
import { EdgeEnhancement, GoochShading, HatchingShading } from '../src/scene/npr-shading.js';
import { Scene } from '../src/scene/scene.js';
import { ShadowCasting, Shadowed } from '../src/scene/shadow.js';
import { Shape } from '../src/scene/shape.js';
import { ToonShading, type SurfaceShading } from '../src/scene/surface-shading.js';
import { Transform } from '../src/scene/transform.js';
import { Renderer } from '../src/renderer.js';
import { compareImages } from './helpers/image-compare.js';

const device = createHeadlessDevice(64, 64);
after(() => device.dispose());

const encode = (linear: number) => 255 * linearToSrgb(Math.min(1, Math.max(0, linear)));
const lin = (c: readonly number[]) => c.map(srgbToLinear);

function render(
  scene: Scene,
  camera: Camera,
  size: number,
  renderer = new Renderer(device),
): { pixels: Uint8Array; explain: string; renderer: Renderer } {
  device.resize(size, size);
  renderer.render(scene, camera);
  return { pixels: device.readPixels(), explain: renderer.explain(), renderer };
}

describe('GoochShading', () => {
  test('a sphere matches the Gooch model evaluated per pixel from the analytic normal', () => {
    const size = 64,
      radius = 0.8;
    const camera = new OrthographicCamera({
      left: -1,
      right: 1,
      bottom: -1,
      top: 1,
      near: 1,
      far: 20,
      position: [0, 0, 10],
      target: [0, 0, 0],
    });
    const gooch = new GoochShading({ warm: [0.66, 0.66, 0], cool: [0, 0, 0.66], alpha: 0.25, beta: 0.5 });
    const material = { diffuse: [0.8, 0.3, 0.2] as const, specular: [0.3, 0.3, 0.3] as const, shininess: 32 };
    // From the right and a little behind: the visible half has lit and unlit parts.
    const direction = vec3.normalize(vec3.create(), [-1, -0.3, 0.4]);
    const scene = new Scene([
      new DirectionalLight({ direction: [direction[0], direction[1], direction[2]] }),
      gooch,
      new Shape(sphere({ radius, widthSegments: 96, heightSegments: 48 }), { material }),
    ]);
    const { pixels, renderer } = render(scene, camera, size);
    renderer.dispose();
    const l = vec3.negate(vec3.create(), direction);
    const h = vec3.normalize(vec3.create(), vec3.add(vec3.create(), l, [0, 0, 1]));
    const kd = lin(material.diffuse),
      ks = lin(material.specular);
    const warm = lin(gooch.warm).map((c, i) => c + gooch.beta * kd[i]!);
    const cool = lin(gooch.cool).map((c, i) => c + gooch.alpha * kd[i]!);
    let max = 0,
      sum = 0,
      count = 0;
    let litWarm = 0,
      unlitCool = 0,
      lit = 0,
      unlit = 0;
    const pixelSize = 2 / size;
    for (let y = 0; y < size; y++) {
      for (let x = 0; x < size; x++) {
        const px = -1 + (x + 0.5) * pixelSize,
          py = -1 + (y + 0.5) * pixelSize;
        const r = Math.hypot(px, py);
        // The tessellated rim differs from the analytic one; compare 2 pixels inside it.
        if (r > radius - 2 * pixelSize) continue;
        const n = [px / radius, py / radius, Math.sqrt(radius * radius - r * r) / radius];
        const nl = n[0]! * l[0] + n[1]! * l[1] + n[2]! * l[2];
        const t = (1 + nl) / 2;
        const spec = nl > 0 ? Math.max(0, n[0]! * h[0] + n[1]! * h[1] + n[2]! * h[2]) ** material.shininess : 0;
        const at = (y * size + x) * 4;
        for (let c = 0; c < 3; c++) {
          const expected = encode(cool[c]! + t * (warm[c]! - cool[c]!) + ks[c]! * spec);
          const e = Math.abs(pixels[at + c]! - expected);
          max = Math.max(max, e);
          sum += e;
          count++;
        }
        // Warm: red and green above blue; cool: blue above red and green.
        const [R, G, B] = [pixels[at]!, pixels[at + 1]!, pixels[at + 2]!];
        if (nl > 0.5) {
          lit++;
          if (R > B && G > B) litWarm++;
        }
        if (nl < -0.5) {
          unlit++;
          if (B > R && B > G) unlitCool++;
        }
      }
    }
    const mean = sum / count;
    console.log(
      `Gooch sphere vs analytic: max ${max.toFixed(2)}, mean ${mean.toFixed(3)} (8-bit levels, ${count / 3} pixels); warm where lit ${litWarm}/${lit}, cool where unlit ${unlitCool}/${unlit}`,
    );
    // Tolerance: the mesh's interpolated normals against the exact sphere's, plus rounding.
    assert.ok(max <= 2, `max error ${max} > 2 levels`);
    assert.ok(mean <= 0.5, `mean error ${mean} > 0.5 levels`);
    assert.ok(lit > 50 && litWarm === lit, 'warm where the light falls');
    assert.ok(unlit > 50 && unlitCool === unlit, 'cool where it does not');
  });

  test('a transparent Gooch material blends like a standard one: half its opaque colour over black', () => {
    const size = 32;
    const camera = new OrthographicCamera({
      left: -1,
      right: 1,
      bottom: -1,
      top: 1,
      near: 1,
      far: 20,
      position: [0, 0, 10],
      target: [0, 0, 0],
    });
    const ball = (alpha: number) =>
      new Scene([
        new DirectionalLight({ direction: [-1, -0.3, 0.4] }),
        new GoochShading(),
        new Shape(sphere({ radius: 0.8, widthSegments: 64, heightSegments: 32 }), {
          material: { diffuse: [0.8, 0.3, 0.2], alpha },
        }),
      ]);
    const renderer = new Renderer(device);
    const opaque = render(ball(1), camera, size, renderer).pixels;
    const glass = render(ball(0.5), camera, size, renderer);
    renderer.dispose();
    let max = 0,
      covered = 0;
    for (let i = 0; i < size * size; i++) {
      if (opaque[i * 4]! + opaque[i * 4 + 1]! + opaque[i * 4 + 2]! === 0) continue;
      covered++;
      for (let c = 0; c < 3; c++)
        max = Math.max(max, Math.abs(glass.pixels[i * 4 + c]! - encode(0.5 * srgbToLinear(opaque[i * 4 + c]! / 255))));
    }
    console.log(
      `transparent Gooch sphere vs half its opaque colour (linear): max ${max.toFixed(2)} levels over ${covered} pixels`,
    );
    assert.ok(covered > 300);
    // Tolerance: the opaque image's 8-bit rounding, halved and re-encoded, plus the blend's own.
    assert.ok(max <= 1.5, `max ${max}`);
    assert.match(glass.explain, /transparency \[full-shading\]/);
  });

  for (const technique of ['stencil', 'texture'] as const) {
    test(`a planar mirror (${technique}) shows a Gooch shape with its cool tones`, () => {
      const size = 64;
      const camera = new PerspectiveCamera({
        fovY: 0.9,
        near: 0.1,
        far: 50,
        position: [0, 1.6, 5],
        target: [0, 0.2, 0],
      });
      const bluish = (shading: SurfaceShading | null) => {
        const mirror = new PlanarMirror({ brightness: 0.9, technique });
        const { pixels, explain, renderer } = render(
          new Scene([
            new DirectionalLight({ direction: [-1, -0.3, 0.2] }),
            new Group([
              Transform.rotate(-Math.PI / 2, [1, 0, 0]),
              mirror,
              new Shape(plane({ width: 8, height: 8 }), { material: { diffuse: [0.5, 0.5, 0.5] } }),
            ]),
            new Mirrored({ mirror }),
            ...(shading ? [shading] : []),
            Transform.translate(0, 1, 0),
            new Shape(sphere({ radius: 0.6 }), { material: { diffuse: [0.8, 0.3, 0.2] } }),
          ]),
          camera,
          size,
        );
        renderer.dispose();
        // Rows below the sphere's lowest point show the floor: the mirror and what it reflects.
        let n = 0;
        for (let y = 0; y < size * 0.45; y++)
          for (let x = 0; x < size; x++) {
            const at = (y * size + x) * 4;
            if (pixels[at + 2]! > pixels[at]! + 20) n++;
          }
        return { n, explain };
      };
      const gooch = bluish(new GoochShading()),
        standard = bluish(null);
      console.log(
        `mirror (${technique}): ${gooch.n} bluish reflection pixels of a Gooch sphere, ${standard.n} of a standard one`,
      );
      assert.match(gooch.explain, technique === 'stencil' ? /StencilMirrorTechnique/ : /TextureMirrorTechnique/);
      assert.ok(gooch.n > 20, 'the reflection is Gooch-shaded');
      assert.equal(standard.n, 0);
    });
  }

  test('bad options are refused naming the attribute and property', () => {
    assert.throws(
      () => new GoochShading({ alpha: 1.5 }),
      /GoochShading #\d+\.alpha: expected number in \[0,1\], got 1\.5/,
    );
    assert.throws(() => new GoochShading({ warm: [2, 0, 0] }), /GoochShading #\d+\.warm: expected sRGB colour/);
    assert.throws(() => new GoochShading({ b: 0.4 } as never), /GoochShading #\d+\.b: is not an option; use "cool"/);
    const g = new GoochShading();
    assert.throws(() => {
      g.beta = -1;
    }, /beta: expected number in \[0,1\]/);
    assert.equal(g.beta, 0.6, 'a refused value leaves the attribute as it was');
  });
});

describe('HatchingShading', () => {
  const size = 64;
  const camera = new OrthographicCamera({
    left: -1,
    right: 1,
    bottom: -1,
    top: 1,
    near: 1,
    far: 20,
    position: [0, 0, 10],
    target: [0, 0, 0],
  });
  const ink = [0, 0, 0] as const,
    paper = [1, 1, 1] as const;
  const wall = (intensity: number, shift = 0) =>
    new Scene([
      new DirectionalLight({ direction: [0, 0, -1], intensity }),
      new HatchingShading({ ink, paper, spacing: 6 }),
      Transform.translate(shift, 0, 0),
      new Shape(plane({ width: 6, height: 6 }), { material: { diffuse: [1, 1, 1], specular: [0, 0, 0] } }),
    ]);
  const inkMask = (pixels: Uint8Array) => Array.from({ length: size * size }, (_, i) => pixels[i * 4]! < 128);

  test('stroke coverage rises as the light dims, from bare paper in full light', () => {
    const renderer = new Renderer(device);
    const levels = [1, 0.8, 0.6, 0.4, 0.25, 0.12, 0.05, 0];
    const coverage = levels.map((intensity) => {
      const mask = inkMask(render(wall(intensity), camera, size, renderer).pixels);
      return mask.filter(Boolean).length / mask.length;
    });
    renderer.dispose();
    console.log(
      `hatching coverage by light intensity: ${levels.map((l, i) => `${l}: ${(coverage[i]! * 100).toFixed(1)}%`).join(', ')}`,
    );
    assert.ok(coverage[0]! < 0.005, 'full light is bare paper');
    for (let i = 1; i < levels.length; i++)
      assert.ok(coverage[i]! >= coverage[i - 1]!, `coverage falls from ${levels[i - 1]} to ${levels[i]}`);
    assert.ok(coverage[levels.length - 1]! > 0.6, 'no light is mostly ink');
    assert.ok(coverage[levels.length - 1]! - coverage[1]! > 0.4);
  });

  test('light hatching has one stroke direction; dark hatching crosses it', () => {
    const renderer = new Renderer(device);
    // Strokes of the first layer run along (1, -1): a pixel equals its neighbour one step along it.
    const alongFirst = (mask: boolean[]) => {
      let same = 0,
        total = 0;
      for (let y = 1; y < size; y++)
        for (let x = 0; x < size - 1; x++) {
          total++;
          if (mask[y * size + x] === mask[(y - 1) * size + x + 1]) same++;
        }
      return same / total;
    };
    const light = alongFirst(inkMask(render(wall(0.55), camera, size, renderer).pixels));
    const dark = alongFirst(inkMask(render(wall(0.02), camera, size, renderer).pixels));
    renderer.dispose();
    console.log(
      `hatching: share of pixels equal along the first stroke direction: light ${(light * 100).toFixed(1)}%, dark ${(dark * 100).toFixed(1)}%`,
    );
    assert.ok(light > 0.99, 'one direction only');
    assert.ok(dark < 0.9, 'crossing strokes');
  });

  test('strokes move with the shape across the screen', () => {
    const renderer = new Renderer(device);
    const still = inkMask(render(wall(0.3), camera, size, renderer).pixels);
    // 4 pixels to the right: 4 × 2/64 units.
    const moved = inkMask(render(wall(0.3, 0.125), camera, size, renderer).pixels);
    renderer.dispose();
    let differ = 0;
    for (let y = 0; y < size; y++)
      for (let x = 0; x < size - 4; x++) if (still[y * size + x] !== moved[y * size + x + 4]) differ++;
    console.log(`hatching: pixels differing after a 4-pixel shift, compared shifted: ${differ}`);
    assert.equal(differ, 0);
    assert.throws(
      () => new HatchingShading({ spacing: 2 }),
      /HatchingShading #\d+\.spacing: expected number in \[3,64\], got 2/,
    );
  });
});

/** Per pixel (rows bottom to top): -1 for background, else the face (0–5) of the box the ray meets first. */
function boxFaces(camera: Camera, size: number, world: mat4, half: number): Int8Array {
  const viewProjection = mat4.multiply(mat4.create(), camera.projectionMatrix(1), camera.viewMatrix());
  const toObject = mat4.invert(mat4.create(), mat4.multiply(mat4.create(), viewProjection, world))!;
  const faces = new Int8Array(size * size).fill(-1);
  const unproject = (x: number, y: number, z: number) => {
    const p = vec4.transformMat4(vec4.create(), [x, y, z, 1], toObject);
    return [p[0] / p[3], p[1] / p[3], p[2] / p[3]];
  };
  for (let y = 0; y < size; y++) {
    for (let x = 0; x < size; x++) {
      const nx = ((x + 0.5) / size) * 2 - 1,
        ny = ((y + 0.5) / size) * 2 - 1;
      const a = unproject(nx, ny, -1),
        b = unproject(nx, ny, 1);
      let enter = -Infinity,
        exit = Infinity,
        face = -1;
      for (let axis = 0; axis < 3; axis++) {
        const o = a[axis]!,
          d = b[axis]! - a[axis]!;
        if (Math.abs(d) < 1e-12) {
          if (Math.abs(o) > half) exit = -Infinity;
          continue;
        }
        let t0 = (-half - o) / d,
          t1 = (half - o) / d;
        let f = axis * 2;
        if (t0 > t1) {
          [t0, t1] = [t1, t0];
          f = axis * 2 + 1;
        }
        if (t0 > enter) {
          enter = t0;
          face = f;
        }
        exit = Math.min(exit, t1);
      }
      if (enter <= exit && exit > 0) faces[y * size + x] = face;
    }
  }
  return faces;
}

/** Distance in pixels (Chebyshev) from each pixel to the nearest pixel where `marked` holds, up to `limit`. */
function distanceTo(marked: (i: number) => boolean, size: number, limit: number): Uint8Array {
  const d = new Uint8Array(size * size).fill(limit + 1);
  for (let y = 0; y < size; y++)
    for (let x = 0; x < size; x++) {
      if (!marked(y * size + x)) continue;
      for (let dy = -limit; dy <= limit; dy++)
        for (let dx = -limit; dx <= limit; dx++) {
          const X = x + dx,
            Y = y + dy;
          if (X < 0 || Y < 0 || X >= size || Y >= size) continue;
          const i = Y * size + X;
          d[i] = Math.min(d[i]!, Math.max(Math.abs(dx), Math.abs(dy)));
        }
    }
  return d;
}

describe('EdgeEnhancement', () => {
  const size = 96;
  const camera = new PerspectiveCamera({ fovY: 0.7, near: 0.5, far: 50, position: [2.2, 1.8, 3], target: [0, 0, 0] });
  const green = [0, 1, 0] as const;
  const world = mat4.fromYRotation(mat4.create(), 0.3);
  const enhancedBox = () =>
    new Group([
      new EdgeEnhancement({ color: green, width: 2 }),
      new Transform(world),
      new Shape(box({ size: 1 }), { material: { diffuse: [0.5, 0.5, 0.6] } }),
    ]);
  const isLine = (pixels: Uint8Array, i: number) =>
    pixels[i * 4 + 1]! > 200 && pixels[i * 4]! < 60 && pixels[i * 4 + 2]! < 60;

  test('lines lie on the analytic silhouette and crease edges of a box, none in flat interiors', () => {
    const { pixels, explain, renderer } = render(
      new Scene([new DirectionalLight({ direction: [-0.5, -1, -0.8] }), enhancedBox()]),
      camera,
      size,
    );
    renderer.dispose();
    const faces = boxFaces(camera, size, world, 0.5);
    // An analytic edge pixel: its face differs from a 4-neighbour's (background counts).
    const edge = (i: number) => {
      const x = i % size,
        y = (i - x) / size;
      return [
        [1, 0],
        [-1, 0],
        [0, 1],
        [0, -1],
      ].some(([dx, dy]) => {
        const X = x + dx!,
          Y = y + dy!;
        return X >= 0 && Y >= 0 && X < size && Y < size && faces[Y * size + X] !== faces[i];
      });
    };
    const toEdge = distanceTo(edge, size, 4);
    const toLine = distanceTo((i) => isLine(pixels, i), size, 4);
    let lines = 0,
      strayLines = 0,
      edges = 0,
      missedEdges = 0,
      interior = 0,
      interiorLines = 0;
    for (let i = 0; i < size * size; i++) {
      if (isLine(pixels, i)) {
        lines++;
        if (toEdge[i]! > 2) strayLines++;
      }
      if (edge(i)) {
        edges++;
        if (toLine[i]! > 1) missedEdges++;
      }
      if (toEdge[i]! > 3 && faces[i]! >= 0) {
        interior++;
        if (isLine(pixels, i)) interiorLines++;
      }
    }
    console.log(
      `edge enhancement on a box: ${lines} line pixels, ${((100 * strayLines) / lines).toFixed(2)}% farther than 2 px from an analytic edge; ${edges} edge pixels, ${((100 * missedEdges) / edges).toFixed(2)}% farther than 1 px from a line; ${interiorLines} of ${interior} interior pixels drawn`,
    );
    assert.ok(lines > 200);
    assert.ok(strayLines / lines <= 0.01, 'lines only at edges');
    assert.ok(missedEdges / edges <= 0.02, 'every edge, creases included, gets a line');
    assert.equal(interiorLines, 0, 'no line in a flat interior');
    assert.match(explain, /edge-enhancement:geometry \[non-shading\] by EdgeEnhancementTechnique/);
    assert.match(
      explain,
      /edge-enhancement:detect \[non-shading\].*\n\s+reads texture "edge-enhancement:geometry"; writes texture "edge-enhancement:edges"/,
    );
    assert.match(
      explain,
      /edge-enhancement:lines \[non-shading\].*\n\s+reads texture "edge-enhancement:edges"; writes colour \(over\)/,
    );
  });

  test('an occluded enhanced shape shows no lines where it is hidden; the occluder gets none of its own', () => {
    const occluder = new Group([
      Transform.translate(0.45, 0.3, 1.2),
      new Shape(box({ size: 0.9 }), { material: { diffuse: [0.6, 0.3, 0.3] } }),
    ]);
    const light = new DirectionalLight({ direction: [-0.5, -1, -0.8] });
    const renderer = new Renderer(device);
    const hidden = render(new Scene([light, enhancedBox(), occluder]), camera, size, renderer).pixels;
    const open = render(new Scene([light, enhancedBox()]), camera, size, renderer).pixels;
    const alone = render(new Scene([light, occluder]), camera, size, renderer).pixels;
    renderer.dispose();
    // The occluder's pixels, from the image of it alone (the background there is black).
    const covered = (i: number) => alone[i * 4]! + alone[i * 4 + 1]! + alone[i * 4 + 2]! > 0;
    const outside = distanceTo((i) => !covered(i), size, 4);
    let inner = 0,
      hiddenLines = 0,
      openLines = 0;
    for (let i = 0; i < size * size; i++) {
      if (outside[i]! <= 3) continue;
      inner++;
      if (isLine(hidden, i)) hiddenLines++;
      if (isLine(open, i)) openLines++;
    }
    // The occluder's own outline gets lines only where it meets the enhanced box's visible pixels.
    const faces = boxFaces(camera, size, world, 0.5);
    const toVisibleBox = distanceTo((i) => faces[i]! >= 0 && !covered(i), size, 4);
    let lines = 0,
      farLines = 0;
    for (let i = 0; i < size * size; i++)
      if (isLine(hidden, i)) {
        lines++;
        if (toVisibleBox[i]! > 2) farLines++;
      }
    console.log(
      `occlusion: ${inner} pixels inside the occluder; lines there ${hiddenLines} (without the occluder: ${openLines}); ${farLines} of ${lines} line pixels farther than 2 px from the visible enhanced box`,
    );
    assert.ok(openLines > 20, 'the test region does hold edges of the enhanced box');
    assert.equal(hiddenLines, 0);
    assert.equal(farLines, 0);
  });

  test('the line width follows the option, 1 to 4 pixels', () => {
    const renderer = new Renderer(device);
    const light = new DirectionalLight({ direction: [-0.5, -1, -0.8] });
    const counts = [1, 2, 3, 4].map((width) => {
      const scene = new Scene([
        light,
        new EdgeEnhancement({ color: green, width }),
        new Transform(world),
        new Shape(box({ size: 1 }), { material: { diffuse: [0.5, 0.5, 0.6] } }),
      ]);
      const { pixels } = render(scene, camera, size, renderer);
      let n = 0;
      for (let i = 0; i < size * size; i++) if (isLine(pixels, i)) n++;
      return n;
    });
    renderer.dispose();
    const ratios = counts.map((n) => n / counts[0]!);
    console.log(
      `line pixels by width 1-4: ${counts.join(', ')} (ratios ${ratios.map((r) => r.toFixed(2)).join(', ')})`,
    );
    // Corners and the ends of lines make the band a little more than proportional.
    for (const [i, r] of ratios.entries())
      assert.ok(Math.abs(r - (i + 1)) <= 0.25 * (i + 1), `width ${i + 1}: ${r.toFixed(2)}× the 1-pixel line`);
  });

  test('the depth threshold is relative to the depth; the normal threshold is the crease angle', () => {
    const renderer = new Renderer(device);
    const ortho = new OrthographicCamera({
      left: -1,
      right: 1,
      bottom: -1,
      top: 1,
      near: 1,
      far: 20,
      position: [0, 0, 10],
      target: [0, 0, 0],
    });
    const light = new DirectionalLight({ direction: [0, 0, -1] });
    // A tile 0.5 in front of a wall 10 away: a jump of 0.5 / 9.5 = 5.3 % of the depth, with equal normals.
    const lines = (edge: EdgeEnhancement) => {
      const { pixels } = render(
        new Scene([
          light,
          new Shape(plane({ width: 4, height: 4 }), { material: { diffuse: [0.5, 0.5, 0.5] } }),
          edge,
          Transform.translate(0, 0, 0.5),
          new Shape(plane({ width: 1, height: 1 }), { material: { diffuse: [0.8, 0.8, 0.8] } }),
        ]),
        ortho,
        64,
        renderer,
      );
      let n = 0;
      for (let i = 0; i < 64 * 64; i++) if (isLine(pixels, i)) n++;
      return n;
    };
    const below = lines(new EdgeEnhancement({ color: green, width: 1, depthThreshold: 0.04 }));
    const above = lines(new EdgeEnhancement({ color: green, width: 1, depthThreshold: 0.07 }));
    // Creases of the box: 90°; a threshold above that leaves the silhouette only.
    const boxLines = (normalThreshold: number) => {
      const { pixels } = render(
        new Scene([
          light,
          new EdgeEnhancement({ color: green, width: 1, normalThreshold }),
          new Transform(world),
          new Shape(box({ size: 1 })),
        ]),
        camera,
        size,
        renderer,
      );
      const faces = boxFaces(camera, size, world, 0.5);
      const silhouette = distanceTo((i) => faces[i]! < 0, size, 4);
      let crease = 0,
        outline = 0;
      for (let i = 0; i < size * size; i++)
        if (isLine(pixels, i)) {
          if (silhouette[i]! > 2) crease++;
          else outline++;
        }
      return { crease, outline };
    };
    const sharp = boxLines(80),
      blunt = boxLines(100);
    renderer.dispose();
    console.log(
      `tile 5.3 % in front of a wall: ${below} line pixels at threshold 4 %, ${above} at 7 %; box creases (90°): ${sharp.crease} line pixels at threshold 80°, ${blunt.crease} at 100° (outline ${sharp.outline}, ${blunt.outline})`,
    );
    assert.ok(below >= 4 * 30, 'the tile is outlined when its jump exceeds the threshold');
    assert.equal(above, 0, 'and not when it does not');
    assert.ok(sharp.crease > 50);
    // What remains is next to the face seen at a grazing angle, where one pixel spans a
    // depth step beyond the depth threshold (see docs/surface-shading.md).
    assert.ok(blunt.crease * 4 <= sharp.crease, 'creases below the angle threshold are mostly not drawn');
    assert.ok(blunt.outline > 100, 'the silhouette stays');
  });

  test('a plane at a grazing angle has no lines inside; two attributes draw their own colours', () => {
    const renderer = new Renderer(device);
    const light = new DirectionalLight({ direction: [-0.5, -1, -0.8] });
    const low = new PerspectiveCamera({ fovY: 0.8, near: 0.1, far: 100, position: [0, 0.3, 6], target: [0, 0, 0] });
    const { pixels: floorPixels } = render(
      new Scene([
        light,
        new EdgeEnhancement({ color: green, width: 2 }),
        Transform.rotate(-Math.PI / 2, [1, 0, 0]),
        new Shape(plane({ width: 40, height: 40 }), { material: { diffuse: [0.6, 0.6, 0.6] } }),
      ]),
      low,
      size,
      renderer,
    );
    // The plane fills the lower half up to its far edge, well above the middle row.
    let floorLines = 0,
      floorRows = 0;
    for (let y = 0; y < size / 2 - 4; y++) {
      floorRows++;
      for (let x = 0; x < size; x++) if (isLine(floorPixels, y * size + x)) floorLines++;
    }
    const red = [1, 0, 0] as const;
    const { pixels } = render(
      new Scene([
        light,
        new Group([
          new EdgeEnhancement({ color: green, width: 2 }),
          Transform.translate(-0.8, 0, 0),
          new Shape(box({ size: 0.7 })),
        ]),
        new Group([
          new EdgeEnhancement({ color: red, width: 2 }),
          Transform.translate(0.8, 0, 0),
          new Shape(box({ size: 0.7 })),
        ]),
      ]),
      camera,
      size,
      renderer,
    );
    const explain = renderer.explain();
    renderer.dispose();
    let greenLeft = 0,
      greenRight = 0,
      redLeft = 0,
      redRight = 0;
    for (let y = 0; y < size; y++)
      for (let x = 0; x < size; x++) {
        const i = y * size + x,
          at = i * 4;
        const isRed = pixels[at]! > 200 && pixels[at + 1]! < 60 && pixels[at + 2]! < 60;
        const left = x < size / 2;
        if (isLine(pixels, i)) left ? greenLeft++ : greenRight++;
        if (isRed) left ? redLeft++ : redRight++;
      }
    console.log(
      `grazing plane: ${floorLines} line pixels in ${floorRows} rows of it; two attributes: green ${greenLeft} left / ${greenRight} right, red ${redLeft} left / ${redRight} right`,
    );
    assert.equal(floorLines, 0);
    assert.ok(greenLeft > 100 && redRight > 100);
    assert.ok(greenRight === 0 && redLeft === 0, 'each attribute outlines only its shapes');
    assert.match(explain, /edge-enhancement:lines .*: widens the marks into lines \(2 px, 2 px\) of 2 edge styles/);
  });

  test('lines belong to the opaque image: transparency blends over them and hides none', () => {
    const renderer = new Renderer(device);
    const light = new DirectionalLight({ direction: [-0.5, -1, -0.8] });
    const shapes = (glass: boolean, lines: boolean) =>
      new Scene([
        light,
        ...(lines ? [new EdgeEnhancement({ color: green, width: 2 })] : []),
        new Transform(world),
        new Shape(box({ size: 1 })),
        ...(glass
          ? [
              Transform.translate(0, 0, 1.2),
              new Shape(box({ size: 1.6 }), { material: { diffuse: [1, 0, 0], alpha: 0.5 } }),
            ]
          : []),
      ]);
    // Pixels the lines change, by more than 30 levels in a channel.
    const changed = (glass: boolean) => {
      const a = render(shapes(glass, true), camera, size, renderer);
      const b = render(shapes(glass, false), camera, size, renderer).pixels;
      let n = 0;
      for (let i = 0; i < size * size; i++)
        if ([0, 1, 2].some((c) => Math.abs(a.pixels[i * 4 + c]! - b[i * 4 + c]!) > 30)) n++;
      return { n, explain: a.explain };
    };
    const open = changed(false).n;
    const behindGlass = changed(true);
    const passes = [...behindGlass.explain.matchAll(/^\d+\. (\S+) /gm)].map((m) => m[1]);
    renderer.dispose();
    console.log(
      `pixels the lines change: ${open} in the open, ${behindGlass.n} behind glass; passes ${passes.join(', ')}`,
    );
    assert.ok(passes.indexOf('edge-enhancement:lines') < passes.indexOf('transparency'));
    assert.ok(behindGlass.n >= open * 0.9, 'the glass hides no line');
  });

  test('attributes with equal settings share an edge style; more than 64 distinct ones are refused', () => {
    const renderer = new Renderer(device);
    const light = new DirectionalLight({ direction: [-0.5, -1, -0.8] });
    const row = (make: (i: number) => EdgeEnhancement, n: number) =>
      new Scene([
        light,
        ...Array.from(
          { length: n },
          (_, i) =>
            new Group([
              make(i),
              Transform.translate((i % 8) * 0.3 - 1, Math.floor(i / 8) * 0.3 - 1, 0),
              new Shape(box({ size: 0.2 })),
            ]),
        ),
      ]);
    const same = render(
      row(() => new EdgeEnhancement({ width: 2 }), 25),
      camera,
      size,
      renderer,
    ).explain;
    assert.match(same, /of 1 edge style\b/);
    assert.match(same, /marking the 25 shape instances under EdgeEnhancement/);
    assert.throws(
      () =>
        render(
          row((i) => new EdgeEnhancement({ normalThreshold: 10 + i }), 65),
          camera,
          size,
          renderer,
        ),
      /EdgeEnhancement #\d+: a frame takes at most 64 EdgeEnhancement attributes with distinct settings/,
    );
    const { pixels } = render(
      row(() => new EdgeEnhancement(), 4),
      camera,
      size,
      renderer,
    );
    assert.ok(
      pixels.some((v, i) => i % 4 !== 3 && v > 0),
      'the renderer draws the next frame',
    );
    renderer.dispose();
  });

  test('a context without float render targets refuses EdgeEnhancement by name and stays usable', () => {
    const renderer = new Renderer(device);
    const light = new DirectionalLight({ direction: [-0.5, -1, -0.8] });
    const real = Object.getOwnPropertyDescriptor(Object.getPrototypeOf(device), 'capabilities')!;
    Object.defineProperty(device, 'capabilities', {
      configurable: true,
      get: () => ({ ...real.get!.call(device), floatRenderTargets: false }),
    });
    try {
      const edges = new EdgeEnhancement({ name: 'outline' });
      assert.throws(
        () => render(new Scene([light, edges, new Shape(box())]), camera, size, renderer),
        /EdgeEnhancement "outline" needs float render targets \(EXT_color_buffer_float\)/,
      );
      const { pixels } = render(new Scene([light, new GoochShading(), new Shape(box())]), camera, size, renderer);
      assert.ok(
        pixels.some((v, i) => i % 4 !== 3 && v > 0),
        'the next frame renders',
      );
    } finally {
      delete (device as { capabilities?: unknown }).capabilities;
      renderer.dispose();
    }
  });

  test('without an EdgeEnhancement there is no edge pass, target or program', () => {
    const light = new DirectionalLight({ direction: [-0.5, -1, -0.8] });
    const renderer = new Renderer(device);
    const plain = render(new Scene([light, new GoochShading(), new Shape(box())]), camera, size, renderer);
    const programs = renderer.stats.programs,
      targets = renderer.stats.renderTargets;
    assert.doesNotMatch(plain.explain, /edge-enhancement/);
    assert.match(plain.explain, /left out: EdgeEnhancementTechnique \(no shape is under an EdgeEnhancement\)/);
    const edges = render(new Scene([light, new EdgeEnhancement(), new Shape(box())]), camera, size, renderer);
    assert.match(edges.explain, /edge-enhancement:geometry/);
    console.log(
      `programs ${programs} → ${renderer.stats.programs}, render targets ${targets} → ${renderer.stats.renderTargets}`,
    );
    assert.equal(
      renderer.stats.renderTargets,
      targets + 2,
      'an rgba16f target for the geometry, an rgba8 one for the marks',
    );
    assert.ok(renderer.stats.programs >= programs + 3, 'the geometry, detection and lines programs');
    renderer.dispose();
    assert.throws(
      () => new EdgeEnhancement({ width: 5 }),
      /EdgeEnhancement #\d+\.width: expected integer in \[1,4\], got 5/,
    );
    assert.throws(
      () => new EdgeEnhancement({ normalThreshold: 0 }),
      /normalThreshold: expected number in \[1,179\], got 0/,
    );
    assert.throws(
      () => new EdgeEnhancement({ threshold: 0.1 } as never),
      /threshold: is not an option; use "depthThreshold" and "normalThreshold"/,
    );
  });
});

describe('NPR shading ignores shadows (§3.8.1)', () => {
  const size = 48;
  const camera = new OrthographicCamera({
    left: -1,
    right: 1,
    bottom: -1,
    top: 1,
    near: 1,
    far: 20,
    position: [0, 0, 10],
    target: [0, 0, 0],
  });
  // The caster is outside the view; its shadow falls on the middle of the receiver.
  const scene = (shading: SurfaceShading | null, withCaster: boolean, casterShading: SurfaceShading | null = null) => {
    const sun = new DirectionalLight({ name: 'sun', direction: [-1, 0, -1], shadow: { technique: 'shadow-map' } });
    const nodes: SceneNode[] = [sun];
    if (withCaster)
      nodes.push(
        new Group([
          new ShadowCasting({ light: sun }),
          ...(casterShading ? [casterShading] : []),
          Transform.translate(3, 0, 3),
          new Shape(box({ size: 1 })),
        ]),
      );
    nodes.push(
      new Shadowed({ light: sun }),
      ...(shading ? [shading] : []),
      new Shape(plane({ width: 4, height: 4 }), { material: { diffuse: [0.8, 0.8, 0.8], specular: [0, 0, 0] } }),
    );
    return new Scene(nodes);
  };
  for (const merge of [true, false]) {
    test(`a Shadowed NPR shape renders the same with and without the caster; an NPR caster still casts (${merge ? 'merged lookups' : 'light passes'})`, () => {
      // A technique of one's own (taking no part) keeps every frame in the sRGB frame target, so the frames with
      // and without the caster take the same path (without it no light is shadowed: the canvas directly).
      const renderer = new Renderer(device, { mergeShadowLookups: merge, techniques: [() => null] });
      const standardWith = render(scene(null, true), camera, size, renderer).pixels;
      const standardWithout = render(scene(null, false), camera, size, renderer).pixels;
      const image = (data: Uint8Array) => ({ width: size, height: size, data });
      const control = compareImages(image(standardWith), image(standardWithout), {
        name: 'standard-shadow-control',
        threshold: 0,
        includeAA: true,
        maxMismatchFraction: 1,
      });
      assert.ok(control.fraction > 0.05, 'the standard shading does show the shadow');
      const shadings = [
        () => new ToonShading(),
        () => new GoochShading(),
        () => new HatchingShading(),
        () => new EdgeEnhancement(),
      ];
      for (const make of shadings) {
        const withCaster = render(scene(make(), true), camera, size, renderer);
        const without = render(scene(make(), false), camera, size, renderer).pixels;
        const name = make().kind;
        compareImages(image(withCaster.pixels), image(without), {
          name: `${name}-ignores-shadow-${merge ? 'merged' : 'passes'}`,
          threshold: 0,
          includeAA: true,
          maxRmse: 0,
        });
        assert.match(withCaster.explain, /Shader draws 1 shape instance; NPR shading ignores shadows:/, name);
        // Cause and effect stay apart: an NPR caster still shadows a standard receiver.
        const npCaster = render(scene(null, true, make()), camera, size, renderer).pixels;
        const cast = compareImages(image(npCaster), image(standardWithout), {
          name: `${name}-caster-${merge ? 'merged' : 'passes'}`,
          threshold: 0,
          includeAA: true,
          maxMismatchFraction: 1,
        });
        assert.ok(Math.abs(cast.fraction - control.fraction) < 0.01, `a ${name} caster casts the same shadow`);
      }
      renderer.dispose();
    });
  }
});
