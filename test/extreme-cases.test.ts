/**
 * Numerical stability on stiff and extreme inputs (DESIGN §5). Each row of `cases`
 * names what it builds, what it measures and the threshold; it prints the measured
 * figure whether it passes or not. Later technique issues add rows (shadows at
 * grazing light, CSG with touching faces, …) to the same table.
 */
import assert from 'node:assert/strict';
import { patient } from './helpers/patience.js';
import { describe, test } from 'node:test';
import type { GLDevice } from '../src/gl/device.js';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { OrthographicCamera, PerspectiveCamera, type Camera } from '../src/scene/camera.js';
import { linearToSrgb, srgbToLinear } from '../src/scene/color.js';
import { GeometryError, InvalidValueError } from '../src/scene/errors.js';
import { box, plane, sphere } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import { AmbientLight, DirectionalLight, PointLight, SpotLight } from '../src/scene/light.js';
import { Material } from '../src/scene/material.js';
import { Mirrored, PlanarMirror } from '../src/scene/mirror.js';
import { Mesh } from '../src/scene/mesh.js';
import { Scene } from '../src/scene/scene.js';
import { Shape } from '../src/scene/shape.js';
import { Transform } from '../src/scene/transform.js';
import {
  depthConventionNames,
  supportsDepthConvention,
  type DepthConventionName,
} from '../src/techniques/core/depth-convention.js';
import { Renderer } from '../src/renderer.js';
import {
  zFightCamera,
  zFightFraction,
  zFightRatios,
  zFightScene,
  zFightSeparations,
} from './helpers/depth-precision.js';
import { measureDifference, type Image } from './helpers/image-compare.js';
import { headlessRenderer } from './helpers/headless-renderer.js';

/** What a case reports: one printable figure, whether it is within the threshold, and optional table lines. */
interface Measurement {
  readonly figure: string;
  readonly pass: boolean;
  readonly table?: readonly string[];
}

/** One row of the suite. */
interface ExtremeCase {
  readonly name: string;
  /** The scene, in words. */
  readonly scene: string;
  /** What is measured. */
  readonly measures: string;
  /** The threshold, in words. */
  readonly threshold: string;
  /** Builds the scene, renders, measures. */
  run(): Measurement;
}

const size = 128;
const { device, renderer } = headlessRenderer(size);

function render(
  scene: Scene,
  camera: Camera,
  on: { device: GLDevice; renderer: Renderer } = { device, renderer },
): Image {
  on.renderer.render(scene, camera);
  return { width: on.device.width, height: on.device.height, data: on.device.readPixels() };
}

const encode = (linear: number) => Math.round(255 * linearToSrgb(Math.min(1, Math.max(0, linear))));
const unlit = (colour: readonly [number, number, number]) => ({
  diffuse: [0, 0, 0] as const,
  specular: [0, 0, 0] as const,
  emissive: colour,
});

/** The conventions this context can use, the chosen one first. */
function conventionsHere(): DepthConventionName[] {
  const chosen = renderer.depthConvention.name;
  return [
    chosen,
    ...depthConventionNames.filter((n) => n !== chosen && supportsDepthConvention(n, device.capabilities)),
  ];
}

// ---- z-fighting against the far/near ratio --------------------------------------------------------------------

