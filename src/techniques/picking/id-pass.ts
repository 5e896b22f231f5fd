/**
 * The id pass: every shape instance drawn with its depth-first number (the order
 * of the Engine's traversal) as colour, and its linear view depth in a second
 * attachment, then read back. A verification service (it is compared
 * with the reference ray tracer) and the base of GPU picking. Faces are culled as
 * the standard renderer culls them, so the ids are what the main pass shows.
 */
import { mat4 } from 'gl-matrix';
import type { GLDevice } from '../../gl/device.js';
import { GLError } from '../../gl/errors.js';
import { RenderTarget } from '../../gl/framebuffer.js';
import { GpuProgram } from '../../gl/program.js';
import type { Camera } from '../../scene/camera.js';
import type { SceneNode } from '../../scene/node.js';
import type { Shape } from '../../scene/shape.js';
import { Engine } from '../core/engine.js';
import { DeformationCache, deformFeaturesOf } from '../resources/deformation-cache.js';
import { MeshBufferCache, VertexStreams } from '../resources/mesh-buffers.js';
import { type DeformFeatures, deformChunk, deformDefines, deformKey } from '../../shaders/chunks/deform-vertex.js';

/** What one id pass read back; arrays are per pixel, rows bottom to top (readPixels order). */
export interface IdBuffer {
  /** Width in pixels. */
  readonly width: number;
  /** Height in pixels. */
  readonly height: number;
  /** Depth-first number of the visible shape instance, −1 for background. */
  readonly ids: Int32Array;
  /** Distance of the visible point along the view axis (−z in view space); Infinity for background. */
  readonly viewDepth: Float32Array;
}

/** Options of an id pass. */
export interface IdPassOptions {
  /** Width of the id image; default the device's drawing buffer's. */
  width?: number;
  /** Height of the id image; default the device's drawing buffer's. */
  height?: number;
}

/** Raised when the context cannot run the id pass. */
export class IdPassError extends GLError {}

/** (id + 1) in 24 bits of RGB: 0 is left for the background. */
const MAX_INSTANCES = 0xfffffe;

/** The vertex stage, after the deformation chunk of the shapes it draws. */
const vertexMain = `
layout(location = 0) in vec3 position;
uniform mat4 uModel;
uniform mat4 uView;
uniform mat4 uViewProjection;
#ifdef POINTS
uniform float uPointSize;
#endif
out float vViewDepth;
void main() {
  beginDeform();
  vec4 world = uModel * vec4(deformPosition(position), 1.0);
  vViewDepth = -(uView * world).z;
  gl_Position = uViewProjection * world;
#ifdef POINTS
  gl_PointSize = uPointSize;
#endif
}
`;

const fragmentSource = `#version 300 es
precision highp float;
uniform vec3 uId;
in float vViewDepth;
layout(location = 0) out vec4 outId;
layout(location = 1) out vec4 outViewDepth;
void main() {
  outId = vec4(uId, 1.0);
  outViewDepth = vec4(vViewDepth, 0.0, 0.0, 1.0);
}
`;

interface IdItem {
  readonly shape: Shape;
  readonly worldMatrix: mat4;
  readonly doubleSided: boolean;
}

/**
 * Renders id buffers on one device, keeping its program, render target and mesh
 * buffers between calls (they follow context loss like the renderer's caches).
 */
export class IdPass {
  readonly #device: GLDevice;
  readonly #meshes: MeshBufferCache;
  readonly #deformations: DeformationCache;
  readonly #programs = new Map<string, { epoch: number; value: GpuProgram }>();
  #target: { epoch: number; value: RenderTarget } | undefined;

  constructor(device: GLDevice) {
    this.#device = device;
    this.#meshes = new MeshBufferCache(device, { frame: 0 });
    this.#deformations = new DeformationCache(device, { frame: 0 });
  }

