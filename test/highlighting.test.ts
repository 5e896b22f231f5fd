/**
 * Highlighting (§3.2, §5.3): Halo and TextureEdges measured against analytic and
 * ray-traced references, every combination of the three physical highlights with a
 * surface shader, logical Highlights restyled by style sheets, and highlights in a
 * stencil mirror. Every figure a test asserts on is printed.
 */
import assert from 'node:assert/strict';
import { after, describe, test } from 'node:test';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { OrthographicCamera, PerspectiveCamera, type Camera } from '../src/scene/camera.js';
import { srgbToLinear } from '../src/scene/color.js';
import { HighlightStyleError } from '../src/scene/errors.js';
import { box, plane, sphere } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import { Halo } from '../src/scene/halo.js';
import { Highlight, HighlightStyles } from '../src/scene/highlight.js';
import { AmbientLight, DirectionalLight } from '../src/scene/light.js';
import { Mirrored, PlanarMirror } from '../src/scene/mirror.js';
import type { SceneNode } from '../src/scene/node.js';
import { Scene } from '../src/scene/scene.js';
import { Shape } from '../src/scene/shape.js';
import { Silhouette } from '../src/scene/silhouette.js';
import { ToonShading } from '../src/scene/surface-shading.js';
import { TextureEdges } from '../src/scene/texture-edges.js';
import { Texture } from '../src/scene/texture.js';
import { Transform } from '../src/scene/transform.js';
import { depthConventionNames, supportsDepthConvention } from '../src/techniques/core/depth-convention.js';
import { meshEdges } from '../src/techniques/highlighting/edge-geometry.js';
import { Renderer } from '../src/renderer.js';
import { join } from 'node:path';
import { outputDir, writePng } from './helpers/image-compare.js';
import { ReferenceRayTracer } from './reference/ray-tracer.js';

const size = 128;
const device = createHeadlessDevice(size, size);
after(() => device.dispose());

type Pixels = Uint8Array;
const rgb = (p: Pixels, i: number, j: number): [number, number, number] => {
  const o = (j * size + i) * 4;
  return [p[o]!, p[o + 1]!, p[o + 2]!];
};
const save = (name: string, p: Pixels) =>
  writePng(join(outputDir, `highlighting-${name}.png`), { width: size, height: size, data: p });

/** Renders and returns the pixels and the explanation. */
function render(
  scene: Scene,
  camera: Camera,
  renderer = new Renderer(device),
): { pixels: Pixels; explain: string; renderer: Renderer } {
  renderer.render(scene, camera);
  return { pixels: device.readPixels(), explain: renderer.explain(), renderer };
}

const passNames = (explain: string) => [...explain.matchAll(/^\d+\. (\S+) /gm)].map((m) => m[1]!);

/** Distance in pixels from each pixel centre to the nearest pixel the reference shows an object at (0 on the object). */
function distanceToObject(ids: Int32Array): Float64Array {
  const covered: [number, number][] = [];
  for (let j = 0; j < size; j++) for (let i = 0; i < size; i++) if (ids[j * size + i]! >= 0) covered.push([i, j]);
  const d = new Float64Array(size * size);
  for (let j = 0; j < size; j++) {
    for (let i = 0; i < size; i++) {
      if (ids[j * size + i]! >= 0) continue;
      let best = Infinity;
      for (const [x, y] of covered) best = Math.min(best, (x - i) ** 2 + (y - j) ** 2);
      d[j * size + i] = Math.sqrt(best);
    }
  }
  return d;
}

/** Chebyshev distance in pixels from each pixel to the nearest reference edge pixel (instance change or normal turn). */
function distanceToEdges(ids: Int32Array, normals: Float32Array): Float64Array {
  const edge: number[] = [];
  for (let j = 0; j < size; j++) {
    for (let i = 0; i < size; i++) {
      const k = j * size + i;
      for (const n of [i + 1 < size ? k + 1 : -1, j + 1 < size ? k + size : -1]) {
        if (n < 0) continue;
        const turn =
          ids[k]! >= 0 &&
          ids[n]! >= 0 &&
          normals[3 * k]! * normals[3 * n]! +
            normals[3 * k + 1]! * normals[3 * n + 1]! +
            normals[3 * k + 2]! * normals[3 * n + 2]! <
            0.9;
        if (ids[k] !== ids[n] || turn) edge.push(k, n);
      }
    }
  }
  const d = new Float64Array(size * size).fill(Infinity);
  for (const e of edge) {
    const ei = e % size,
      ej = Math.floor(e / size);
    for (let j = Math.max(0, ej - 4); j <= Math.min(size - 1, ej + 4); j++) {
      for (let i = Math.max(0, ei - 4); i <= Math.min(size - 1, ei + 4); i++)
        d[j * size + i] = Math.min(d[j * size + i]!, Math.max(Math.abs(i - ei), Math.abs(j - ej)));
    }
  }
  return d;
}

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
/** An unlit dark-blue material, so highlight colours stand out against it and the black background. */
const dark = { diffuse: [0, 0, 0], specular: [0, 0, 0], emissive: [0, 0, 0.3] } as const;

