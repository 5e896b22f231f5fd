/**
 * The CSG library on its own (effectgraph/csg): a partial product is rendered into the
 * depth buffer by renderCSG, then shaded with depth test EQUAL by the page's own
 * Lambert program. Nothing here uses the scene graph's renderer; the scene module
 * only supplies meshes and the orbit-able camera.
 */
import { installPageChrome } from '../shared/page-chrome.js';
import { OrbitControls, startRenderLoop } from '../../src/browser.js';
import { mat4 } from 'gl-matrix';
import {
  renderCSG,
  shadeCSG,
  shadeNearCaps,
  type CSGOptions,
  type CSGReport,
  type Primitive,
} from '../../src/csg/index.js';
import { GpuProgram, type GLDevice } from '../../src/extend.js';
import { PerspectiveCamera, box, cylinder, sphere, torus, type Mesh } from '../../src/index.js';
import { createDeviceOrExplain } from '../shared/demo-device.js';
import { FrameMeter } from '../shared/frame-meter.js';

installPageChrome();

const canvas = document.getElementById('view') as HTMLCanvasElement;
const info = document.getElementById('info') as HTMLElement;
const controls = document.getElementById('controls') as HTMLFormElement;

const device = createDeviceOrExplain(canvas, { antialias: false });
const { gl } = device;

/** A solid of the demo: GPU mesh (positions at 0, normals at 1), model matrix, operation, colour. */
interface Solid {
  vao: WebGLVertexArrayObject;
  count: number;
  indexType: number;
  mesh: Mesh;
  model: mat4;
  operation: Primitive['operation'];
  convexity: number;
  color: [number, number, number];
}

const uploaded = new Map<Mesh, { vao: WebGLVertexArrayObject; count: number; indexType: number }>();
function upload(mesh: Mesh) {
  let u = uploaded.get(mesh);
  if (u) return u;
  const vao = gl.createVertexArray()!;
  gl.bindVertexArray(vao);
  for (const [location, data] of [
    [0, mesh.positions],
    [1, mesh.normals!],
  ] as const) {
    gl.bindBuffer(gl.ARRAY_BUFFER, gl.createBuffer());
    gl.bufferData(gl.ARRAY_BUFFER, data, gl.STATIC_DRAW);
    gl.enableVertexAttribArray(location);
    gl.vertexAttribPointer(location, 3, gl.FLOAT, false, 0, 0);
  }
  const indices = mesh.indices!;
  gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, gl.createBuffer());
  gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, indices, gl.STATIC_DRAW);
  gl.bindVertexArray(null);
  u = { vao, count: indices.length, indexType: indices instanceof Uint32Array ? gl.UNSIGNED_INT : gl.UNSIGNED_SHORT };
  uploaded.set(mesh, u);
  return u;
}

function solid(
  mesh: Mesh,
  model: mat4,
  operation: Primitive['operation'],
  color: [number, number, number],
  convexity = 1,
): Solid {
  return { ...upload(mesh), mesh, model, operation, convexity, color };
}