  /**
   * Draws every shape instance below `root` as `camera` sees it and reads back ids
   * and view depth. Throws `IdPassError` when the context has no float render
   * targets or the scene has more than 16 777 214 instances.
   */
  render(root: SceneNode, camera: Camera, options: IdPassOptions = {}): IdBuffer {
    const device = this.#device;
    const width = options.width ?? device.width,
      height = options.height ?? device.height;
    if (!device.capabilities.floatRenderTargets) {
      throw new IdPassError(
        'the id pass needs float render targets (EXT_color_buffer_float), which this context lacks',
      );
    }
    const items = collect(root);
    if (items.length > MAX_INSTANCES) {
      throw new IdPassError(
        `the scene has ${items.length} shape instances; the id pass encodes at most ${MAX_INSTANCES}`,
      );
    }
    const gl = device.gl;
    const target = this.#targetOf(width, height);
    const view = camera.viewMatrix();
    const viewProjection = mat4.multiply(mat4.create(), camera.projectionMatrix(width / height), view);

    gl.bindFramebuffer(gl.FRAMEBUFFER, target.handle);
    device.state.push({
      viewport: [0, 0, width, height],
      depth: { test: true, func: 'less', write: true },
      colorMask: [true, true, true, true],
      blend: { enabled: false },
      stencil: { test: false },
      scissor: { enabled: false },
      polygonOffset: { enabled: false },
    });
    try {
      gl.clearBufferfv(gl.COLOR, 0, new Float32Array(4));
      gl.clearBufferfv(gl.COLOR, 1, new Float32Array(4));
      gl.clearBufferfi(gl.DEPTH_STENCIL, 0, 1, 0);
      items.forEach((item, id) => {
        const code = id + 1;
        const deform = deformFeaturesOf(item.shape);
        // Lines and points draw their ids as the main pass draws them: 1 px wide, points pointSize across.
        const points = item.shape.geometry.primitive === 'points';
        const program = this.#programOf(deform, points);
        program.use();
        program.set({ uView: view, uViewProjection: viewProjection });
        // pointSize is in the frame's pixels: an id image of another size scales it as it scales the frame.
        if (points) program.set({ uPointSize: (item.shape.geometry.pointSize * height) / device.height });
        const skin = this.#deformations.bind(program, item.shape, deform);
        program.set({
          uModel: item.worldMatrix,
          uId: [(code & 0xff) / 255, ((code >> 8) & 0xff) / 255, ((code >> 16) & 0xff) / 255],
        });
        // Cull as the main pass does; a mirroring transform flips which winding is front.
        const mirrored = mat4.determinant(item.worldMatrix) < 0;
        device.state.push({ cull: { enabled: !item.doubleSided, face: 'back', frontFace: mirrored ? 'cw' : 'ccw' } });
        try {
          this.#meshes.draw(item.shape.geometry, VertexStreams.all | skin);
        } finally {
          device.state.pop();
        }
      });
      return readBack(gl, width, height);
    } finally {
      device.state.pop();
      gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    }
  }

  /** Frees the program, the render target and the mesh buffers. */
  dispose(): void {
    for (const program of this.#programs.values()) program.value.dispose();
    this.#programs.clear();
    this.#target?.value.dispose();
    this.#deformations.dispose();
    this.#target = undefined;
    this.#meshes.dispose();
  }

  /** The id program of shapes deforming by `deform` (none for most), of points or of triangles and lines. */
  #programOf(deform: DeformFeatures | undefined, points: boolean): GpuProgram {
    const epoch = this.#device.epoch;
    const key = `id pass${points ? ' points' : ''}${deformKey(deform)}`;
    let program = this.#programs.get(key);
    if (program?.epoch !== epoch) {
      const defines = Object.entries({ ...deformDefines(deform), POINTS: points })
        .filter(([, value]) => value !== false)
        .map(([name, value]) => `#define ${name}${value === true ? '' : ` ${value}`}\n`)
        .join('');
      const vertex = `#version 300 es\n${defines}${deformChunk(deform).source}${vertexMain}`;
      program = { epoch, value: new GpuProgram(this.#device, vertex, fragmentSource, key) };
      this.#programs.set(key, program);
    }
    return program.value;
  }

  #targetOf(width: number, height: number): RenderTarget {
    const epoch = this.#device.epoch,
      current = this.#target;
    if (current?.epoch === epoch && current.value.width === width && current.value.height === height)
      return current.value;
    if (current?.epoch === epoch) current.value.dispose();
    const value = new RenderTarget(this.#device, {
      width,
      height,
      color: ['rgba8', 'r32f'],
      depth: { format: 'depth24-stencil8' },
      label: 'id pass',
    });
    this.#target = { epoch, value };
    return value;
  }
}

/** Renders one id buffer with a temporary {@link IdPass} and frees it again. */
export function renderIdBuffer(
  device: GLDevice,
  root: SceneNode,
  camera: Camera,
  options: IdPassOptions = {},
): IdBuffer {
  const pass = new IdPass(device);
  try {
    return pass.render(root, camera, options);
  } finally {
    pass.dispose();
  }
}

function collect(root: SceneNode): IdItem[] {
  const items: IdItem[] = [];
  new Engine().traverse(root, {
    shape(shape, engine) {
      items.push({
        shape,
        worldMatrix: mat4.clone(engine.worldMatrix),
        doubleSided: engine.material?.doubleSided ?? false,
      });
    },
  });
  return items;
}

function readBack(gl: WebGL2RenderingContext, width: number, height: number): IdBuffer {
  const pixels = width * height;
  const rgba = new Uint8Array(pixels * 4);
  const depth = new Float32Array(pixels * 4);
  gl.readBuffer(gl.COLOR_ATTACHMENT0);
  gl.readPixels(0, 0, width, height, gl.RGBA, gl.UNSIGNED_BYTE, rgba);
  // RGBA/FLOAT is the read format every float colour buffer supports.
  gl.readBuffer(gl.COLOR_ATTACHMENT1);
  gl.readPixels(0, 0, width, height, gl.RGBA, gl.FLOAT, depth);
  gl.readBuffer(gl.COLOR_ATTACHMENT0);
  const ids = new Int32Array(pixels);
  const viewDepth = new Float32Array(pixels);
  for (let p = 0; p < pixels; p++) {
    const id = (rgba[p * 4]! | (rgba[p * 4 + 1]! << 8) | (rgba[p * 4 + 2]! << 16)) - 1;
    ids[p] = id;
    viewDepth[p] = id < 0 ? Infinity : depth[p * 4]!;
  }
  return { width, height, ids, viewDepth };
}