function zFightingTable(): Measurement {
  const chosen = renderer.depthConvention.name;
  const lines = [
    `far/near ratio:${zFightRatios.map((r) => r.toExponential(0).padStart(9)).join('')}   (wrong-surface pixels, ${size}², far = 1000, planes at ~100)`,
  ];
  let pass = true;
  let chosenWorst = 0;
  for (const separation of zFightSeparations) {
    for (const name of conventionsHere()) {
      const r = new Renderer(device, { depthConvention: name });
      try {
        const fractions = zFightRatios.map((ratio) =>
          zFightFraction(render(zFightScene(separation), zFightCamera(ratio), { device, renderer: r }).data),
        );
        for (const f of fractions) assert.ok(f.covered > 1000, `${name}: the planes cover ${f.covered} pixels`);
        if (name === chosen) chosenWorst = Math.max(chosenWorst, ...fractions.map((f) => f.fraction));
        // The measurement must be able to fail: 24-bit fixed-point depth loses at 1e6.
        if (name === 'conventional')
          pass &&= fractions[zFightRatios.indexOf(1e6)]!.fraction > 0.1 && fractions[0]!.fraction === 0;
        lines.push(
          `sep ${separation} ${name.padEnd(24)}${fractions.map((f) => `${(f.fraction * 100).toFixed(2)}%`.padStart(9)).join('')}`,
        );
      } finally {
        r.dispose();
      }
    }
  }
  return {
    figure: `chosen convention "${chosen}": worst ${(chosenWorst * 100).toFixed(2)}% wrong pixels`,
    pass: pass && chosenWorst === 0,
    table: lines,
  };
}

// ---- far from the origin ---------------------------------------------------------------------------------------

function offsetScene(origin: readonly [number, number, number]): { scene: Scene; camera: PerspectiveCamera } {
  const [x, y, z] = origin;
  const scene = new Scene(
    [
      new Group([
        Transform.translate(x, y, z),
        new AmbientLight({ intensity: 0.1 }),
        new DirectionalLight({ direction: [-0.3, -1, -0.6], intensity: 0.8 }),
        new PointLight({ position: [-2, 1.8, 1.5], intensity: 8, color: [0.3, 0.55, 1] }),
        new SpotLight({
          position: [2.5, 4, 1],
          direction: [-0.5, -1, -0.2],
          angle: 0.55,
          penumbra: 0.3,
          intensity: 30,
        }),
        new Group([
          Transform.rotate(-Math.PI / 2, [1, 0, 0]),
          new Shape(plane({ width: 8, height: 8 }), { material: { diffuse: [0.7, 0.7, 0.68] } }),
        ]),
        new Group([Transform.translate(-1.3, 0.5, 0), new Shape(box(), { material: { diffuse: [0.85, 0.2, 0.18] } })]),
        new Group([
          Transform.translate(0.3, 0.6, 0.9),
          new Shape(sphere({ radius: 0.6, widthSegments: 48, heightSegments: 24 }), {
            material: { diffuse: [0.9, 0.9, 0.9], specular: [0.6, 0.6, 0.6], shininess: 80 },
          }),
        ]),
      ]),
    ],
    { background: [0.1, 0.1, 0.14, 1] },
  );
  const camera = new PerspectiveCamera({
    fovY: 0.8,
    near: 0.1,
    far: 50,
    position: [x + 3.2, y + 3, z + 5.5],
    target: [x, y + 0.4, z],
  });
  return { scene, camera };
}

function farFromOrigin(offset: number): Measurement {
  const atOrigin = offsetScene([0, 0, 0]);
  const reference = render(atOrigin.scene, atOrigin.camera);
  const far = offsetScene([offset, -offset / 2, offset]);
  const image = render(far.scene, far.camera);
  const d = measureDifference(image, reference, { threshold: 0.1 });
  return {
    figure: `RMSE ${d.rmse.toFixed(3)}/255, max ${d.maxError}, ${(d.fraction * 100).toFixed(3)}% pixels differ`,
    pass: d.rmse <= 0.5 && d.fraction <= 0.001,
  };
}

// ---- grazing view angles ---------------------------------------------------------------------------------------

/**
 * A 1000×1000 floor in 40×40 quads seen from 1 unit above it, looking at the horizon,
 * with a red plane 0.001 below it. Every pixel whose four corner rays all hit the floor
 * (computed in float64) must show the floor: background there is a hole, red a sparkle.
 */
