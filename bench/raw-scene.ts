/**
 * The raw WebGL2 peer of a benchmark scene: the practical limit of what a frame of it
 * costs. One program (the same Blinn-Phong in view space and exact sRGB encode as
 * effectgraph's standard program), one VAO per mesh, uniforms per draw, and nothing
 * else: no frame target, no stencil, no state tracking.
 *
 * For the profile (bench/profile-bench.ts) each suspect of effectgraph's frame can be
 * switched on here alone, so its cost is measured as a difference against the bare loop.
 */
import { mat3, mat4, vec3 } from 'gl-matrix';
import { srgbColorToLinear } from '../src/scene/color.js';
import type { Mesh } from '../src/index.js';
import type { FrameFigures } from './records.js';
import { type BenchScene, triangleCount } from './scenes.js';

/** Parts of effectgraph's frame the raw loop can add one at a time, to price them. */
export interface RawSuspects {
  /** Draw into an sRGB colour texture with this depth, then copy it to the canvas with a full-screen triangle. */
  readonly frameTarget?: 'depth24-stencil8' | 'depth32f-stencil8';
  /** Clear the stencil with colour and depth. */
  readonly stencilClear?: boolean;
  /** Upload a tangent stream per mesh and keep it enabled, although the program does not read it. */
  readonly tangents?: boolean;
  /** Write `gl_FragDepth` from the fragment shader (effectgraph's depth convention on contexts without clip control). */
  readonly fragmentDepth?: boolean;
  /**
   * Per draw, as effectgraph's state push/pop does: enable face culling before the draw
   * and disable it after, and unbind the VAO.
   */
  readonly perDrawState?: boolean;
  /** Declare `invariant gl_Position` in the vertex shader, as the standard program did. */
  readonly invariantPosition?: boolean;
  /**
   * The standard program's uniform-driven fragment work: the orthographic-viewer
   * branch, emissive and alpha terms, and each point light's range window and decay.
   */
  readonly uniformBranches?: boolean;
  /**
   * The standard program's own sources (bench/profile-variants.ts composes them for
   * the bench scenes' features) in place of the raw loop's; the uniforms are the same.
   */
  readonly standardProgram?: { readonly vertex: string; readonly fragment: string };
  /** Draw into a canvas without stencil (as three.js's), where the bare loop's has stencil. */
  readonly canvasWithoutStencil?: boolean;
}

/** The raw loop bound to one scene on one context. */
export interface RawFrame {
  /** Draws one frame and waits for it with a 1-pixel readback. */
  readonly frame: () => void;
  /** Draws one frame without the readback (for timing the CPU side alone). */
  readonly draw: () => void;
  figures(): FrameFigures;
  image(): Uint8Array;
  dispose(): void;
}

const vertexSource = (invariant: boolean) => `#version 300 es
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
uniform mat4 uModelView;
uniform mat3 uNormalMatrix;
uniform mat4 uProjection;
out vec3 vViewPosition;
out vec3 vViewNormal;
${invariant ? 'invariant gl_Position;' : ''}
void main() {
  vec4 view = uModelView * vec4(position, 1.0);
  vViewPosition = view.xyz;
  vViewNormal = uNormalMatrix * normal;
  gl_Position = uProjection * view;
}`;

// Into the canvas the shader encodes sRGB; into an sRGB frame target it writes linear light, which the target encodes.
const fragmentSource = (fragmentDepth: boolean, encode: boolean, branches: boolean) => `#version 300 es
precision highp float;
in vec3 vViewPosition;
in vec3 vViewNormal;
uniform vec3 uAmbient;
uniform vec3 uDiffuse;
uniform vec3 uSpecular;
uniform float uShininess;
uniform vec3 uDirectionalDirection;
uniform vec3 uDirectionalColor;
uniform vec3 uPointPosition[2];
uniform vec3 uPointColor[2];
${
  branches
    ? `uniform bool uOrthographic;