const at = (
  t: [number, number, number],
  s: [number, number, number] = [1, 1, 1],
  r?: [number, [number, number, number]],
) => {
  const m = mat4.fromTranslation(mat4.create(), t);
  if (r) mat4.rotate(m, m, r[0], r[1]);
  return mat4.scale(m, m, s);
};
const ball = sphere({ radius: 1, widthSegments: 48, heightSegments: 24 });
const rod = cylinder({ radius: 1, height: 2, radialSegments: 48 });
const cube = box({ size: 2 });
const scenes: Record<string, Solid[]> = {
  widget: [
    solid(ball, at([0, 0, 0], [1.3, 1.3, 1.3]), 'intersection', [0.85, 0.3, 0.25]),
    solid(cube, at([0, 0, 0]), 'intersection', [0.9, 0.75, 0.3]),
    solid(rod, at([0, 0, 0], [0.5, 1.6, 0.5]), 'subtraction', [0.3, 0.6, 0.9]),
    solid(rod, at([0, 0, 0], [0.5, 1.6, 0.5], [Math.PI / 2, [0, 0, 1]]), 'subtraction', [0.3, 0.8, 0.5]),
    solid(rod, at([0, 0, 0], [0.5, 1.6, 0.5], [Math.PI / 2, [1, 0, 0]]), 'subtraction', [0.7, 0.45, 0.9]),
  ],
  basic: [
    solid(ball, at([-0.35, 0, 0]), 'intersection', [0.85, 0.3, 0.25]),
    solid(ball, at([0.35, 0, 0]), 'intersection', [0.9, 0.75, 0.3]),
    solid(ball, at([0, 0.2, 0.3], [0.35, 1.4, 0.5]), 'subtraction', [0.3, 0.6, 0.9]),
  ],
  concave: [
    solid(
      torus({ radius: 1, tube: 0.35, radialSegments: 24, tubularSegments: 64 }),
      at([0, 0, 0], [1, 1, 1], [0.5, [1, 0, 0]]),
      'intersection',
      [0.9, 0.75, 0.3],
      2,
    ),
    solid(cube, at([0, 0, 0], [1.5, 0.25, 1.5]), 'intersection', [0.85, 0.3, 0.25]),
    solid(ball, at([0.9, 0, 0.3], [0.45, 0.45, 0.45]), 'subtraction', [0.3, 0.6, 0.9]),
  ],
  grid: [
    solid(cube, at([0, 0, 0], [1.4, 0.3, 1.4]), 'intersection', [0.85, 0.8, 0.7]),
    ...Array.from({ length: 25 }, (_, i) =>
      solid(
        ball,
        at([-1 + (i % 5) * 0.5, 0.3, -1 + Math.floor(i / 5) * 0.5], [0.22, 0.22, 0.22]),
        'subtraction',
        [0.3, 0.6, 0.9],
      ),
    ),
  ],
};

const shading = new GpuProgram(
  device,
  `#version 300 es
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
uniform mat4 uTransform;
uniform mat4 uModel;
out vec3 vNormal;
void main() { vNormal = mat3(uModel) * normal; gl_Position = uTransform * vec4(position, 1.0); }`,
  `#version 300 es
precision highp float;
in vec3 vNormal;
uniform vec3 uColor;
out vec4 fragColor;
void main() {
  // Subtracted primitives show their back faces: the normal points into the product, so flip it.
  vec3 n = normalize(vNormal) * (gl_FrontFacing ? 1.0 : -1.0);
  float light = 0.25 + 0.75 * max(dot(n, normalize(vec3(0.4, 0.8, 0.5))), 0.0);
  fragColor = vec4(uColor * light, 1.0);
}`,
  'csg demo shading',
);

const camera = new PerspectiveCamera({
  fovY: (45 * Math.PI) / 180,
  near: 0.5,
  far: 30,
  position: [3, 2.5, 4],
  target: [0, 0, 0],
});
const orbit = new OrbitControls(camera, canvas, {
  target: [0, 0, 0],
  distance: 5.5,
  azimuth: 0.6,
  elevation: 0.45,
  minDistance: 0.6,
  maxDistance: 20,
});

// SCS handles convex primitives only: on a scene with concave ones the choice is refused in
// the form (and a chosen SCS falls back to auto), so the page never asks renderCSG for it.
const note = document.getElementById('note') as HTMLElement;
const errorBox = document.getElementById('error') as HTMLElement;
const algorithmSelect = controls.elements.namedItem('algorithm') as HTMLSelectElement;
const scsOption = algorithmSelect.querySelector<HTMLOptionElement>('option[value="scs"]')!;
function applyChoiceRules(): void {
  const concave = scenes[(controls.elements.namedItem('scene') as HTMLSelectElement).value]!.some(
    (s) => s.convexity > 1,
  );
  scsOption.disabled = concave;
  if (concave && algorithmSelect.value === 'scs') {
    algorithmSelect.value = 'auto';
    note.textContent = 'SCS handles convex primitives only, so this concave scene uses auto.';
  } else {
    note.textContent = concave ? 'SCS is off: this scene has concave primitives.' : '';
  }
}
controls.addEventListener('change', applyChoiceRules);
applyChoiceRules();