function grazingFloor(name: DepthConventionName): {
  holes: number;
  sparkles: number;
  checked: number;
  maxAngle: number;
} {
  const floor = (y: number, colour: readonly [number, number, number]) =>
    new Group([
      Transform.translate(0, y, 0),
      Transform.rotate(-Math.PI / 2, [1, 0, 0]),
      new Shape(plane({ width: 1000, height: 1000, widthSegments: 40, heightSegments: 40 }), {
        material: unlit(colour),
      }),
    ]);
  const scene = new Scene([floor(-0.001, [1, 0, 0]), floor(0, [0.5, 0.5, 0.5])], { background: [0, 0, 1, 1] });
  const fovY = 0.8;
  const camera = new PerspectiveCamera({ fovY, near: 0.1, far: 2000, position: [0, 1, 0], target: [0, 1, -1] });
  const r = new Renderer(device, { depthConvention: name });
  const image = (() => {
    try {
      return render(scene, camera, { device, renderer: r });
    } finally {
      r.dispose();
    }
  })();
  const t = Math.tan(fovY / 2);
  // The view ray through window point (px, py); the camera looks down −Z with +Y up.
  const hits = (px: number, py: number) => {
    const dx = ((px / size) * 2 - 1) * t,
      dy = ((py / size) * 2 - 1) * t;
    if (dy >= 0) return null;
    const s = 1 / -dy;
    return Math.abs(dx * s) < 500 && s < 500 ? Math.acos(-dy / Math.hypot(dx, dy, 1)) : null;
  };
  const grey = encode(srgbToLinear(0.5));
  let holes = 0,
    sparkles = 0,
    checked = 0,
    maxAngle = 0;
  for (let j = 0; j < size; j++) {
    for (let i = 0; i < size; i++) {
      const corners = [hits(i, j), hits(i + 1, j), hits(i, j + 1), hits(i + 1, j + 1)];
      if (corners.some((c) => c === null)) continue;
      checked++;
      maxAngle = Math.max(maxAngle, ...(corners as number[]));
      const p = (j * size + i) * 4;
      const [rr, g, b] = [image.data[p]!, image.data[p + 1]!, image.data[p + 2]!];
      if (b > 200 && rr < 50) holes++;
      else if (rr > g + 50) sparkles++;
      else
        assert.ok(
          Math.abs(rr - grey) <= 1 && Math.abs(g - grey) <= 1,
          `floor pixel (${i}, ${j}) is ${rr},${g},${b}, want ${grey}`,
        );
    }
  }
  return { holes, sparkles, checked, maxAngle: (maxAngle * 180) / Math.PI };
}

function grazing(): Measurement {
  const table: string[] = [];
  let chosen = { holes: -1, sparkles: -1, checked: 0, maxAngle: 0 };
  for (const name of conventionsHere()) {
    const m = grazingFloor(name);
    if (name === renderer.depthConvention.name) chosen = m;
    table.push(
      `${name.padEnd(24)} holes ${m.holes}, red sparkles ${m.sparkles} of ${m.checked} floor pixels (view angles up to ${m.maxAngle.toFixed(2)}°)`,
    );
  }
  return {
    figure: `${chosen.holes} holes, ${chosen.sparkles} sparkles of ${chosen.checked} pixels, angles up to ${chosen.maxAngle.toFixed(2)}°`,
    pass: chosen.holes === 0 && chosen.sparkles === 0 && chosen.maxAngle > 89.5 && chosen.checked > 1000,
    table,
  };
}

// ---- coplanar faces --------------------------------------------------------------------------------------------

