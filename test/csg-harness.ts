/**
 * How the CSG tests render and read a product, the same on headless-gl (test/csg-check.ts)
 * and in Chromium (test/csg-browser-page.ts): into a framebuffer with a sampled depth
 * attachment, clear, renderCSG once per partial product, the EQUAL shading pass
 * writing each fragment's window depth as colour, shadeNearCaps, then two images —
 * the shaded one and a copy of the depth attachment itself (which also shows the
 * near-plane caps no shading pass reaches). Browser-safe; raw GL only, so it serves
 * an effectgraph device and a bare context alike.
 */
import {
  csgVisibilityGLSL,
  renderCSG,
  shadeCSG,
  shadeCSGPrimitives,
  shadeNearCaps,
  type CSGOptions,
  type CSGReport,
  type CSGTarget,
  type Primitive,
} from '../src/csg/index.js';

/** Shading pass of the tests: writes the fragment's window depth as 24 bits in RGB, alpha 1. */
export const depthEncodingShaders = {
  vertex: `#version 300 es
layout(location = 0) in vec4 position;
uniform mat4 uTransform;
void main() { gl_Position = uTransform * vec4(position.xyz, 1.0); }`,
  fragment: `#version 300 es
precision highp float;
out vec4 fragColor;
void main() {
  uint d = uint(gl_FragCoord.z * 16777215.0 + 0.5);
  fragColor = vec4(float((d >> 16) & 255u), float((d >> 8) & 255u), float(d & 255u), 255.0) / 255.0;
}`,
};

/** A fragment shader of the harness with renderCSG's visibility test, for shading during the transfer. */
export function withVisibility(fragment: string): string {
  return fragment
    .replace('out vec4 fragColor;', `out vec4 fragColor;\n${csgVisibilityGLSL}`)
    .replace('void main() {', 'void main() {\n  if (csgHidden()) discard;');
}

/** A primitive-ID pass: writes `uId` (index + 1 as 24 bits in RGB, alpha 1). */
export const idShaders = {
  vertex: depthEncodingShaders.vertex,
  fragment: `#version 300 es
precision highp float;
uniform vec4 uId;
out vec4 fragColor;
void main() { fragColor = uId; }`,
};

/** The ID image's value for near-plane caps (drawn by shadeNearCaps). */
export const CAP_ID_COLOUR: readonly [number, number, number, number] = [1, 1, 1, 1];

/** Copies a depth texture into colour with the same encoding (alpha 0 where depth is 1, nothing drawn). */
export const depthCopyShaders = {
  vertex: `#version 300 es
void main() { gl_Position = vec4(vec2(float((gl_VertexID & 1) << 2), float((gl_VertexID & 2) << 1)) - 1.0, 0.0, 1.0); }`,
  fragment: `#version 300 es
precision highp float;
uniform highp sampler2D uDepth;
out vec4 fragColor;
void main() {
  float z = texelFetch(uDepth, ivec2(gl_FragCoord.xy), 0).r;
  uint d = uint(z * 16777215.0 + 0.5);
  fragColor = vec4(float((d >> 16) & 255u), float((d >> 8) & 255u), float(d & 255u), z < 1.0 ? 255.0 : 0.0) / 255.0;
}`,
};

/** What one render returns: the images (RGBA, rows bottom up) and renderCSG's reports. */
export interface CSGImages {
  readonly shaded: Uint8Array;
  readonly depth: Uint8Array;
  /** Which primitive the EQUAL pass saw (index + 1 over all products in order, 24 bits in RGB; caps white). */
  readonly ids: Uint8Array;
  readonly reports: CSGReport[];
  /** renderCSG alone, until a 1-pixel readback finished it (ms). */
  readonly ms: number;
}

/** A size × size canvas's WebGL2 context as the browser CSG pages draw into (no antialiasing, depth and stencil, kept buffer). */
export function csgCanvasContext(size: number): WebGL2RenderingContext {
  const canvas = document.createElement('canvas');
  canvas.width = canvas.height = size;
  return canvas.getContext('webgl2', { antialias: false, depth: true, stencil: true, preserveDrawingBuffer: true })!;
}

/** An effectgraph device, told apart from a bare context by its state stack. */
interface DeviceLike {
  readonly gl: WebGL2RenderingContext;
  readonly state: { push(change: object): void; pop(): void };
}

/** Compiles and links a program on a bare context; throws with the info log. */
export function compileProgram(gl: WebGL2RenderingContext, vertex: string, fragment: string): WebGLProgram {
  const p = gl.createProgram()!;
  for (const [type, source] of [
    [gl.VERTEX_SHADER, vertex],
    [gl.FRAGMENT_SHADER, fragment],
  ] as const) {
    const s = gl.createShader(type)!;
    gl.shaderSource(s, source);
    gl.compileShader(s);
    if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) throw new Error(gl.getShaderInfoLog(s) ?? 'shader');
    gl.attachShader(p, s);
    gl.deleteShader(s);
  }
  gl.linkProgram(p);
  if (!gl.getProgramParameter(p, gl.LINK_STATUS)) throw new Error(gl.getProgramInfoLog(p) ?? 'link');
  return p;
}