let lastReport: CSGReport | undefined;
let csgMs = 0;

function primitivesFor(solids: readonly Solid[], viewProjection: mat4): Primitive[] {
  return solids.map((s) => ({
    operation: s.operation,
    convexity: s.convexity,
    bounds: {
      min: [...s.mesh.bounds.min] as [number, number, number],
      max: [...s.mesh.bounds.max] as [number, number, number],
    },
    transform: new Float32Array(mat4.multiply(mat4.create(), viewProjection, s.model)),
    draw: (g: WebGL2RenderingContext) => {
      g.bindVertexArray(s.vao);
      g.drawElements(g.TRIANGLES, s.count, s.indexType, 0);
    },
  }));
}

const meter = new FrameMeter((fps, ms) => {
  const r = lastReport;
  info.textContent = !r
    ? 'starting…'
    : `${fps.toFixed(0)} fps · ${ms.toFixed(1)} ms/frame · CSG submit ${csgMs.toFixed(1)} ms · ${r.algorithm}${r.variant ? ` (${r.variant}${r.layers !== undefined ? `, ${r.layers} layers` : ''})` : ''}` +
      ` · depth complexity ${r.depthComplexity}${r.measuredDepthComplexity !== undefined ? ` k=${r.measuredDepthComplexity}` : ''} · clamp ${r.depthClamp} · ${r.draws} draws · ${r.reason}`;
});
startRenderLoop(
  canvas,
  device,
  ({ time }) => {
    orbit.update();
    if (device.lost) return;
    const form = new FormData(controls);
    const solids = scenes[String(form.get('scene'))]!;
    const options: CSGOptions = {
      algorithm: form.get('algorithm') as CSGOptions['algorithm'],
      depthComplexity: form.get('depthComplexity') as CSGOptions['depthComplexity'],
    };
    const viewProjection = mat4.multiply(
      mat4.create(),
      camera.projectionMatrix(device.width / device.height),
      camera.viewMatrix(),
    );
    const primitives = primitivesFor(solids, viewProjection);
    device.state.push({ depth: { test: true, write: true }, colorMask: [true, true, true, true] });
    gl.clearColor(0.07, 0.08, 0.1, 1);
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT | gl.STENCIL_BUFFER_BIT);
    device.state.pop();
    const start = performance.now();
    lastReport = renderCSG(device, primitives, options);
    errorBox.hidden = true;
    csgMs = performance.now() - start;
    shadeCSG(device, () => {
      shading.use();
      primitives.forEach((p, i) => {
        shading.set({ uTransform: p.transform, uModel: new Float32Array(solids[i]!.model), uColor: solids[i]!.color });
        p.draw(gl);
      });
    });
    shadeNearCaps(device, [0.55, 0.55, 0.6, 1]);
    gl.bindVertexArray(null);
    meter.tick(time);
  },
  {
    // An error is shown on the page once, not thrown every frame; another choice recovers.
    onError: (error) => {
      const message = `${(error as Error).name}: ${(error as Error).message}`;
      if (errorBox.textContent !== message) console.warn(error);
      errorBox.textContent = message;
      errorBox.hidden = false;
    },
  },
);

declare global {
  interface Window {
    /** The demo's objects, for tests and for poking at in the console. */
    effectgraphCsgDemo?: {
      device: GLDevice;
      camera: PerspectiveCamera;
      orbit: OrbitControls;
      readonly report: CSGReport | undefined;
      readonly frames: number;
    };
  }
}

window.effectgraphCsgDemo = {
  device,
  camera,
  orbit,
  get report() {
    return lastReport;
  },
  get frames() {
    return meter.frames;
  },
};