function coplanar(): Measurement {
  // The same plane twice under the same transform, drawn by two different programs
  // (single- and double-sided): `invariant gl_Position` makes their depths bit-equal.
  const facet = plane({ width: 3, height: 3, widthSegments: 7, heightSegments: 5 });
  const scene = new Scene(
    [
      Transform.rotate(-1.1, [1, 0.3, 0]),
      new Shape(facet, { material: unlit([0, 0, 1]) }),
      new Shape(facet, { material: { ...unlit([1, 1, 0]), doubleSided: true } }),
    ],
    { background: [0, 0, 0, 1] },
  );
  const camera = new PerspectiveCamera({ fovY: 0.8, near: 0.01, far: 1e5, position: [0, 0, 4], target: [0, 0, 0] });
  const images = [render(scene, camera), render(scene, camera), render(scene, camera)];
  let first = 0,
    second = 0;
  for (let i = 0; i < images[0]!.data.length; i += 4) {
    if (images[0]!.data[i + 2]! > 128) first++;
    else if (images[0]!.data[i]! > 128) second++;
  }
  const repeats = images.slice(1).map((im) => measureDifference(im, images[0]!).maxError);
  return {
    figure: `first-drawn face wins on ${first} pixels, second on ${second}; repeated renders differ by at most ${Math.max(...repeats)}/255`,
    pass: first > 2000 && second === 0 && repeats.every((e) => e === 0),
  };
}

// ---- degenerate and huge triangles -----------------------------------------------------------------------------

const litGrey = new Material({ diffuse: [0.6, 0.6, 0.6], specular: [0.3, 0.3, 0.3], shininess: 16 });
const lights = () => [
  new AmbientLight({ intensity: 0.1 }),
  new DirectionalLight({ direction: [0, -1, -0.2] }),
  new PointLight({ position: [0, 3, -2], intensity: 2 }),
];

function degenerateTriangles(): Measurement {
  const quad = [-1, 0, -1, 1, 0, -1, 1, 0, 1, -1, 0, 1];
  const clean = new Mesh({ positions: quad, indices: [0, 3, 2, 0, 2, 1] }).computeNormals();
  // Plus a repeated-index triangle, a collinear one, one with three equal corners and a sliver of area ~1e-14.
  const dirty = new Mesh({
    positions: [
      ...quad,
      0,
      0,
      0,
      0.5,
      0,
      0.5,
      0.25,
      0,
      0.25,
      0.3,
      0,
      0.3,
      0.3,
      0,
      0.3,
      0.3,
      0,
      0.3,
      -0.5,
      0,
      0,
      0.5,
      0,
      1e-14,
      0.5,
      0,
      0,
    ],
    indices: [0, 3, 2, 0, 2, 1, 0, 0, 1, 4, 5, 6, 7, 8, 9, 10, 11, 12],
  }).computeNormals();
  const camera = new PerspectiveCamera({ fovY: 0.9, near: 0.1, far: 20, position: [0, 2, 2.5], target: [0, 0, 0] });
  const a = render(new Scene([...lights(), new Shape(clean, { attributes: [litGrey] })]), camera);
  const b = render(new Scene([...lights(), new Shape(dirty, { attributes: [litGrey] })]), camera);
  const d = measureDifference(b, a, { threshold: 0 });
  const topology = dirty.topology();
  return {
    figure: `${topology.degenerateTriangles} zero-area triangles: image differs from the clean mesh by max ${d.maxError}/255 on ${d.mismatched} pixels`,
    pass: topology.degenerateTriangles === 4 && d.maxError === 0,
  };
}

function hugeTriangles(): Measurement {
  // One triangle 2e7 across lit straight from above: every floor pixel has the same colour.
  const mesh = new Mesh({ positions: [-1e7, 0, 1e7, 1e7, 0, 1e7, 0, 0, -1e7], normals: [0, 1, 0, 0, 1, 0, 0, 1, 0] });
  const material = new Material({ diffuse: [0.6, 0.6, 0.6], specular: [0, 0, 0] });
  const scene = new Scene(
    [
      new AmbientLight({ intensity: 0.1 }),
      new DirectionalLight({ direction: [0, -1, 0], intensity: 0.5 }),
      new Shape(mesh, { attributes: [material] }),
    ],
    { background: [0, 0, 1, 1] },
  );
  const camera = new PerspectiveCamera({ fovY: 0.8, near: 0.1, far: 1e8, position: [3, 1, 2], target: [3, 0.8, -10] });
  const image = render(scene, camera);
  const want = encode(srgbToLinear(0.6) * 0.6);
  let floor = 0,
    wrong = 0,
    sky = 0;
  for (let i = 0; i < image.data.length; i += 4) {
    const [r, g, b] = [image.data[i]!, image.data[i + 1]!, image.data[i + 2]!];
    if (b === 255 && r === 0) {
      sky++;
      continue;
    }
    floor++;
    if (Math.abs(r - want) > 1 || Math.abs(g - want) > 1 || Math.abs(b - want) > 1) wrong++;
  }
  // The camera looks 1° down: floor up to near the middle row, then sky beyond the triangle's far corner.
  return {
    figure: `${floor} floor pixels, ${wrong} off the expected ${want}/255; ${sky} sky`,
    pass: wrong === 0 && floor > 0.4 * size * size && sky > 0.4 * size * size,
  };
}