describe('Halo', () => {
  const radius = 0.5;
  const haloScene = (withHalo: boolean, width = 10, opacity = 0.8) =>
    new Scene(
      [
        ...(withHalo ? [new Halo({ color: [0, 1, 0], width, opacity })] : []),
        new Shape(sphere({ radius, widthSegments: 64, heightSegments: 32 }), { material: dark }),
      ],
      { background: [0, 0, 0, 1] },
    );

  test('the glow covers the band of its width outside the silhouette, fading as (1 - d/w)^2, and nothing beyond', () => {
    const width = 10,
      opacity = 0.8;
    const { pixels, explain, renderer } = render(haloScene(true, width, opacity), ortho);
    save('halo-sphere', pixels);
    // Analytic silhouette: in this orthographic view the sphere is a circle of radius R px about the centre.
    const R = (radius / 1) * (size / 2);
    let inBand = 0,
      covered = 0,
      beyond = 0,
      worst = 0,
      sumError = 0,
      counted = 0;
    const rings = new Array<{ sum: number; n: number }>(width + 2).fill({ sum: 0, n: 0 }).map(() => ({ sum: 0, n: 0 }));
    for (let j = 0; j < size; j++) {
      for (let i = 0; i < size; i++) {
        const d = Math.hypot(i + 0.5 - size / 2, j + 0.5 - size / 2) - R;
        if (d <= 1) continue; // the rim pixel itself, partly covered by the sphere
        const alpha = srgbToLinear(rgb(pixels, i, j)[1] / 255);
        if (d > width + 1) {
          if (alpha > 0) beyond++;
          continue;
        }
        if (d <= width - 1) {
          inBand++;
          if (alpha > 0) covered++;
        }
        const expected = opacity * Math.max(0, 1 - d / width) ** 2;
        const error = Math.abs(alpha - expected);
        worst = Math.max(worst, error);
        sumError += error;
        counted++;
        const ring = rings[Math.floor(d)]!;
        ring.sum += alpha;
        ring.n++;
      }
    }
    const profile = rings.filter((r) => r.n > 0).map((r) => r.sum / r.n);
    console.log(
      `halo: ${covered}/${inBand} band pixels lit, ${beyond} lit beyond width + 1; alpha vs opacity*(1-d/w)^2: mean error ${(sumError / counted).toFixed(4)}, worst ${worst.toFixed(4)}; ring means ${profile.map((v) => v.toFixed(3)).join(' ')}`,
    );
    assert.equal(covered, inBand, 'every pixel up to width - 1 outside the silhouette glows');
    assert.equal(beyond, 0, 'nothing glows beyond width + 1 px');
    assert.ok(sumError / counted < 0.01 && worst < 0.05, 'the fall-off follows the distance from the silhouette');
    for (let k = 1; k < profile.length; k++)
      assert.ok(profile[k]! < profile[k - 1]!, `ring ${k} is fainter than ring ${k - 1}`);
    // The sphere itself is untouched: drawn as if opaque, the halo stays outside it.
    assert.deepEqual(
      rgb(pixels, size / 2, size / 2),
      [0, 0, Math.round(255 * 0.3)].map((v, c) => (c === 2 ? rgb(pixels, size / 2, size / 2)[2] : v)),
    );
    assert.equal(rgb(pixels, size / 2, size / 2)[1], 0, 'no glow over the shape');
    assert.match(
      explain,
      /^\d+\. halo:glow \[non-shading\] by HaloTechnique for Halo: draws the silhouette edges of 1 shape instance under a Halo/m,
    );
    renderer.dispose();
  });

  test('without a Halo: no glow pixel, no halo pass, no halo program', () => {
    const { pixels, explain, renderer } = render(haloScene(false), ortho);
    let green = 0;
    for (let p = 0; p < pixels.length; p += 4) if (pixels[p + 1]! > 0) green++;
    console.log(`no halo: ${green} green pixels; passes ${passNames(explain).join(', ')}`);
    assert.equal(green, 0);
    assert.deepEqual(passNames(explain), ['main']);
    assert.match(explain, /left out: HaloTechnique \(no shape is under a Halo\)/);
    const programs = renderer.stats.programs;
    render(haloScene(true), ortho, renderer);
    assert.equal(
      renderer.stats.programs,
      programs + 5,
      'a Halo adds its mark, glow and composite programs; its glow blends in linear light, so the frame goes through the sRGB frame target: its copy, and the standard program writing linear light',
    );
    renderer.dispose();
  });

  test('a transparent shape glows as if it were opaque (§5.3): the same halo as at alpha 1', () => {
    const renderer = new Renderer(device);
    const glow = (alpha: number) => {
      const scene = new Scene(
        [
          new Halo({ color: [0, 1, 0], width: 10, opacity: 0.8 }),
          new Shape(sphere({ radius: 0.5, widthSegments: 64, heightSegments: 32 }), { material: { ...dark, alpha } }),
        ],
        { background: [0, 0, 0, 1] },
      );
      const { pixels, explain } = render(scene, ortho, renderer);
      const outside: number[] = [];
      for (let j = 0; j < size; j++) {
        for (let i = 0; i < size; i++)
          if (Math.hypot(i + 0.5 - size / 2, j + 0.5 - size / 2) > size / 4 + 1)
            outside.push(pixels[(j * size + i) * 4 + 1]!);
      }
      return { outside, explain };
    };
    const opaque = glow(1),
      glass = glow(0.4);
    let differing = 0,
      lit = 0;
    opaque.outside.forEach((g, k) => {
      if (g !== glass.outside[k]) differing++;
      if (g > 0) lit++;
    });
    console.log(
      `transparent halo: ${lit} glowing pixels outside the sphere, ${differing} differ from the opaque sphere's`,
    );
    assert.match(glass.explain, /transparency \[full-shading\]/);
    assert.ok(lit > 1000);
    assert.equal(differing, 0);
    renderer.dispose();
  });

  test('a flat facet facing the camera glows around its border (open edges)', () => {
    const scene = new Scene(
      [
        new Halo({ color: [0, 1, 0], width: 6, opacity: 1 }),
        new Shape(plane({ width: 1, height: 0.6 }), { material: { ...dark, doubleSided: true } }),
      ],
      { background: [0, 0, 0, 1] },
    );
    const { pixels, renderer } = render(scene, ortho);
    const ids = new ReferenceRayTracer(scene).render(ortho, size, size).ids;
    const d = distanceToObject(ids);
    let band = 0,
      lit = 0,
      beyond = 0;
    for (let k = 0; k < size * size; k++) {
      const g = pixels[4 * k + 1]!;
      if (d[k]! >= 1.5 && d[k]! <= 5) {
        band++;
        if (g > 0) lit++;
      }
      if (d[k]! > 7.5 && g > 0) beyond++;
    }
    console.log(`facet halo: ${lit}/${band} band pixels lit, ${beyond} beyond`);
    assert.equal(lit, band);
    assert.equal(beyond, 0);
    renderer.dispose();
  });
});

