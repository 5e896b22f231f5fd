/**
 * Browser side of the Chromium reference comparison (test/csg-browser.test.ts
 * bundles it): builds a test scene with the same fixtures, so the GPU draws the very
 * triangles and transforms the Node-side ray caster sees, renders it with renderCSG
 * on a bare WebGL2 context and hands back two images: the EQUAL shading pass writing
 * depth as colour (plus shadeNearCaps) and a copy of the depth attachment itself,
 * which also shows the near-plane caps no shading pass reaches.
 */
import { renderCSG, shadeCSG, shadeNearCaps, type CSGOptions, type CSGReport } from '../src/csg/index.js';
import { basicScene, camera, depthEncodingShaders, gpuPrimitives, widgetScene, type ScenePrimitive } from './csg-fixtures.js';

/** A scene of the comparison, by name, with its camera arguments (as {@link camera} takes them). */
export interface BrowserCase {
  scene: 'basic' | 'widget';
  eye: [number, number, number];
  near: number;
  far: number;
  options: CSGOptions;
}

/** What the page returns: both images (RGBA, rows bottom up, base64) and the report. */
export interface BrowserResult { shaded: string; depth: string; report: CSGReport; error: number }

declare global {
  interface Window { csgReference: { size: number; render(c: BrowserCase): BrowserResult } }
}

const scenes: Record<BrowserCase['scene'], () => ScenePrimitive[]> = { basic: basicScene, widget: widgetScene };
const size = 160;
const canvas = document.createElement('canvas');
canvas.width = canvas.height = size;
const gl = canvas.getContext('webgl2', { antialias: false, depth: true, stencil: true })!;

function program(vertex: string, fragment: string): WebGLProgram {
  const p = gl.createProgram()!;
  for (const [type, source] of [[gl.VERTEX_SHADER, vertex], [gl.FRAGMENT_SHADER, fragment]] as const) {
    const s = gl.createShader(type)!;
    gl.shaderSource(s, source);
    gl.compileShader(s);
    if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) throw new Error(gl.getShaderInfoLog(s) ?? 'shader');
    gl.attachShader(p, s);
  }
  gl.linkProgram(p);
  if (!gl.getProgramParameter(p, gl.LINK_STATUS)) throw new Error(gl.getProgramInfoLog(p) ?? 'link');
  return p;
}

const shading = program(depthEncodingShaders.vertex, depthEncodingShaders.fragment);
const depthCopy = program(`#version 300 es
void main() { gl_Position = vec4(vec2(float((gl_VertexID & 1) << 2), float((gl_VertexID & 2) << 1)) - 1.0, 0.0, 1.0); }`, `#version 300 es
precision highp float;
uniform highp sampler2D uDepth;
out vec4 fragColor;
void main() {
  float z = texelFetch(uDepth, ivec2(gl_FragCoord.xy), 0).r;
  uint d = uint(z * 16777215.0 + 0.5);
  fragColor = vec4(float((d >> 16) & 255u), float((d >> 8) & 255u), float(d & 255u), z < 1.0 ? 255.0 : 0.0) / 255.0;
}`);

// The product goes into a framebuffer with a sampled depth attachment, so that the depth itself can be read back.
const colour = gl.createTexture();
gl.bindTexture(gl.TEXTURE_2D, colour);
gl.texStorage2D(gl.TEXTURE_2D, 1, gl.RGBA8, size, size);
const depth = gl.createTexture();
gl.bindTexture(gl.TEXTURE_2D, depth);
gl.texStorage2D(gl.TEXTURE_2D, 1, gl.DEPTH24_STENCIL8, size, size);
gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
gl.bindTexture(gl.TEXTURE_2D, null);
const framebuffer = gl.createFramebuffer();
gl.bindFramebuffer(gl.FRAMEBUFFER, framebuffer);
gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, colour, 0);
gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.DEPTH_STENCIL_ATTACHMENT, gl.TEXTURE_2D, depth, 0);
gl.bindFramebuffer(gl.FRAMEBUFFER, null);
gl.enable(gl.DEPTH_TEST);
gl.depthFunc(gl.LESS);
// A caller's usual back-face culling: shadeCSG must switch it off, or the back faces lining subtracted holes are lost.
gl.enable(gl.CULL_FACE);
gl.viewport(0, 0, size, size);

function readBase64(): string {
  const pixels = new Uint8Array(size * size * 4);
  gl.readPixels(0, 0, size, size, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
  let binary = '';
  for (let i = 0; i < pixels.length; i += 0x8000) binary += String.fromCharCode(...pixels.subarray(i, i + 0x8000));
  return btoa(binary);
}

window.csgReference = {
  size,
  render(c) {
    const primitives = gpuPrimitives({ gl }, scenes[c.scene](), camera(c.eye, 1, c.near, c.far));
    gl.bindFramebuffer(gl.FRAMEBUFFER, framebuffer);
    gl.clearColor(0, 0, 0, 0);
    gl.clearDepth(1);
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT | gl.STENCIL_BUFFER_BIT);
    const report = renderCSG(gl, primitives, c.options);
    const uTransform = gl.getUniformLocation(shading, 'uTransform');
    shadeCSG(gl, () => {
      gl.useProgram(shading);
      for (const p of primitives) { gl.uniformMatrix4fv(uTransform, false, Float32Array.from(p.transform)); p.draw(gl); }
    });
    // Colour (0, 0, 0, 1) is what the depth encoding writes for depth 0, where the caps lie.
    shadeNearCaps(gl, [0, 0, 0, 1]);
    const shaded = readBase64();
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    gl.disable(gl.DEPTH_TEST);
    gl.useProgram(depthCopy);
    gl.bindTexture(gl.TEXTURE_2D, depth);
    gl.drawArrays(gl.TRIANGLES, 0, 3);
    gl.bindTexture(gl.TEXTURE_2D, null);
    gl.enable(gl.DEPTH_TEST);
    return { shaded, depth: readBase64(), report, error: gl.getError() };
  },
};