// ---- viewports ---------------------------------------------------------------------------------------------------

function viewport(side: number): Measurement {
  const d = createHeadlessDevice(side, side);
  const r = new Renderer(d);
  try {
    const scene = new Scene([new Shape(plane({ width: 4, height: 4 }), { material: unlit([0.2, 0.4, 0.8]) })], {
      background: [0, 0, 0, 1],
    });
    const camera = new OrthographicCamera({ near: 1, far: 20, position: [0, 0, 10], target: [0, 0, 0] });
    const started = performance.now();
    const image = render(scene, camera, { device: d, renderer: r });
    const ms = performance.now() - started;
    const want = [0.2, 0.4, 0.8].map((c) => Math.round(c * 255));
    let wrong = 0;
    for (let i = 0; i < image.data.length; i += 4) {
      if (
        Math.abs(image.data[i]! - want[0]!) > 1 ||
        Math.abs(image.data[i + 1]! - want[1]!) > 1 ||
        Math.abs(image.data[i + 2]! - want[2]!) > 1
      )
        wrong++;
    }
    return {
      figure: `${side}×${side}: ${wrong} of ${side * side} pixels wrong; render + readPixels ${ms.toFixed(0)} ms`,
      pass: wrong === 0,
    };
  } finally {
    r.dispose();
    d.dispose();
  }
}

// ---- NaN / Infinity ------------------------------------------------------------------------------------------------

/** One bad input: what to do, and the message that must come back. */
interface Rejection {
  readonly what: string;
  readonly act: () => void;
  readonly message: RegExp;
  /** Undoes a change that was accepted by the scene but refused by the renderer. */
  readonly undo?: () => void;
}