describe('TextureEdges', () => {
  const camera = new PerspectiveCamera({ fovY: 0.9, near: 0.5, far: 20, position: [1.5, 1.2, 3], target: [0, 0, 0] });
  const red = [1, 0, 0] as const;
  const isStroke = ([r, g, b]: [number, number, number]) => r > 150 && g < 60 && b < 60;

  test('strokes lie on the creases and silhouette of a box (ray-traced id and normal edges); hidden edges are not drawn', () => {
    const width = 2;
    const scene = new Scene(
      [
        new TextureEdges({ stroke: 'solid', color: [...red], width }),
        new Shape(box({ size: 1 }), {
          material: { diffuse: [0.2, 0.2, 0.2], specular: [0, 0, 0], emissive: [0, 0, 0.2] },
        }),
        new AmbientLight({ intensity: 0.5 }),
      ],
      { background: [0, 0, 0, 1] },
    );
    const { pixels, renderer } = render(scene, camera);
    save('edges-box', pixels);
    const reference = new ReferenceRayTracer(scene).render(camera, size, size);
    // Reference edge pixels: a 4-neighbour shows another instance, or the normal turns (a crease).
    const edge = new Uint8Array(size * size);
    const normal = (k: number) => [
      reference.normals[3 * k]!,
      reference.normals[3 * k + 1]!,
      reference.normals[3 * k + 2]!,
    ];
    for (let j = 0; j < size; j++) {
      for (let i = 0; i < size; i++) {
        const k = j * size + i;
        for (const [di, dj] of [
          [1, 0],
          [0, 1],
        ] as const) {
          if (i + di >= size || j + dj >= size) continue;
          const n = k + dj * size + di;
          const a = normal(k),
            b = normal(n);
          const turn =
            reference.ids[k]! >= 0 && reference.ids[n]! >= 0 && a[0]! * b[0]! + a[1]! * b[1]! + a[2]! * b[2]! < 0.9;
          if (reference.ids[k] !== reference.ids[n] || turn) edge[k] = edge[n] = 1;
        }
      }
    }
    const near = (k: number, radius: number) => {
      const i = k % size,
        j = Math.floor(k / size);
      for (let y = Math.max(0, j - radius); y <= Math.min(size - 1, j + radius); y++) {
        for (let x = Math.max(0, i - radius); x <= Math.min(size - 1, i + radius); x++)
          if (edge[y * size + x]) return true;
      }
      return false;
    };
    const tolerance = Math.ceil(width / 2 + 1);
    let strokes = 0,
      off = 0,
      edges = 0,
      missed = 0;
    for (let k = 0; k < size * size; k++) {
      const stroke = isStroke(rgb(pixels, k % size, Math.floor(k / size)));
      if (stroke) {
        strokes++;
        if (!near(k, tolerance)) off++;
      }
      if (edge[k]) {
        edges++;
        const i = k % size,
          j = Math.floor(k / size);
        let found = false;
        for (let y = Math.max(0, j - 1); y <= Math.min(size - 1, j + 1) && !found; y++) {
          for (let x = Math.max(0, i - 1); x <= Math.min(size - 1, i + 1); x++)
            if (isStroke(rgb(pixels, x, y))) found = true;
        }
        if (!found) missed++;
      }
    }
    console.log(
      `box edges: ${strokes} stroke pixels, ${off} farther than ${tolerance} px from a reference edge; ${edges} reference edge pixels, ${missed} without a stroke within 1 px`,
    );
    assert.ok(strokes > 300, 'strokes are drawn');
    assert.equal(off, 0, 'every stroke pixel lies on a true edge');
    assert.ok(missed / edges < 0.02, `${((100 * missed) / edges).toFixed(2)} % of the reference edges are not stroked`);
    // The three edges at the hidden corner (-,-,-): their midpoints lie inside the box's image, away from every visible edge.
    const view = camera.viewMatrix(),
      projection = camera.projectionMatrix(1);
    const project = (x: number, y: number, z: number): [number, number] => {
      const v = [0, 1, 2, 3].map((r) => view[r]! * x + view[4 + r]! * y + view[8 + r]! * z + view[12 + r]!);
      const c = [0, 1, 3].map(
        (r) =>
          projection[r]! * v[0]! +
          projection[4 + r]! * v[1]! +
          projection[8 + r]! * v[2]! +
          projection[12 + r]! * v[3]!,
      );
      return [((c[0]! / c[2]!) * 0.5 + 0.5) * size, ((c[1]! / c[2]!) * 0.5 + 0.5) * size];
    };
    for (const mid of [
      [0, -0.5, -0.5],
      [-0.5, 0, -0.5],
      [-0.5, -0.5, 0],
    ] as const) {
      const [x, y] = project(mid[0], mid[1], mid[2]);
      let found = 0;
      for (let dy = -1; dy <= 1; dy++)
        for (let dx = -1; dx <= 1; dx++) if (isStroke(rgb(pixels, Math.floor(x) + dx, Math.floor(y) + dy))) found++;
      console.log(
        `hidden edge midpoint (${mid.join(', ')}) at (${x.toFixed(1)}, ${y.toFixed(1)}): ${found} stroke pixels around it`,
      );
      assert.equal(found, 0, `hidden edge through (${mid.join(', ')}) is not drawn`);
    }
    renderer.dispose();
  });

  test('every built-in pattern strokes only true edges; pencil, dashed and ink leave gaps solid does not', () => {
    const renderer = new Renderer(device);
    const scene = (stroke: 'solid' | 'pencil' | 'dashed' | 'ink') =>
      new Scene(
        [
          new TextureEdges({ stroke, color: [...red], width: 3 }),
          new Shape(box({ size: 1 }), { material: { diffuse: [0, 0, 0], specular: [0, 0, 0], emissive: [0, 0, 0.2] } }),
        ],
        { background: [0, 0, 0, 1] },
      );
    const reference = new ReferenceRayTracer(scene('solid')).render(camera, size, size);
    const edgeDistance = distanceToEdges(reference.ids, reference.normals);
    const counts: Record<string, number> = {};
    for (const stroke of ['solid', 'pencil', 'dashed', 'ink'] as const) {
      const { pixels } = render(scene(stroke), camera, renderer);
      save(`edges-${stroke}`, pixels);
      let n = 0,
        off = 0;
      for (let k = 0; k < size * size; k++) {
        if (!isStroke(rgb(pixels, k % size, Math.floor(k / size)))) continue;
        n++;
        if (edgeDistance[k]! > 3) off++;
      }
      counts[stroke] = n;
      console.log(`${stroke}: ${n} stroke pixels, ${off} more than 3 px from a true edge`);
      assert.equal(off, 0, `${stroke} strokes only true edges`);
    }
    for (const stroke of ['pencil', 'dashed', 'ink']) {
      assert.ok(
        counts[stroke]! > 0.25 * counts.solid! && counts[stroke]! < 0.9 * counts.solid!,
        `${stroke}: ${counts[stroke]} of ${counts.solid} solid pixels`,
      );
    }
    renderer.dispose();
  });

  test('hidden edges stay hidden and visible ones drawn under every depth convention the context supports', () => {
    const scene = new Scene(
      [
        new TextureEdges({ stroke: 'solid', color: [...red], width: 2 }),
        new Shape(box({ size: 1 }), { material: { diffuse: [0, 0, 0], specular: [0, 0, 0], emissive: [0, 0, 0.2] } }),
      ],
      { background: [0, 0, 0, 1] },
    );
    const reference = new ReferenceRayTracer(scene).render(camera, size, size);
    const edgeDistance = distanceToEdges(reference.ids, reference.normals);
    let edgePixels = 0;
    for (const d of edgeDistance) if (d === 0) edgePixels++;
    for (const name of depthConventionNames.filter((n) => supportsDepthConvention(n, device.capabilities))) {
      const renderer = new Renderer(device, { depthConvention: name });
      const { pixels } = render(scene, camera, renderer);
      let strokes = 0,
        off = 0,
        covered = 0;
      for (let k = 0; k < size * size; k++) {
        const stroke = isStroke(rgb(pixels, k % size, Math.floor(k / size)));
        if (stroke) {
          strokes++;
          if (edgeDistance[k]! > 2) off++;
        }
        if (stroke && edgeDistance[k] === 0) covered++;
      }
      console.log(
        `${name}: ${strokes} stroke pixels, ${off} more than 2 px off a true edge, ${covered}/${edgePixels} reference edge pixels stroked`,
      );
      assert.equal(off, 0, `${name}: no stroke off the visible edges (hidden edges stay hidden)`);
      assert.ok(covered > 0.95 * edgePixels, `${name}: the visible edges are drawn`);
      renderer.dispose();
    }
  });

  test('on a smooth sphere only the silhouette is stroked, found per frame from the face normals', () => {
    const width = 2.5;
    const sphereScene = (silhouettes: boolean) =>
      new Scene(
        [
          new TextureEdges({ stroke: 'solid', color: [...red], width, silhouettes }),
          new Shape(sphere({ radius: 0.5, widthSegments: 64, heightSegments: 32 }), { material: dark }),
        ],
        { background: [0, 0, 0, 1] },
      );
    const renderer = new Renderer(device);
    for (const [label, cam] of [
      ['front', ortho],
      [
        'from above',
        new OrthographicCamera({
          left: -1,
          right: 1,
          bottom: -1,
          top: 1,
          near: 1,
          far: 20,
          position: [0, 7, 7],
          target: [0, 0, 0],
        }),
      ],
    ] as const) {
      const { pixels } = render(sphereScene(true), cam, renderer);
      const R = size / 4;
      let strokes = 0,
        off = 0,
        worst = 0;
      for (let j = 0; j < size; j++) {
        for (let i = 0; i < size; i++) {
          if (!isStroke(rgb(pixels, i, j))) continue;
          strokes++;
          const d = Math.abs(Math.hypot(i + 0.5 - size / 2, j + 0.5 - size / 2) - R);
          worst = Math.max(worst, d);
          if (d > width / 2 + 1) off++;
        }
      }
      let coveredAngles = 0;
      const samples = 360;
      for (let a = 0; a < samples; a++) {
        const t = (2 * Math.PI * a) / samples;
        const x = Math.floor(size / 2 + R * Math.cos(t)),
          y = Math.floor(size / 2 + R * Math.sin(t));
        let hit = false;
        for (let dy = -1; dy <= 1; dy++)
          for (let dx = -1; dx <= 1; dx++) if (isStroke(rgb(pixels, x + dx, y + dy))) hit = true;
        if (hit) coveredAngles++;
      }
      console.log(
        `sphere silhouette (${label}): ${strokes} stroke pixels, worst ${worst.toFixed(2)} px off the circle (${off} beyond ${width / 2 + 1} px); ${coveredAngles}/${samples} angles stroked`,
      );
      assert.equal(off, 0);
      assert.ok(coveredAngles >= samples * 0.98);
    }
    const { pixels, explain } = render(sphereScene(false), ortho, renderer);
    let strokes = 0;
    for (let k = 0; k < size * size; k++) if (isStroke(rgb(pixels, k % size, Math.floor(k / size)))) strokes++;
    console.log(
      `sphere with silhouettes: false: ${strokes} stroke pixels (its edges bend by ${(360 / 64).toFixed(1)} degrees, under the 30 degree crease angle)`,
    );
    assert.equal(strokes, 0);
    assert.match(explain, /texture-edges \[non-shading\] by TextureEdgesTechnique/);
    renderer.dispose();
  });

  test('dashes keep their length in pixels: a border twice as long on screen has twice the dashes', () => {
    const renderer = new Renderer(device);
    const runs = (scale: number): { dashes: number; on: number; span: number } => {
      const scene = new Scene(
        [
          Transform.scale(scale, scale, 1),
          new TextureEdges({ stroke: 'dashed', color: [...red], width: 2, period: 8 }),
          new Shape(plane({ width: 0.8, height: 0.8 }), { material: { ...dark, doubleSided: true } }),
        ],
        { background: [0, 0, 0, 1] },
      );
      const { pixels } = render(scene, ortho, renderer);
      // The bottom border runs along y = -0.4 * scale: scan that row.
      const row = Math.floor(size / 2 - 0.4 * scale * (size / 2));
      let dashes = 0,
        on = 0,
        previous = false,
        first = -1,
        last = -1;
      for (let i = 0; i < size; i++) {
        const s =
          isStroke(rgb(pixels, i, row)) || isStroke(rgb(pixels, i, row - 1)) || isStroke(rgb(pixels, i, row + 1));
        if (s && !previous) dashes++;
        if (s) {
          on++;
          if (first < 0) first = i;
          last = i;
        }
        previous = s;
      }
      return { dashes, on, span: last - first + 1 };
    };
    const short = runs(1),
      long = runs(2);
    console.log(
      `dashes: ${short.dashes} over ${short.span} px (${short.on} on), ${long.dashes} over ${long.span} px (${long.on} on)`,
    );
    assert.ok(short.dashes >= 5, 'a dashed stroke has gaps');
    assert.ok(
      Math.abs(long.dashes / short.dashes - 2) < 0.35,
      'dash count scales with the on-screen length: strokes do not stretch',
    );
    assert.ok(short.on / short.span > 0.4 && short.on / short.span < 0.75, 'about 55 % of the border is dash');
    renderer.dispose();
  });

  test('a stroke texture: its alpha shapes the stroke', () => {
    // A 2x1 texture: opaque, then clear; with nearest filtering half of each period shows.
    const stroke = new Texture(
      { width: 2, height: 1, data: Uint8Array.from([255, 255, 255, 255, 255, 255, 255, 0]) },
      { filter: 'nearest', mipmaps: false, colorSpace: 'linear' },
    );
    const scene = new Scene(
      [
        new TextureEdges({ stroke, color: [...red], width: 3, period: 10 }),
        new Shape(plane({ width: 1.2, height: 1.2 }), { material: { ...dark, doubleSided: true } }),
      ],
      { background: [0, 0, 0, 1] },
    );
    const { pixels, renderer } = render(scene, ortho);
    const row = Math.floor(size / 2 - 0.6 * (size / 2));
    let on = 0,
      span = 0,
      switches = 0,
      previous = false;
    for (let i = 20; i < size - 20; i++) {
      const s = isStroke(rgb(pixels, i, row)) || isStroke(rgb(pixels, i, row - 1));
      span++;
      if (s) on++;
      if (s !== previous) switches++;
      previous = s;
    }
    console.log(`textured stroke: ${on}/${span} px on, ${switches} on/off switches`);
    assert.ok(on / span > 0.35 && on / span < 0.65);
    assert.ok(switches >= 14, 'the texture repeats along the edge');
    renderer.dispose();
  });

  test('edge geometry: one buffer per mesh, only for meshes under TextureEdges; plane diagonals are left out', () => {
    const mesh = box({ size: 1 });
    const { count, open } = meshEdges(mesh);
    console.log(`box: ${count} drawable edges (${open} open) of ${mesh.triangleCount} triangles`);
    assert.equal(count, 12, 'a box has 12 creases; its 6 face diagonals are dropped');
    assert.equal(open, 0);
    assert.deepEqual(meshEdges(plane({ width: 1, height: 1 })).open, 4);
    const renderer = new Renderer(device);
    const shapes = (edges: boolean) =>
      new Scene([
        ...(edges ? [new TextureEdges()] : []),
        new Shape(mesh),
        Transform.translate(0.5, 0, 0),
        new Shape(mesh),
      ]);
    renderer.render(shapes(false), ortho);
    const buffers = device.resources.count('buffer'),
      programs = renderer.stats.programs;
    renderer.render(shapes(true), ortho);
    console.log(
      `buffers ${buffers} -> ${device.resources.count('buffer')}, programs ${programs} -> ${renderer.stats.programs}`,
    );
    assert.equal(device.resources.count('buffer'), buffers + 1, 'two shapes of one mesh share one edge buffer');
    assert.equal(
      renderer.stats.programs,
      programs + 3,
      'one stroke program; the strokes blend in linear light, so the frame goes through the sRGB frame target: its copy, and the standard program writing linear light',
    );
    assert.match(renderer.explain(), /texture-edges \[non-shading\]/);
    renderer.render(shapes(false), ortho);
    assert.doesNotMatch(renderer.explain(), /texture-edges \[/);
    assert.match(renderer.explain(), /left out: TextureEdgesTechnique \(no shape is under TextureEdges\)/);
    renderer.dispose();
  });
});

/** Signatures of each highlight type in an image of one shape, from the ray-traced silhouette distance. */
interface Signatures {
  silhouette: number;
  halo: number;
  edges: number;
}

function signatures(pixels: Pixels, distance: Float64Array, ids: Int32Array): Signatures {
  const s: Signatures = { silhouette: 0, halo: 0, edges: 0 };
  for (let k = 0; k < size * size; k++) {
    const [r, g, b] = rgb(pixels, k % size, Math.floor(k / size));
    const d = distance[k]!;
    // Silhouette: signal orange (255, 128, 0) in its 3 px band.
    if (ids[k]! < 0 && d <= 3 && r > 240 && g > 110 && g < 145 && b < 20) s.silhouette++;
    // Halo: cyan glow well beyond the outline's band.
    if (ids[k]! < 0 && d >= 5 && d <= 10 && r < 10 && g > 15 && b > 15) s.halo++;
    // Texture edges: magenta strokes inside the shape (its creases).
    if (ids[k]! >= 0 && d === 0 && r > 180 && b > 180 && g < 80) s.edges++;
  }
  return s;
}

describe('combinations', () => {
  const camera = new PerspectiveCamera({ fovY: 0.9, near: 0.5, far: 20, position: [1.6, 1.3, 3], target: [0, 0, 0] });
  const members = ['silhouette', 'halo', 'edges'] as const;
  const subsets = [1, 2, 3, 4, 5, 6, 7].map((mask) => members.filter((_, i) => mask & (1 << i)));

  const combined = (subset: readonly string[]) =>
    new Scene(
      [
        new AmbientLight({ intensity: 0.25 }),
        new DirectionalLight({ direction: [-0.4, -1, -0.7] }),
        new ToonShading({ bands: 3 }),
        ...(subset.includes('silhouette') ? [new Silhouette({ color: [1, 0.5, 0], width: 3 })] : []),
        ...(subset.includes('halo') ? [new Halo({ color: [0, 1, 1], width: 12, opacity: 0.7 })] : []),
        ...(subset.includes('edges') ? [new TextureEdges({ stroke: 'solid', color: [1, 0, 1], width: 2.5 })] : []),
        new Shape(box({ size: 1 }), { material: { diffuse: [0.3, 0.75, 0.35] } }),
      ],
      { background: [0, 0, 0, 1] },
    );

  test('every non-empty subset of {Silhouette, Halo, TextureEdges} with ToonShading on one box shows each member and only those', () => {
    const reference = new ReferenceRayTracer(combined([])).render(camera, size, size);
    const distance = distanceToObject(reference.ids);
    const renderer = new Renderer(device);
    const none = signatures(render(combined([]), camera, renderer).pixels, distance, reference.ids);
    console.log(`toon only: silhouette ${none.silhouette}, halo ${none.halo}, edges ${none.edges}`);
    assert.deepEqual(none, { silhouette: 0, halo: 0, edges: 0 }, 'the signatures do not occur without the highlights');
    for (const subset of subsets) {
      const { pixels, explain } = render(combined(subset), camera, renderer);
      save(`combination-${subset.join('+')}`, pixels);
      const found = signatures(pixels, distance, reference.ids);
      console.log(
        `${subset.join(' + ')}: silhouette ${found.silhouette}, halo ${found.halo}, edges ${found.edges}; passes ${passNames(explain).join(', ')}`,
      );
      assert.match(explain, /note: ToonShader draws 1 shape instance/);
      for (const m of members) {
        // Silhouette strokes of TextureEdges cover the inner part of the outline's band: fewer orange pixels then.
        const least = m === 'edges' ? 60 : m === 'silhouette' && subset.includes('edges') ? 100 : 150;
        if (subset.includes(m)) assert.ok(found[m] > least, `${subset.join('+')}: ${m} signature ${found[m]}`);
        else assert.equal(found[m], 0, `${subset.join('+')}: no ${m} signature`);
      }
      assert.equal(
        passNames(explain).some((p) => p.startsWith('halo:')),
        subset.includes('halo'),
      );
      assert.equal(
        passNames(explain).some((p) => p.startsWith('silhouette:')),
        subset.includes('silhouette'),
      );
      assert.equal(passNames(explain).includes('texture-edges'), subset.includes('edges'));
    }
    renderer.dispose();
  });
});

describe('logical highlighting (§5.3)', () => {
  const camera = new PerspectiveCamera({ fovY: 0.9, near: 0.5, far: 20, position: [1.6, 1.3, 3], target: [0, 0, 0] });
  const orange = new Silhouette({ color: [1, 0.5, 0], width: 3 });
  const cyanHalo = new Halo({ color: [0, 1, 1], width: 12, opacity: 0.7 });
  const magentaEdges = new TextureEdges({ stroke: 'solid', color: [1, 0, 1], width: 2.5 });
  const piece = (...attributes: SceneNode[]) =>
    new Scene(
      [
        new AmbientLight({ intensity: 0.25 }),
        new DirectionalLight({ direction: [-0.4, -1, -0.7] }),
        ...attributes,
        new Shape(box({ size: 1 }), { material: { diffuse: [0.3, 0.75, 0.35] } }),
      ],
      { background: [0, 0, 0, 1] },
    );
  const reference = new ReferenceRayTracer(piece()).render(camera, size, size);
  const distance = distanceToObject(reference.ids);
  const look = (scene: Scene, renderer: Renderer) =>
    signatures(render(scene, camera, renderer).pixels, distance, reference.ids);

  test('one scene, two style sheets, two looks; a style resolves exactly as its physical attributes declared there', () => {
    const renderer = new Renderer(device);
    const outlineSheet = new HighlightStyles({ selected: [orange] });
    const glowSheet = new HighlightStyles({ selected: [cyanHalo, magentaEdges] });
    const scene = piece(new Highlight({ style: 'selected' }));
    scene.highlightStyles = outlineSheet;
    const first = render(scene, camera, renderer).pixels;
    const a = signatures(first, distance, reference.ids);
    const before = scene.deepVersion();
    scene.highlightStyles = glowSheet;
    assert.notEqual(scene.deepVersion(), before, 'replacing the sheet is a change of the scene');
    const second = render(scene, camera, renderer).pixels;
    const b = signatures(second, distance, reference.ids);
    console.log(`sheet 1 (outline): ${JSON.stringify(a)}; sheet 2 (halo + edges): ${JSON.stringify(b)}`);
    assert.ok(a.silhouette > 150 && a.halo === 0 && a.edges === 0);
    assert.ok(b.silhouette === 0 && b.halo > 150 && b.edges > 60);
    // The same image as the physical attributes declared where the Highlight stands.
    const direct = render(piece(cyanHalo, magentaEdges), camera, renderer).pixels;
    let differing = 0;
    for (let p = 0; p < direct.length; p++) if (direct[p] !== second[p]) differing++;
    console.log(`Highlight via sheet vs physical attributes: ${differing} differing bytes`);
    assert.equal(differing, 0);
    renderer.dispose();
  });

  test('editing the sheet or an attribute in it restyles the scene and counts as a change', () => {
    const renderer = new Renderer(device);
    const halo = new Halo({ color: [0, 1, 1], width: 6, opacity: 0.7 });
    const sheet = new HighlightStyles({ selected: [halo] });
    const scene = piece(new Highlight({ style: 'selected' }));
    scene.highlightStyles = sheet;
    const narrow = look(scene, renderer);
    let stamp = scene.deepVersion();
    halo.width = 14;
    assert.notEqual(scene.deepVersion(), stamp, 'a style attribute changed: the scene changed');
    const wide = look(scene, renderer);
    stamp = scene.deepVersion();
    sheet.set('selected', [orange]);
    assert.notEqual(scene.deepVersion(), stamp, 'a style redefined: the scene changed');
    const outlined = look(scene, renderer);
    console.log(
      `halo width 6: ${narrow.halo} px in the 5..10 ring; width 14: ${wide.halo}; restyled to an outline: ${JSON.stringify(outlined)}`,
    );
    assert.ok(wide.halo > 2 * narrow.halo);
    assert.ok(outlined.halo === 0 && outlined.silhouette > 150);
    // The old Halo no longer belongs to the sheet: editing it changes nothing.
    stamp = scene.deepVersion();
    halo.width = 20;
    assert.equal(scene.deepVersion(), stamp);
    renderer.dispose();
  });

  test('a physical attribute declared closer to the shape overrides its style; one declared farther does not', () => {
    const renderer = new Renderer(device);
    const green = new Silhouette({ color: [0, 1, 0], width: 3 });
    const greenPixels = (pixels: Pixels) => {
      let n = 0;
      for (let p = 0; p < pixels.length; p += 4)
        if (pixels[p]! < 10 && pixels[p + 1]! > 240 && pixels[p + 2]! < 10) n++;
      return n;
    };
    const sheet = new HighlightStyles({ selected: [orange, cyanHalo] });
    const closer = piece(new Highlight({ style: 'selected' }), green);
    closer.highlightStyles = sheet;
    const farther = piece(green, new Highlight({ style: 'selected' }));
    farther.highlightStyles = sheet;
    const c = render(closer, camera, renderer).pixels,
      f = render(farther, camera, renderer).pixels;
    const sc = signatures(c, distance, reference.ids),
      sf = signatures(f, distance, reference.ids);
    console.log(
      `Silhouette after the Highlight: ${greenPixels(c)} green, ${sc.silhouette} orange, halo ${sc.halo}; before it: ${greenPixels(f)} green, ${sf.silhouette} orange, halo ${sf.halo}`,
    );
    assert.ok(
      greenPixels(c) > 150 && sc.silhouette === 0 && sc.halo > 150,
      "the closer Silhouette wins; the style's Halo stays",
    );
    assert.ok(greenPixels(f) === 0 && sf.silhouette > 150, 'the style overrides the farther Silhouette');
    renderer.dispose();
  });

  test('a shape both selected and planned shows both styles (Highlight is poly)', () => {
    const renderer = new Renderer(device);
    const scene = piece(new Highlight({ style: 'selected' }), new Highlight({ style: 'planned' }));
    scene.highlightStyles = new HighlightStyles({ selected: [orange], planned: [magentaEdges] });
    const both = look(scene, renderer);
    console.log(`selected + planned: ${JSON.stringify(both)}`);
    assert.ok(both.silhouette > 100 && both.edges > 60 && both.halo === 0);
    renderer.dispose();
  });

  test('the default sheet styles selected, emphasised and planned', () => {
    const renderer = new Renderer(device);
    for (const style of ['selected', 'emphasised', 'planned']) {
      const { explain } = render(piece(new Highlight({ style })), camera, renderer);
      console.log(`default ${style}: ${passNames(explain).join(', ')}`);
      const expected = { selected: ['halo:', 'silhouette:'], emphasised: ['halo:'], planned: ['texture-edges'] }[
        style
      ]!;
      for (const prefix of expected)
        assert.ok(
          passNames(explain).some((p) => p.startsWith(prefix)),
          `${style} draws ${prefix}`,
        );
    }
    renderer.dispose();
  });

  test('a style the sheet does not define is refused before drawing, naming the Highlight and the style; the renderer stays usable', () => {
    const renderer = new Renderer(device);
    const scene = piece(new Highlight({ name: 'proposal', style: 'draft' }));
    scene.highlightStyles = new HighlightStyles({ selected: [orange] });
    assert.throws(
      () => renderer.render(scene, camera),
      (e: Error) => {
        console.log(`refused: ${e.message}`);
        return (
          e instanceof HighlightStyleError &&
          e.style === 'draft' &&
          /Highlight "proposal" has style "draft", which HighlightStyles #\d+ does not define \(styles: "selected"\)/.test(
            e.message,
          )
        );
      },
    );
    assert.equal(device.state.depth, 0, 'no render state left pushed');
    scene.highlightStyles.set('draft', [magentaEdges]);
    assert.ok(look(scene, renderer).edges > 60, 'defined now, it renders');
    assert.throws(
      () => new HighlightStyles({ selected: [new ToonShading() as never] }),
      /styles\.selected\[0\]: expected a Silhouette, Halo or TextureEdges/,
    );
    assert.throws(
      () => new HighlightStyles({ selected: [orange, new Silhouette()] }),
      /at most one Silhouette per style/,
    );
    assert.throws(() => new Highlight({ style: '' }), /style: expected a non-empty style name/);
    renderer.dispose();
  });
});