uniform vec3 uEmissive;
uniform float uAlpha;
uniform vec2 uPointFalloff[2];
float rangeWindow(float d, float range) {
  if (range <= 0.0) return 1.0;
  float r = d / range;
  float w = clamp(1.0 - r * r * r * r, 0.0, 1.0);
  return w * w;
}
float distanceFalloff(float d, vec2 falloff) {
  float decay = falloff.y;
  float power = decay == 2.0 ? d * d : decay == 0.0 ? 1.0 : pow(d, decay);
  return rangeWindow(d, falloff.x) / max(power, 1e-8);
}`
    : ''
}
out vec4 fragColor;
vec3 term(vec3 n, vec3 v, vec3 l, vec3 radiance) {
  float nl = dot(n, l);
  if (nl <= 0.0) return vec3(0.0);
  vec3 h = normalize(l + v);
  return radiance * (uDiffuse * nl + uSpecular * pow(max(dot(n, h), 0.0), uShininess));
}
void main() {
  ${fragmentDepth ? 'gl_FragDepth = gl_FragCoord.z;' : ''}
  vec3 n = normalize(vViewNormal);
  vec3 v = ${branches ? 'uOrthographic ? vec3(0.0, 0.0, 1.0) : ' : ''}normalize(-vViewPosition);
  vec3 color = ${branches ? 'uEmissive + ' : ''}uAmbient * uDiffuse + term(n, v, -uDirectionalDirection, uDirectionalColor);
  for (int i = 0; i < 2; i++) {
    vec3 d = uPointPosition[i] - vViewPosition;
    float dist = length(d);
    color += term(n, v, d / dist, ${branches ? 'uPointColor[i] * distanceFalloff(dist, uPointFalloff[i])' : 'uPointColor[i] / max(dist * dist, 1e-8)'});
  }
  vec3 c = clamp(color, 0.0, 1.0);
  fragColor = ${branches ? 'uAlpha * ' : ''}vec4(${encode ? 'mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c))' : 'c'}, 1.0);
}`;

// The full-screen copy of the frame target, encoding sRGB as effectgraph's present pass does.
const copyVertexSource = `#version 300 es
void main() {
  vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
  gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}`;
const copyFragmentSource = `#version 300 es
precision highp float;
uniform sampler2D uSource;
out vec4 fragColor;
void main() {
  vec3 c = clamp(texelFetch(uSource, ivec2(gl_FragCoord.xy), 0).rgb, 0.0, 1.0);
  fragColor = vec4(mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c)), 1.0);
}`;

function compile(gl: WebGL2RenderingContext, vertex: string, fragment: string): WebGLProgram {
  const program = gl.createProgram()!;
  for (const [type, source] of [
    [gl.VERTEX_SHADER, vertex],
    [gl.FRAGMENT_SHADER, fragment],
  ] as const) {
    const shader = gl.createShader(type)!;
    gl.shaderSource(shader, source);
    gl.compileShader(shader);
    if (!gl.getShaderParameter(shader, gl.COMPILE_STATUS))
      throw new Error(`raw loop: shader does not compile: ${gl.getShaderInfoLog(shader)}`);
    gl.attachShader(program, shader);
  }
  gl.linkProgram(program);
  if (!gl.getProgramParameter(program, gl.LINK_STATUS))
    throw new Error(`raw loop: program does not link: ${gl.getProgramInfoLog(program)}`);
  return program;
}

interface RawMesh {
  readonly vao: WebGLVertexArrayObject;
  readonly buffers: WebGLBuffer[];
  readonly count: number;
  readonly indexType: number;
}

function upload(gl: WebGL2RenderingContext, mesh: Mesh, tangents: boolean): RawMesh {
  const vao = gl.createVertexArray()!;
  gl.bindVertexArray(vao);
  const buffers: WebGLBuffer[] = [];
  const stream = (data: Float32Array, location: number, size: number) => {
    const buffer = gl.createBuffer()!;
    gl.bindBuffer(gl.ARRAY_BUFFER, buffer);
    gl.bufferData(gl.ARRAY_BUFFER, data, gl.STATIC_DRAW);
    gl.enableVertexAttribArray(location);
    gl.vertexAttribPointer(location, size, gl.FLOAT, false, 0, 0);
    buffers.push(buffer);
  };
  stream(mesh.positions, 0, 3);
  if (!mesh.normals || !mesh.indices) throw new Error(`raw loop: mesh ${mesh.name} needs normals and indices`);
  stream(mesh.normals, 1, 3);
  if (tangents) stream(mesh.tangents ?? new Float32Array(mesh.vertexCount * 4), 3, 4);
  const index = gl.createBuffer()!;
  gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, index);
  gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, mesh.indices, gl.STATIC_DRAW);
  buffers.push(index);
  gl.bindVertexArray(null);
  const indexType = mesh.indices instanceof Uint32Array ? gl.UNSIGNED_INT : gl.UNSIGNED_SHORT;
  return { vao, buffers, count: mesh.indices.length, indexType };
}