function rejections(): Measurement {
  const lamp = new PointLight({ name: 'lamp', position: [0, 2, 1], intensity: 3 });
  const sun = new DirectionalLight({ name: 'sun', direction: [0, -1, -1] });
  const paint = new Material({ name: 'paint', diffuse: [0.8, 0.3, 0.2] });
  const mover = Transform.translate(0.2, 0, 0, { name: 'mover' });
  const content = new Group([mover, new Shape(sphere(), { name: 'ball', attributes: [paint] })], { name: 'content' });
  const scene = new Scene([new AmbientLight({ intensity: 0.1 }), sun, lamp, content], {
    background: [0.1, 0.1, 0.1, 1],
  });
  const camera = new PerspectiveCamera({ name: 'eye', position: [0, 1, 4], target: [0, 0, 0] });
  const before = render(scene, camera);
  const blowUp = [
    Transform.scale(1e20, 1e20, 1e20, { name: 'grow' }),
    Transform.scale(1e20, 1e20, 1e20, { name: 'grow-more' }),
  ];
  const cases: Rejection[] = [
    {
      what: 'NaN translation',
      act: () => content.insert(0, Transform.translate(NaN, 0, 0)),
      message: /^Transform\.translate\.offset: expected \[x, y, z\] of finite numbers, got \[NaN, 0, 0\]$/,
    },
    {
      what: 'Infinity in a matrix',
      act: () => {
        mover.matrix = [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, Infinity, 0, 0, 1];
      },
      message: /^Transform "mover"\.matrix: expected 16 finite numbers, got \[1, 0, 0, 0, 0, 1, … \(16 items\)\]$/,
    },
    {
      what: 'NaN vertex',
      act: () => new Mesh({ name: 'bad', positions: [0, 0, 0, 1, NaN, 0, 0, 1, 0] }),
      message: /^mesh "bad": position 1 is NaN$/,
    },
    {
      what: 'Infinity camera position',
      act: () => {
        camera.position = [0, Infinity, 4];
      },
      message: /^PerspectiveCamera "eye"\.position: expected \[x, y, z\] of finite numbers, got \[0, Infinity, 4\]$/,
    },
    {
      what: 'NaN near plane',
      act: () => camera.setClipRange(NaN, 100),
      message: /^PerspectiveCamera "eye"\.near: expected positive finite number, got NaN$/,
    },
    {
      what: 'NaN field of view',
      act: () => {
        camera.fovY = NaN;
      },
      message: /^PerspectiveCamera "eye"\.fovY: expected angle in radians in \(0, π\), got NaN$/,
    },
    {
      what: 'Infinity light intensity',
      act: () => {
        sun.intensity = Infinity;
      },
      message: /^DirectionalLight "sun"\.intensity: expected finite number ≥ 0, got Infinity$/,
    },
    {
      what: 'NaN light direction',
      act: () => {
        sun.direction = [NaN, -1, 0];
      },
      message:
        /^DirectionalLight "sun"\.direction: expected non-zero \[x, y, z\] of finite numbers, got \[NaN, -1, 0\]$/,
    },
    {
      what: 'NaN material colour',
      act: () => {
        paint.diffuse = [NaN, 0, 0];
      },
      message: /^Material "paint"\.diffuse: /,
    },
    {
      what: 'NaN shininess',
      act: () => {
        paint.shininess = NaN;
      },
      message: /^Material "paint"\.shininess: .*got NaN$/,
    },
    {
      what: 'world transform overflowing float32 (finite in float64)',
      act: () => {
        content.insert(0, blowUp[1]!);
        content.insert(0, blowUp[0]!);
        renderer.render(scene, camera);
      },
      message:
        /^Transform "grow-more"\.matrix: makes the world transform reach 1e\+40, beyond float32 \(±3\.4e38\); nothing after it can be drawn$/,
      undo: () => {
        for (const t of blowUp) content.remove(t);
      },
    },
    {
      what: 'light position overflowing float32',
      act: () => {
        lamp.position = [1e39, 0, 0];
        renderer.render(scene, camera);
      },
      message:
        /^PointLight "lamp"\.position: gives \[.*\] on the GPU side, beyond float32 \(±3\.4e38\); use smaller values$/,
      undo: () => {
        lamp.position = [0, 2, 1];
      },
    },
    {
      what: 'camera so far away that camera-relative coordinates overflow',
      act: () => {
        camera.position = [0, 1, 1e39];
        renderer.render(scene, camera);
      },
      message:
        /^PerspectiveCamera "eye"\.position: is so far from Shape "ball" that its camera-relative transform reaches 1e\+39, beyond float32/,
      undo: () => {
        camera.position = [0, 1, 4];
      },
    },
  ];
  const table: string[] = [];
  let pass = true;
  for (const c of cases) {
    let message = '(nothing thrown)';
    try {
      c.act();
    } catch (error) {
      assert.ok(error instanceof InvalidValueError || error instanceof GeometryError, `${c.what}: ${String(error)}`);
      message = (error as Error).message;
    }
    c.undo?.();
    const ok = c.message.test(message);
    assert.equal(device.state.depth, 0, `${c.what}: no render state left pushed`);
    const again = measureDifference(render(scene, camera), before, { threshold: 0 });
    pass &&= ok && again.maxError === 0;
    table.push(`${ok ? 'ok  ' : 'FAIL'} ${c.what}: "${message}"; next render differs by max ${again.maxError}/255`);
  }
  return {
    figure: `${table.filter((l) => l.startsWith('ok')).length} of ${cases.length} rejected with the expected message`,
    pass,
    table,
  };
}