describe('highlights in a stencil mirror (§6.3.5, Abb. 28)', () => {
  const camera = new PerspectiveCamera({ fovY: 0.8, near: 0.1, far: 50, position: [2.2, 2, 5], target: [0, 0.8, 0] });
  const mirrorScene = (pieceInMirror: boolean, highlighted = true) => {
    const wall = new PlanarMirror({ name: 'wall', brightness: 0.9 });
    return new Scene(
      [
        new AmbientLight({ intensity: 0.3 }),
        new DirectionalLight({ direction: [-0.3, -1, -0.5] }),
        new Group([
          ...(pieceInMirror ? [new Mirrored({ mirror: wall })] : []),
          Transform.translate(0, 0.6, 0),
          ...(highlighted ? [new Highlight({ style: 'selected' })] : []),
          new Shape(box({ size: 0.8 }), { name: 'piece', material: { diffuse: [0.3, 0.6, 0.3] } }),
        ]),
        new Group([
          Transform.translate(0, 1.2, -1.5),
          wall,
          new Shape(plane({ width: 5, height: 2.4 }), { name: 'wall mirror', material: { diffuse: [0.5, 0.5, 0.55] } }),
        ]),
      ],
      {
        background: [0, 0, 0, 1],
        highlightStyles: new HighlightStyles({ selected: [new Halo({ color: [0, 1, 1], width: 10, opacity: 0.8 })] }),
      },
    );
  };
  const cyan = (pixels: Pixels) => {
    let n = 0;
    for (let p = 0; p < pixels.length; p += 4)
      if (pixels[p + 2]! - pixels[p]! > 60 && pixels[p + 1]! - pixels[p]! > 60) n++;
    return n;
  };

  test('a selected piece glows in the reflection too, through its style', () => {
    const renderer = new Renderer(device);
    const { pixels, explain } = render(mirrorScene(true), camera, renderer);
    save('mirror-halo', pixels);
    const inMirror = cyan(pixels);
    const notReflected = cyan(render(mirrorScene(false), camera, renderer).pixels);
    const plain = cyan(render(mirrorScene(true, false), camera, renderer).pixels);
    console.log(
      `cyan glow pixels: ${inMirror} with the reflection, ${notReflected} with the piece not in the mirror, ${plain} without the Highlight`,
    );
    console.log(passNames(explain).join(' → '));
    assert.equal(plain, 0);
    assert.ok(notReflected > 100, "the piece glows in the camera's view");
    assert.ok(inMirror - notReflected > 50, 'its reflection glows too');
    const composite = explain.match(
      /^(\d+)\. halo:composite:Shape "wall mirror"#1 \[non-shading\] by HaloTechnique for Halo: .*weighted by the mirror's brightness 0\.9/m,
    );
    const surface = explain.match(/^(\d+)\. mirror-surface:/m);
    assert.ok(composite && surface, "a composite pass in the mirror's view");
    assert.ok(Number(composite[1]) > Number(surface[1]), 'after the mirror surface is drawn');
    renderer.dispose();
  });

  test('each highlight type shows in the reflection, and none in a mirror of brightness 0', () => {
    const renderer = new Renderer(device);
    for (const style of [
      [new Halo({ color: [0, 1, 1], width: 10, opacity: 0.8 })],
      [new Silhouette({ color: [0, 1, 1], width: 3 })],
      [new TextureEdges({ stroke: 'solid', color: [0, 1, 1], width: 2.5 })],
    ]) {
      const [bright, dark] = [0.9, 0].map((brightness) =>
        [true, false].map((inMirror) => {
          const scene = mirrorScene(inMirror);
          scene.highlightStyles = new HighlightStyles({ selected: style });
          const wall = (scene.children[3] as Group).children[1] as PlanarMirror;
          wall.brightness = brightness;
          const { pixels, explain } = render(scene, camera, renderer);
          if (style[0] instanceof TextureEdges && brightness > 0 && inMirror) {
            assert.match(
              explain,
              /^\d+\. mirror:[^[]+ \[full-shading\] by StencilMirrorTechnique for PlanarMirror with TextureEdgesTechnique for TextureEdges/m,
              'the strokes join the reflection pass',
            );
          }
          return cyan(pixels);
        }),
      );
      console.log(
        `${style[0]!.kind} in a mirror: cyan px with/without the piece in the mirror: ${bright!.join('/')} at brightness 0.9, ${dark!.join('/')} at brightness 0`,
      );
      assert.ok(bright![0]! > bright![1]! + 20, 'reflected at brightness 0.9');
      assert.equal(dark![0], dark![1], 'nothing reflected at brightness 0');
    }
    renderer.dispose();
  });

  test('strokes in the reflection lie on the edges of the box seen through the mirror (ray-traced virtual image)', () => {
    // A box turned so its reflection shows creases; the mirror at full brightness so strokes keep their colour.
    const wall = new PlanarMirror({ name: 'wall', brightness: 1 });
    const place = [Transform.translate(0, 0.6, 0), Transform.rotate(0.6, [0, 1, 0])];
    const boxMaterial = { diffuse: [0, 0, 0], specular: [0, 0, 0], emissive: [0, 0.15, 0] } as const;
    const mirrorAt = Transform.translate(0, 1.2, -1.5);
    const scene = new Scene(
      [
        new AmbientLight({ intensity: 0.3 }),
        new Group([
          new Mirrored({ mirror: wall }),
          ...place,
          new TextureEdges({ stroke: 'solid', color: [1, 0, 0], width: 2 }),
          new Shape(box({ size: 0.8 }), { material: boxMaterial }),
        ]),
        new Group([
          mirrorAt,
          wall,
          new Shape(plane({ width: 5, height: 2.4 }), {
            name: 'glass',
            material: { diffuse: [0, 0, 0], specular: [0, 0, 0] },
          }),
        ]),
      ],
      { background: [0, 0, 0, 1] },
    );
    const renderer = new Renderer(device);
    const { pixels } = render(scene, camera, renderer);
    save('mirror-edges', pixels);
    // Where the camera sees the glass: the mirror region.
    const direct = new ReferenceRayTracer(scene).render(camera, size, size);
    // Instances are numbered depth-first: the box is 0, the glass 1.
    const glass = 1;
    // The mirror image is the box reflected about the glass plane z = -1.5, seen directly (double-sided: the reflection flips its winding).
    const virtual = new Scene([
      new Group([
        Transform.translate(0, 0, -3),
        Transform.scale(1, 1, -1),
        ...place,
        new Shape(box({ size: 0.8 }), { material: { ...boxMaterial, doubleSided: true } }),
      ]),
    ]);
    const reflected = new ReferenceRayTracer(virtual).render(camera, size, size);
    const edges = distanceToEdges(reflected.ids, reflected.normals);
    // Away from the glass's border and from the box itself, whose own strokes reach a pixel or two onto the glass.
    const border = distanceToEdges(direct.ids, direct.normals);
    let strokes = 0,
      off = 0,
      edgePixels = 0,
      covered = 0;
    for (let k = 0; k < size * size; k++) {
      if (direct.ids[k] !== glass || border[k]! <= 3) continue;
      const [r, g, b] = rgb(pixels, k % size, Math.floor(k / size));
      const stroke = r > 150 && g < 60 && b < 60;
      if (stroke) {
        strokes++;
        if (edges[k]! > 2) off++;
      }
      if (edges[k] === 0 && reflected.ids[k]! >= 0) {
        edgePixels++;
        if (stroke) covered++;
      }
    }
    console.log(
      `reflected strokes: ${strokes} in the mirror (instance ${glass}), ${off} more than 2 px off the virtual box's edges; ${covered}/${edgePixels} reference edge pixels stroked`,
    );
    assert.ok(strokes > 100, 'the reflection has strokes');
    assert.equal(off, 0, 'every stroke in the mirror lies on a reflected edge');
    assert.ok(covered / edgePixels > 0.9, 'the reflected edges are stroked');
    renderer.dispose();
  });
});