/** An sRGB colour texture with a depth (and stencil) renderbuffer, as effectgraph's frame target. */
function frameTarget(gl: WebGL2RenderingContext, width: number, height: number, depth: RawSuspects['frameTarget']) {
  const texture = gl.createTexture()!;
  gl.bindTexture(gl.TEXTURE_2D, texture);
  gl.texImage2D(gl.TEXTURE_2D, 0, gl.SRGB8_ALPHA8, width, height, 0, gl.RGBA, gl.UNSIGNED_BYTE, null);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
  const renderbuffer = gl.createRenderbuffer()!;
  gl.bindRenderbuffer(gl.RENDERBUFFER, renderbuffer);
  gl.renderbufferStorage(
    gl.RENDERBUFFER,
    depth === 'depth32f-stencil8' ? gl.DEPTH32F_STENCIL8 : gl.DEPTH24_STENCIL8,
    width,
    height,
  );
  const framebuffer = gl.createFramebuffer()!;
  gl.bindFramebuffer(gl.FRAMEBUFFER, framebuffer);
  gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, texture, 0);
  gl.framebufferRenderbuffer(gl.FRAMEBUFFER, gl.DEPTH_STENCIL_ATTACHMENT, gl.RENDERBUFFER, renderbuffer);
  if (gl.checkFramebufferStatus(gl.FRAMEBUFFER) !== gl.FRAMEBUFFER_COMPLETE)
    throw new Error(`raw loop: the ${depth} frame target is incomplete`);
  gl.bindFramebuffer(gl.FRAMEBUFFER, null);
  return { texture, renderbuffer, framebuffer };
}

/**
 * Prepares the raw loop of `spec` on `gl` (a context of `width` × `height` whose
 * state nothing else changes), with `suspects` added for the profile.
 */