// ---- topology ----------------------------------------------------------------------------------------------------

function nonManifold(): Measurement {
  // Three triangles on one edge (a "book" of three pages).
  const book = new Mesh({
    positions: [0, 0, 0, 0, 1, 0, 1, 0, 0, -1, 0, 0, 0, 0, 1],
    indices: [0, 1, 2, 1, 0, 3, 0, 1, 4],
  });
  const t = book.topology();
  const closedBox = box().topology();
  const open = plane().topology();
  return {
    figure: `book: closed ${t.closed}, ${t.nonManifoldEdges} non-manifold edge(s), ${t.openEdges} open; box closed ${closedBox.closed}; plane ${open.openEdges} open edges`,
    pass: !t.closed && t.nonManifoldEdges === 1 && closedBox.closed && !open.closed && open.openEdges === 4,
  };
}

/**
 * A wall mirror seen ever more edge-on (§3.4.1): the reflected camera's oblique near
 * plane lies in the mirror, so a Mirrored box *behind* the mirror must never show,
 * while the box in front keeps its reflection — stencil and texture mirrors.
 */
function grazingMirror(): Measurement {
  const lines: string[] = [];
  let pass = true;
  const hidden = [0.9, 0.1, 0.9] as const,
    front = [0.1, 0.9, 0.2] as const;
  const count = (image: Image, c: readonly [number, number, number]) => {
    let n = 0;
    // Material colours are sRGB: the frame encodes them back to these bytes.
    const want = c.map((v) => Math.round(v * 255));
    for (let p = 0; p < image.width * image.height; p++) {
      if (
        Math.abs(image.data[4 * p]! - want[0]!) +
          Math.abs(image.data[4 * p + 1]! - want[1]!) +
          Math.abs(image.data[4 * p + 2]! - want[2]!) <
        30
      )
        n++;
    }
    return n;
  };
  for (const technique of ['stencil', 'texture'] as const) {
    for (const degrees of [80, 85, 88, 89, 89.5]) {
      const mirror = new PlanarMirror({ brightness: 1, technique });
      const scene = new Scene(
        [
          new Mirrored({ mirror }),
          new Group([Transform.translate(-1.5, 1, 1.2), new Shape(box({ size: 0.8 }), { material: unlit(front) })]),
          new Group([Transform.translate(0, 1, -1.5), new Shape(box({ size: 1.2 }), { material: unlit(hidden) })]),
          new Group([
            Transform.translate(0, 1, 0),
            mirror,
            new Shape(plane({ width: 24, height: 8 }), { material: unlit([0.05, 0.05, 0.05]) }),
          ]),
        ],
        { background: [0, 0, 0, 1] },
      );
      const a = (degrees * Math.PI) / 180;
      const camera = new PerspectiveCamera({
        fovY: 0.9,
        near: 0.05,
        far: 60,
        position: [6 * Math.sin(a), 1.2, 6 * Math.cos(a)],
        target: [-1, 1, 0],
      });
      const image = render(scene, camera);
      const leaked = count(image, hidden),
        reflected = count(image, front);
      lines.push(
        `${technique} mirror at ${degrees}° from its normal: hidden box ${leaked} px, front box and its reflection ${reflected} px`,
      );
      if (leaked > 0 || reflected === 0) pass = false;
    }
  }
  return { figure: pass ? 'no leak at any angle' : 'a leak or a lost reflection', pass, table: lines };
}