/**
 * A size × size framebuffer with RGBA8 colour and a sampled DEPTH24_STENCIL8
 * attachment, and the two programs; `render` draws and reads one union of products.
 * With a device, renderCSG goes through the device (its state cache); otherwise
 * through the bare context, and the harness leaves a caller's back-face culling on,
 * which shadeCSG must switch off.
 */
export class CSGHarness {
  readonly gl: WebGL2RenderingContext;
  readonly framebuffer: WebGLFramebuffer;
  private readonly colour: WebGLTexture;
  private readonly depthTexture: WebGLTexture;
  private readonly shading: WebGLProgram;
  private readonly depthCopy: WebGLProgram;
  private readonly idProgram: WebGLProgram;
  private readonly uTransform: WebGLUniformLocation | null;
  private readonly uIdTransform: WebGLUniformLocation | null;
  private readonly uId: WebGLUniformLocation | null;

  constructor(
    readonly target: CSGTarget,
    readonly size: number,
  ) {
    const gl = (this.gl = 'state' in target ? (target as DeviceLike).gl : (target as WebGL2RenderingContext));
    this.shading = compileProgram(gl, depthEncodingShaders.vertex, depthEncodingShaders.fragment);
    this.depthCopy = compileProgram(gl, depthCopyShaders.vertex, depthCopyShaders.fragment);
    this.idProgram = compileProgram(gl, idShaders.vertex, idShaders.fragment);
    this.uTransform = gl.getUniformLocation(this.shading, 'uTransform');
    this.uIdTransform = gl.getUniformLocation(this.idProgram, 'uTransform');
    this.uId = gl.getUniformLocation(this.idProgram, 'uId');
    const texture = (format: number) => {
      const t = gl.createTexture()!;
      gl.bindTexture(gl.TEXTURE_2D, t);
      gl.texStorage2D(gl.TEXTURE_2D, 1, format, size, size);
      gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
      gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
      gl.bindTexture(gl.TEXTURE_2D, null);
      return t;
    };
    this.colour = texture(gl.RGBA8);
    this.depthTexture = texture(gl.DEPTH24_STENCIL8);
    this.framebuffer = gl.createFramebuffer()!;
    gl.bindFramebuffer(gl.FRAMEBUFFER, this.framebuffer);
    gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, this.colour, 0);
    gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.DEPTH_STENCIL_ATTACHMENT, gl.TEXTURE_2D, this.depthTexture, 0);
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    if (!this.device) {
      gl.enable(gl.DEPTH_TEST);
      gl.depthFunc(gl.LESS);
      gl.enable(gl.CULL_FACE);
      gl.viewport(0, 0, size, size);
    }
  }

  private get device(): DeviceLike | null {
    return 'state' in this.target ? (this.target as DeviceLike) : null;
  }

  /** Runs `fn` with `change` applied: through the device's state stack, or raw on a bare context. */
  private with(change: { depthWrite?: boolean; depthTest?: boolean }, fn: () => void): void {
    const { gl, device } = this;
    if (device) {
      device.state.push({
        colorMask: [true, true, true, true],
        stencil: { writeMask: 0xff },
        depth: {
          ...(change.depthWrite !== undefined ? { write: change.depthWrite } : {}),
          ...(change.depthTest !== undefined ? { test: change.depthTest } : {}),
        },
      });
      try {
        fn();
      } finally {
        device.state.pop();
      }
      return;
    }
    gl.colorMask(true, true, true, true);
    gl.stencilMask(0xff);
    if (change.depthWrite !== undefined) gl.depthMask(change.depthWrite);
    if (change.depthTest === false) gl.disable(gl.DEPTH_TEST);
    fn();
    if (change.depthTest === false) gl.enable(gl.DEPTH_TEST);
  }

  /** Draws the union of `products` (one renderCSG call each, the depth test composes them) and reads both images. */
  render(
    products: readonly (readonly Primitive[])[],
    options: CSGOptions,
    prepare?: () => void,
    perPrimitive = false,
  ): CSGImages {
    const { gl } = this;
    this.bindCleared();
    prepare?.();
    const pixel = new Uint8Array(4);
    const start = performance.now();
    const reports = products.map((primitives) => renderCSG(this.target, primitives, options));
    // gl.finish() does not block in Chrome: a 1-pixel readback does.
    gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel);
    const ms = performance.now() - start;
    // The same pass either way: all primitives at once, or each inside the box its transfers drew.
    const shade = (program: WebGLProgram, drawOne: (p: Primitive, i: number) => void) => {
      const all = products.flat();
      gl.useProgram(program);
      if (perPrimitive) shadeCSGPrimitives(this.target, all, (_, p) => drawOne(p, all.indexOf(p)));
      else shadeCSG(this.target, () => all.forEach(drawOne));
    };
    shade(this.shading, (p) => {
      gl.uniformMatrix4fv(this.uTransform, false, Float32Array.from(p.transform));
      p.draw(gl);
    });
    // Colour (0, 0, 0, 1) is what the depth encoding writes for depth 0, where the caps lie.
    shadeNearCaps(this.target, [0, 0, 0, 1]);
    const shaded = this.read();
    // The same EQUAL pass once more, writing which primitive each pixel shows.
    this.with({}, () => {
      gl.clearColor(0, 0, 0, 0);
      gl.clear(gl.COLOR_BUFFER_BIT);
    });
    shade(this.idProgram, (p, i) => {
      gl.uniformMatrix4fv(this.uIdTransform, false, Float32Array.from(p.transform));
      gl.uniform4f(this.uId, (((i + 1) >> 16) & 255) / 255, (((i + 1) >> 8) & 255) / 255, ((i + 1) & 255) / 255, 1);
      p.draw(gl);
    });
    shadeNearCaps(this.target, CAP_ID_COLOUR);
    const ids = this.read();
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    this.with({ depthTest: false }, () => {
      gl.useProgram(this.depthCopy);
      gl.activeTexture(gl.TEXTURE0);
      gl.bindTexture(gl.TEXTURE_2D, this.depthTexture);
      gl.drawArrays(gl.TRIANGLES, 0, 3);
      gl.bindTexture(gl.TEXTURE_2D, null);
    });
    const depth = this.read();
    gl.bindVertexArray(null);
    gl.useProgram(null);
    return { shaded, depth, ids, reports, ms };
  }

  /**
   * {@link render} with renderCSG's `shade` option: each product is shaded during its
   * visibility transfer, once with the depth encoding and once with the primitive IDs
   * (two renders), and no EQUAL pass follows; the near-plane caps as in render.
   */
  renderShadingInTransfer(
    products: readonly (readonly Primitive[])[],
    options: CSGOptions,
  ): Pick<CSGImages, 'shaded' | 'ids' | 'reports'> {
    const { gl } = this;
    const programs = (this.inTransfer ??= {
      shading: compileProgram(gl, depthEncodingShaders.vertex, withVisibility(depthEncodingShaders.fragment)),
      ids: compileProgram(gl, idShaders.vertex, withVisibility(idShaders.fragment)),
    });
    const all = products.flat();
    const pass = (
      program: WebGLProgram,
      uniforms: (p: Primitive) => void,
      caps: readonly [number, number, number, number],
    ) => {
      this.bindCleared();
      let reports: CSGReport[] = [];
      this.with({}, () => {
        reports = products.map((primitives) =>
          renderCSG(this.target, primitives, {
            ...options,
            shade: (g, p, visibility) => {
              g.useProgram(program);
              visibility.use(program);
              uniforms(p);
              p.draw(g);
            },
          }),
        );
        shadeNearCaps(this.target, caps);
      });
      return { image: this.read(), reports };
    };
    const uTransform = (program: WebGLProgram, p: Primitive) =>
      gl.uniformMatrix4fv(gl.getUniformLocation(program, 'uTransform'), false, Float32Array.from(p.transform));
    const shaded = pass(programs.shading, (p) => uTransform(programs.shading, p), [0, 0, 0, 1]);
    const ids = pass(
      programs.ids,
      (p) => {
        uTransform(programs.ids, p);
        const i = all.indexOf(p) + 1;
        gl.uniform4f(
          gl.getUniformLocation(programs.ids, 'uId'),
          ((i >> 16) & 255) / 255,
          ((i >> 8) & 255) / 255,
          (i & 255) / 255,
          1,
        );
      },
      CAP_ID_COLOUR,
    );
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    gl.useProgram(null);
    return { shaded: shaded.image, ids: ids.image, reports: shaded.reports };
  }

  private inTransfer?: { readonly shading: WebGLProgram; readonly ids: WebGLProgram };

  /** Binds the framebuffer and clears colour (transparent black), depth (1) and stencil (0). */
  private bindCleared(): void {
    const { gl } = this;
    gl.bindFramebuffer(gl.FRAMEBUFFER, this.framebuffer);
    this.with({ depthWrite: true }, () => {
      gl.clearColor(0, 0, 0, 0);
      gl.clearDepth(1);
      gl.clearStencil(0);
      gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT | gl.STENCIL_BUFFER_BIT);
    });
  }

  private read(): Uint8Array {
    const { gl, size } = this;
    const out = new Uint8Array(size * size * 4);
    gl.readPixels(0, 0, size, size, gl.RGBA, gl.UNSIGNED_BYTE, out);
    return out;
  }

  /** Frees the framebuffer, textures and programs. */
  dispose(): void {
    const { gl } = this;
    gl.deleteFramebuffer(this.framebuffer);
    gl.deleteTexture(this.colour);
    gl.deleteTexture(this.depthTexture);
    gl.deleteProgram(this.shading);
    gl.deleteProgram(this.depthCopy);
    gl.deleteProgram(this.idProgram);
    if (this.inTransfer) {
      gl.deleteProgram(this.inTransfer.shading);
      gl.deleteProgram(this.inTransfer.ids);
    }
  }
}

/** RGBA bytes as base64, for handing images from a page to Node. */
export function toBase64(bytes: Uint8Array): string {
  let binary = '';
  // Chunks keep String.fromCharCode's argument list below engine limits.
  for (let i = 0; i < bytes.length; i += 0x8000) binary += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return btoa(binary);
}