export function rawFrame(
  gl: WebGL2RenderingContext,
  spec: BenchScene,
  width: number,
  height: number,
  suspects: RawSuspects = {},
): RawFrame {
  const program = suspects.standardProgram
    ? compile(gl, suspects.standardProgram.vertex, suspects.standardProgram.fragment)
    : compile(
        gl,
        vertexSource(suspects.invariantPosition ?? false),
        fragmentSource(
          suspects.fragmentDepth ?? false,
          suspects.frameTarget === undefined,
          suspects.uniformBranches ?? false,
        ),
      );
  // The standard program declares its directional light as an array of one.
  const location = (name: string) =>
    gl.getUniformLocation(program, name) ?? gl.getUniformLocation(program, `${name}[0]`);
  const branches = suspects.uniformBranches === true || suspects.standardProgram !== undefined;
  const u = {
    modelView: location('uModelView'),
    normalMatrix: location('uNormalMatrix'),
    projection: location('uProjection'),
    ambient: location('uAmbient'),
    diffuse: location('uDiffuse'),
    specular: location('uSpecular'),
    shininess: location('uShininess'),
    directionalDirection: location('uDirectionalDirection'),
    directionalColor: location('uDirectionalColor'),
    // headless-gl finds an array's uniforms only by the name of its first element.
    pointPosition: location('uPointPosition[0]'),
    pointColor: location('uPointColor[0]'),
    pointFalloff: location('uPointFalloff[0]'),
    orthographic: location('uOrthographic'),
    emissive: location('uEmissive'),
    alpha: location('uAlpha'),
  };
  const copy = suspects.frameTarget ? compile(gl, copyVertexSource, copyFragmentSource) : null;
  const target = suspects.frameTarget ? frameTarget(gl, width, height, suspects.frameTarget) : null;
  const meshes = new Map<Mesh, RawMesh>();
  for (const o of spec.objects)
    if (!meshes.has(o.mesh)) meshes.set(o.mesh, upload(gl, o.mesh, suspects.tangents ?? false));

  // Everything that does not change per frame is computed once, as a hand-written loop would.
  const { position, target: lookAt, fovY, near, far } = spec.camera;
  const view = mat4.lookAt(new Float64Array(16) as unknown as mat4, position, lookAt, [0, 1, 0]);
  const projection = new Float32Array(mat4.perspective(mat4.create(), fovY, width / height, near, far));
  const draws = spec.objects.map((o) => {
    const modelView = mat4.multiply(new Float64Array(16) as unknown as mat4, view, o.matrix as unknown as mat4);
    const normalMatrix = mat3.normalFromMat4(new Float64Array(9) as unknown as mat3, modelView);
    return {
      mesh: meshes.get(o.mesh)!,
      modelView: new Float32Array(modelView),
      normalMatrix: new Float32Array(normalMatrix),
      diffuse: new Float32Array(srgbColorToLinear(o.diffuse)),
      specular: new Float32Array(srgbColorToLinear(o.specular)),
      shininess: o.shininess,
    };
  });
  const radiance = (color: readonly [number, number, number], intensity: number) =>
    srgbColorToLinear(color).map((c) => c * intensity);
  const ambient = new Float32Array(3);
  let directionalDirection = new Float32Array(3);
  let directionalColor = new Float32Array(3);
  const pointPosition: number[] = [];
  const pointColor: number[] = [];
  for (const l of spec.lights) {
    if (l.type === 'ambient') {
      for (const [i, c] of radiance(l.color, l.intensity).entries()) ambient[i]! += c;
    } else if (l.type === 'directional') {
      const d = vec3.transformMat3(
        vec3.create(),
        vec3.normalize(vec3.create(), l.direction),
        mat3.fromMat4(mat3.create(), view),
      );
      directionalDirection = new Float32Array(d);
      directionalColor = new Float32Array(radiance(l.color, l.intensity));
    } else {
      pointPosition.push(...vec3.transformMat4(vec3.create(), l.position, view));
      pointColor.push(...radiance(l.color, l.intensity));
    }
  }
  if (pointPosition.length !== 6) throw new Error('raw loop: the bench scenes have exactly two point lights');
  const points = { position: new Float32Array(pointPosition), color: new Float32Array(pointColor) };
  const background = srgbColorToLinear(spec.background);
  const clearColor = target ? background : [...spec.background];
  const pixel = new Uint8Array(4);

  const draw = () => {
    gl.bindFramebuffer(gl.FRAMEBUFFER, target ? target.framebuffer : null);
    gl.viewport(0, 0, width, height);
    gl.enable(gl.DEPTH_TEST);
    gl.depthMask(true);
    gl.enable(gl.CULL_FACE);
    gl.clearColor(clearColor[0]!, clearColor[1]!, clearColor[2]!, 1);
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT | (suspects.stencilClear ? gl.STENCIL_BUFFER_BIT : 0));
    gl.useProgram(program);
    gl.uniformMatrix4fv(u.projection, false, projection);
    gl.uniform3fv(u.ambient, ambient);
    gl.uniform3fv(u.directionalDirection, directionalDirection);
    gl.uniform3fv(u.directionalColor, directionalColor);
    gl.uniform3fv(u.pointPosition, points.position);
    gl.uniform3fv(u.pointColor, points.color);
    if (branches) {
      // No range window, inverse-square decay, a perspective viewer, nothing emitted, opaque.
      gl.uniform2fv(u.pointFalloff, [0, 2, 0, 2]);
      gl.uniform1i(u.orthographic, 0);
      gl.uniform3fv(u.emissive, [0, 0, 0]);
      gl.uniform1f(u.alpha, 1);
    }
    for (const d of draws) {
      gl.uniformMatrix4fv(u.modelView, false, d.modelView);
      gl.uniformMatrix3fv(u.normalMatrix, false, d.normalMatrix);
      gl.uniform3fv(u.diffuse, d.diffuse);
      gl.uniform3fv(u.specular, d.specular);
      gl.uniform1f(u.shininess, d.shininess);
      if (suspects.perDrawState) gl.enable(gl.CULL_FACE);
      gl.bindVertexArray(d.mesh.vao);
      gl.drawElements(gl.TRIANGLES, d.mesh.count, d.mesh.indexType, 0);
      if (suspects.perDrawState) {
        gl.bindVertexArray(null);
        gl.disable(gl.CULL_FACE);
      }
    }
    gl.bindVertexArray(null);
    if (target && copy) {
      gl.bindFramebuffer(gl.FRAMEBUFFER, null);
      gl.disable(gl.DEPTH_TEST);
      gl.useProgram(copy);
      gl.activeTexture(gl.TEXTURE0);
      gl.bindTexture(gl.TEXTURE_2D, target.texture);
      gl.drawArrays(gl.TRIANGLES, 0, 3);
    }
  };
  return {
    draw,
    frame: () => {
      draw();
      gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel);
    },
    figures: () => ({
      passes: 1,
      drawCalls: draws.length + (target ? 1 : 0),
      programs: target ? 2 : 1,
      triangles: triangleCount(spec) + (target ? 1 : 0),
      gpuBytes: [...meshes.keys()].reduce(
        (n, m) =>
          n +
          m.positions.byteLength +
          (m.normals?.byteLength ?? 0) +
          (m.indices?.byteLength ?? 0) +
          (suspects.tangents ? m.vertexCount * 16 : 0),
        0,
      ),
      gpuObjects: meshes.size,
    }),
    image: () => {
      const pixels = new Uint8Array(width * height * 4);
      gl.bindFramebuffer(gl.FRAMEBUFFER, null);
      gl.readPixels(0, 0, width, height, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
      return pixels;
    },
    dispose: () => {
      for (const m of meshes.values()) {
        gl.deleteVertexArray(m.vao);
        for (const b of m.buffers) gl.deleteBuffer(b);
      }
      gl.deleteProgram(program);
      if (copy) gl.deleteProgram(copy);
      if (target) {
        gl.deleteFramebuffer(target.framebuffer);
        gl.deleteTexture(target.texture);
        gl.deleteRenderbuffer(target.renderbuffer);
      }
    },
  };
}