const cases: readonly ExtremeCase[] = [
  {
    name: 'near/far ratios from 1e3 to 1e9',
    scene: 'two parallel planes 0.05 and 0.001 apart at ~100 units, tilted 70°, far plane drawn first',
    measures: 'fraction of pixels where the far plane wins, per ratio and depth convention',
    threshold: 'chosen convention 0 at every ratio; conventional fails at 1e6 (the measurement can fail)',
    run: zFightingTable,
  },
  {
    name: 'scene 1e6 units from the origin',
    scene: 'lit floor, box, sphere, 4 lights, translated by (1e6, −5e5, 1e6) with the camera',
    measures: 'image difference to the same scene at the origin',
    threshold: 'RMSE ≤ 0.5/255, ≤ 0.1% pixels differ',
    run: () => farFromOrigin(1e6),
  },
  {
    name: 'scene 1e9 units from the origin',
    scene: 'as above, offset (1e9, −5e8, 1e9)',
    measures: 'image difference to the scene at the origin',
    threshold: 'RMSE ≤ 0.5/255, ≤ 0.1% pixels differ',
    run: () => farFromOrigin(1e9),
  },
  {
    name: 'grazing view angles',
    scene: '1000² floor of 40² quads seen from 1 unit above, red plane 0.001 below',
    measures: 'holes (background) and sparkles (red) among pixels that must show the floor',
    threshold: '0 and 0, angles beyond 89.5°',
    run: grazing,
  },
  {
    name: 'coplanar faces',
    scene: 'one plane drawn twice under one transform by two programs',
    measures: 'pixels won by the second face; repeatability',
    threshold: 'first drawn wins everywhere, bit-identical repeats',
    run: coplanar,
  },
  {
    name: 'degenerate triangles',
    scene: 'a quad with four zero-area triangles added',
    measures: 'difference to the clean quad',
    threshold: 'bit-identical',
    run: degenerateTriangles,
  },
  {
    name: 'huge triangles',
    scene: 'one triangle 2e7 units across, viewed from 1 unit above',
    measures: 'floor pixels off the hand-computed colour',
    threshold: '0 (±1/255)',
    run: hugeTriangles,
  },
  {
    name: '1×1 viewport',
    scene: 'an unlit plane filling the view',
    measures: 'wrong pixels',
    threshold: '0',
    run: () => viewport(1),
  },
  // 4096² takes ~1 s on llvmpipe for this scene (measured; see the printed time), affordable in the suite.
  {
    name: '4096² viewport',
    scene: 'an unlit plane filling the view',
    measures: 'wrong pixels, time',
    threshold: '0',
    run: () => viewport(4096),
  },
  {
    name: 'NaN and Infinity in inputs',
    scene: 'a lit sphere; bad values in transforms, vertices, camera, lights, material; float32 overflow',
    measures: 'error message per input; image after the rejection',
    threshold: 'message names node and property; next render bit-identical',
    run: rejections,
  },
  {
    name: 'mirror at grazing angles',
    scene: 'a wall mirror seen 80°–89.5° from its normal; a Mirrored box in front of it and one behind it',
    measures: 'pixels of the box behind the mirror (the oblique near plane must cut it away), per technique and angle',
    threshold: '0 at every angle, the front box still seen',
    run: grazingMirror,
  },
  {
    name: 'non-manifold mesh',
    scene: 'three triangles on one edge; a box; a plane',
    measures: 'topology()',
    threshold: 'book non-manifold, box closed, plane open',
    run: nonManifold,
  },
];

describe('extreme cases of the standard renderer', () => {
  test('the renderer reports its depth convention', () => {
    console.log(renderer.explain());
    assert.equal(
      renderer.depthConvention.name,
      device.capabilities.clipControl ? 'reversed-z' : 'reversed-fragment-depth',
    );
  });
  for (const c of cases) {
    test(c.name, { timeout: patient(120_000) }, () => {
      const m = c.run();
      for (const line of m.table ?? []) console.log(`  ${line}`);
      console.log(`${c.name}: ${c.measures} = ${m.figure} (threshold: ${c.threshold})`);
      assert.ok(m.pass, `${c.name} [${c.scene}]: ${m.figure}; threshold ${c.threshold}`);
    });
  }
});
