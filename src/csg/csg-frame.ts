import type { Capabilities } from '../gl/capabilities.js';
import { RenderTarget } from '../gl/framebuffer.js';
import type { GpuProgram } from '../gl/program.js';
import type { RenderState, RenderStateChange, RenderStateStack } from '../gl/render-state.js';
import type { ResourceOwner } from '../gl/resources.js';
import { GpuVertexArray } from '../gl/vertex-array.js';
import type { CSGPrograms } from './csg-programs.js';
import { DEPTH_CLAMP_EXT } from './gl-state-snapshot.js';
import { clockwiseOnScreen, type Primitive } from './primitive.js';
import { idBoxes, type IdBoxes } from './id-boxes.js';
import { intersectRects, type Rect, type ScreenBounds } from './screen-bounds.js';
import { noteWritten } from './shading-area.js';
import { visibilityOf, type CSGShade, type VisibilityLocations } from './visibility.js';

/**
 * How depth outside the near/far planes is handled: not at all, by EXT_depth_clamp,
 * or by the fragment-depth emulation in the library's programs.
 */
export type DepthClampMode = 'off' | 'native' | 'emulated';

/** One colour channel of the ID texture as a colour mask (RGBA visibility bits). */
export function channelMask(channel: number): readonly [boolean, boolean, boolean, boolean] {
  return [channel === 0, channel === 1, channel === 2, channel === 3];
}

/** A primitive's ID in the ID texture: index + 1 as 24 bits over R, G, B bytes (0 = nothing), so more than 255 primitives fit. */
export function primitiveId(index: number): [number, number, number, number] {
  const id = index + 1;
  return [id & 0xff, (id >> 8) & 0xff, (id >> 16) & 0xff, 0];
}

/** Potentially visible faces: front faces of intersected, back faces of subtracted primitives. */
export function potentiallyVisibleCull(p: Primitive): RenderStateChange['cull'] {
  return { enabled: true, face: p.operation === 'intersection' ? 'back' : 'front' };
}

interface Workspace {
  target: RenderTarget;
  maxTarget?: RenderTarget;
  blockTarget?: RenderTarget;
  /** The nearest layer fragments so far, of layered Goldfeather (IDs and depth). */
  nearestTarget?: RenderTarget;
  /** The ID texture read back by {@link CSGFrame.idsIn}, kept between calls. */
  readback?: Uint8Array;
}

/** One primitive of a visibility transfer: which ID-texture bits name it, and where they lie (if known). */
interface TransferItem {
  readonly primitive: Primitive;
  readonly mask: readonly number[];
  readonly match: readonly number[];
  readonly box?: Rect;
}

// 2^-20: above 24-bit quantisation, far below the gap between two faces of one primitive.
const layerDepthTolerance = 2 ** -20;

/** The front-face winding renderCSG draws with, whatever the caller's `gl.frontFace`. */
export const counterClockwiseFrontFaces: RenderStateChange = Object.freeze({
  cull: Object.freeze({ frontFace: 'ccw' as const }),
});
/** A mirrored primitive's, pushed around its draws. */
const clockwiseFrontFaces: RenderStateChange = Object.freeze({ cull: Object.freeze({ frontFace: 'cw' as const }) });

const zeroStencil = new Int32Array([0]);
const zeroColor = new Float32Array([0, 0, 0, 0]);

const workspaces = new WeakMap<ResourceOwner, Workspace>();
const quadVaos = new WeakMap<ResourceOwner, GpuVertexArray>();

/** An empty vertex array for attribute-less screen passes, one per context. */
export function screenPassVertexArray(owner: ResourceOwner): GpuVertexArray {
  let vao = quadVaos.get(owner);
  if (!vao?.alive) {
    vao = new GpuVertexArray(owner, 'csg screen pass');
    quadVaos.set(owner, vao);
  }
  return vao;
}

/**
 * Everything one renderCSG call works with: the context, its state stack, the
 * offscreen target holding the CSG depth buffer, parity stencil and ID texture, and
 * the caller's framebuffer to transfer visibility into. The offscreen target is
 * kept per context and grows to the largest viewport seen.
 */
export class CSGFrame {
  readonly gl: WebGL2RenderingContext;
  readonly target: RenderTarget;
  private readonly emptyVao: GpuVertexArray;
  private readonly workspace: Workspace;
  /** GL draw calls issued (primitive draws and screen quads). */
  draws = 0;
  /** Occlusion queries issued. */
  queries = 0;
  /**
   * renderCSG's `shade` option: the transfer's exact pass draws with it, in colour,
   * under the caller's colour mask (captured before the call changed it).
   */
  shade?: { readonly draw: CSGShade; readonly colorMask: RenderState['colorMask'] };
  /** The shading programs' visibility uniforms, looked up once in this call. */
  private readonly visibilityLocations: VisibilityLocations = new Map();
  /**
   * Where the offscreen passes draw instead of {@link target} while set: layered
   * Goldfeather draws its first layer straight into {@link nearestTarget}.
   */
  layerTarget?: RenderTarget;
  /** Primitives whose transform mirrors: drawn with clockwise front faces. */
  private readonly clockwise: ReadonlySet<Primitive>;

  constructor(
    readonly owner: ResourceOwner,
    readonly state: RenderStateStack,
    readonly capabilities: Capabilities,
    readonly programs: CSGPrograms,
    /** Programs without depth-clamp emulation: the transfer's exact pass. */
    readonly exactPrograms: CSGPrograms,
    /** The caller's framebuffer (null: the canvas). */
    readonly mainFramebuffer: WebGLFramebuffer | null,
    /** The caller's viewport: the CSG area and the ID texture's origin. */
    readonly viewport: readonly [number, number, number, number],
    readonly clamp: DepthClampMode,
    /** Per-primitive footprints, in the order of the primitives. */
    readonly bounds: ReadonlyMap<Primitive, ScreenBounds>,
    /**
     * Where the product can be visible (the intersected footprints' common area,
     * viewport-relative): all offscreen work is scissored to it, so the offscreen
     * target holds stale data of earlier calls outside it, and transfers stay inside.
     */
    readonly area: Rect,
  ) {
    this.gl = owner.gl;
    this.clockwise = new Set([...bounds.keys()].filter(clockwiseOnScreen));
    const [, , w, h] = viewport;
    let ws = workspaces.get(owner);
    if (!ws?.target.alive || ws.target.width < w || ws.target.height < h) {
      ws?.target.dispose();
      const width = Math.max(w, ws?.target.alive ? ws.target.width : 0);
      const height = Math.max(h, ws?.target.alive ? ws.target.height : 0);
      const target = new RenderTarget(owner, {
        width,
        height,
        color: ['rgba8'],
        depth: { format: 'depth24-stencil8', sampled: true },
        label: 'csg offscreen',
      });
      // The side targets stay: each is resized (its old one disposed) when next asked for.
      if (ws) ws.target = target;
      else ws = { target };
      workspaces.set(owner, ws);
    }
    this.target = ws.target;
    this.emptyVao = screenPassVertexArray(owner);
    this.workspace = ws;
  }

  /** The 1×1 target a depth-complexity maximum is reduced into. */
  get maxTarget(): RenderTarget {
    const ws = this.workspace;
    if (!ws.maxTarget?.alive)
      ws.maxTarget = new RenderTarget(this.owner, {
        width: 1,
        height: 1,
        color: ['rgba8'],
        depth: { format: 'depth24-stencil8' },
        label: 'csg depth-complexity maximum',
      });
    return ws.maxTarget;
  }

  /** A target like {@link target} holding the nearest visible layer fragments (IDs, depth), kept per context. */
  get nearestTarget(): RenderTarget {
    const ws = this.workspace;
    const { width, height } = this.target;
    if (!ws.nearestTarget?.alive || ws.nearestTarget.width !== width || ws.nearestTarget.height !== height) {
      ws.nearestTarget?.dispose();
      ws.nearestTarget = new RenderTarget(this.owner, {
        width,
        height,
        color: ['rgba8'],
        depth: { format: 'depth24-stencil8', sampled: true },
        label: 'csg nearest layer fragments',
      });
    }
    return ws.nearestTarget;
  }

  /**
   * Keeps, inside `rect` of {@link nearestTarget}, the current layer's fragments (the
   * offscreen target's IDs with their depth) where they are nearer than those kept.
   */
  keepNearest(rect: Rect): void {
    const { gl } = this;
    gl.bindFramebuffer(gl.FRAMEBUFFER, this.nearestTarget.handle);
    this.state.push(this.offscreenState(rect));
    this.state.push({
      depth: { test: true, func: 'less', write: true },
      colorMask: [true, true, true, true],
      stencil: { test: false },
      cull: { enabled: false },
    });
    const program = this.programs.accumulate;
    program.use();
    program.setTexture('uIds', this.target.colorTextures[0]!.handle);
    program.setTexture('uLayerDepth', this.target.depthTexture!.handle);
    this.drawQuadWithBoundProgram();
    this.state.pop();
    this.state.pop();
    for (const unit of [0, 1]) {
      gl.activeTexture(gl.TEXTURE0 + unit);
      gl.bindTexture(gl.TEXTURE_2D, null);
    }
  }

  /** A colour target of at least `width` × `height` for block maxima, kept per context. */
  blockTarget(width: number, height: number): RenderTarget {
    const ws = this.workspace;
    if (!ws.blockTarget?.alive || ws.blockTarget.width < width || ws.blockTarget.height < height) {
      ws.blockTarget?.dispose();
      ws.blockTarget = new RenderTarget(this.owner, {
        width,
        height,
        color: ['rgba8'],
        depth: null,
        label: 'csg depth-complexity blocks',
      });
    }
    return ws.blockTarget;
  }

  /** Draws `count` points with the bound program and the empty vertex array. */
  drawPoints(count: number): void {
    const { gl } = this;
    this.emptyVao.bind();
    gl.drawArrays(gl.POINTS, 0, count);
    gl.bindVertexArray(null);
    this.draws++;
  }

  /** Binds the offscreen target; depth clamping applies to all offscreen work. */
  bindOffscreen(): void {
    const { gl } = this;
    gl.bindFramebuffer(gl.FRAMEBUFFER, (this.layerTarget ?? this.target).handle);
    this.setNativeClamp(this.clamp === 'native');
  }

  /** Binds the caller's framebuffer for a visibility transfer (depth clamping per transfer pass). */
  bindMain(): void {
    this.gl.bindFramebuffer(this.gl.FRAMEBUFFER, this.mainFramebuffer);
  }

  private setNativeClamp(on: boolean): void {
    if (!this.capabilities.depthClamp) return;
    if (on) this.gl.enable(DEPTH_CLAMP_EXT);
    else this.gl.disable(DEPTH_CLAMP_EXT);
  }

  /** Draws `p` with the flat-colour program under the current state. */
  drawSurface(p: Primitive, color: readonly [number, number, number, number]): void {
    const { surface } = this.programs;
    surface.use();
    surface.set({ uTransform: p.transform, uColor: color, uDepthRange: this.state.current.depth.range });
    this.drawPrimitive(p);
  }

  /**
   * Draws `p` under the current state, its front faces wound as its transform puts them
   * on screen: renderCSG draws with counter-clockwise front faces, and a mirroring
   * transform turns them clockwise. `draw` (the caller's shading) draws it instead of
   * its own `draw`.
   */
  private drawPrimitive(p: Primitive, draw?: () => void): void {
    const clockwise = this.clockwise.has(p);
    if (clockwise) this.state.push(clockwiseFrontFaces);
    if (draw) draw();
    else p.draw(this.gl);
    if (clockwise) this.state.pop();
    this.draws++;
  }

  /**
   * Draws `p` like {@link drawSurface}, keeping only fragments behind the depth texture
   * `behind` (the caller's previous depth layer, in the caller's pixels).
   */
  drawSurfaceBehind(p: Primitive, color: readonly [number, number, number, number], behind: WebGLTexture): void {
    const program = this.programs.surfaceBehind;
    program.use();
    program.setTexture('uBehind', behind);
    // Four 24-bit steps: the stored layer is quantised, the fragment's depth is not; surfaces
    // nearer than that behind the layer are lost, as are faces meeting at its silhouette.
    program.set({
      uTransform: p.transform,
      uColor: color,
      uDepthRange: this.state.current.depth.range,
      uOrigin: [this.viewport[0], this.viewport[1]],
      uBehindTolerance: 2 ** -22,
    });
    this.drawPrimitive(p);
  }

  /** Draws a screen-filling triangle at NDC depth `depth` (depth test usually off). */
  drawQuad(color: readonly [number, number, number, number], depth = 0): void {
    const { quad } = this.programs;
    quad.use();
    quad.set({ uColor: color, uDepth: depth });
    this.drawQuadWithBoundProgram();
  }

  /** Draws a screen-filling triangle (vertices from gl_VertexID) with the program in use. */
  drawQuadWithBoundProgram(): void {
    const { gl } = this;
    this.emptyVao.bind();
    gl.drawArrays(gl.TRIANGLES, 0, 3);
    gl.bindVertexArray(null);
    this.draws++;
  }

  /** Clears depth and stencil of the bound target inside the current scissor box. */
  clearDepthStencil(depth: number, stencil: number): void {
    this.state.push({ depth: { write: true }, stencil: { writeMask: 0xff } });
    this.gl.clearBufferfi(this.gl.DEPTH_STENCIL, 0, depth, stencil);
    this.state.pop();
  }

  /** Clears the stencil bits of the bound target inside the current scissor box. */
  clearStencil(): void {
    this.state.push({ stencil: { writeMask: 0xff } });
    this.gl.clearBufferiv(this.gl.STENCIL, 0, zeroStencil);
    this.state.pop();
  }

  /** Clears the ID texture to "nothing visible" inside the current scissor box. */
  clearIds(): void {
    this.state.push({ colorMask: [true, true, true, true] });
    this.gl.clearBufferfv(this.gl.COLOR, 0, zeroColor);
    this.state.pop();
  }

  /**
   * The primitive IDs ({@link primitiveId}, RGB; 0, nothing, left out) the ID texture holds
   * inside `rect` (viewport-relative pixels), read back, each with the smallest rectangle
   * holding its texels, and the smallest rectangle holding all of them (undefined when
   * none does): a transfer need not draw a primitive whose ID is nowhere, nor touch
   * pixels outside its ID's box. `marked`: the same for texels whose alpha byte is set
   * (no part of the ID; callers mark pixels in it). `alpha`, when given, counts only the
   * IDs of texels whose alpha byte equals it (SCS's count of intersected back faces:
   * elsewhere the transfer keeps nothing). Binds the offscreen target.
   */
  idsIn(rect: Rect, alpha?: number): IdBoxes {
    const { gl } = this;
    const [x, y, w, h] = rect;
    const ws = this.workspace;
    if (!ws.readback || ws.readback.length < w * h * 4) ws.readback = new Uint8Array(w * h * 4);
    const pixels = ws.readback.subarray(0, w * h * 4);
    this.bindOffscreen();
    gl.readPixels(x, y, w, h, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
    return idBoxes(pixels, rect, alpha);
  }

  /** State for offscreen work inside `rect` (viewport-relative pixels). */
  offscreenState(rect: readonly [number, number, number, number]): RenderStateChange {
    const [, , w, h] = this.viewport;
    return {
      viewport: [0, 0, w, h],
      scissor: { enabled: true, box: rect },
      blend: { enabled: false },
    };
  }

  /**
   * Visibility transfer: draws the potentially visible faces of each listed
   * primitive into the caller's framebuffer with a less-than depth test, keeping
   * only fragments whose ID-texture texel matches, so the existing depth is honoured
   * and the written depth is exactly what the caller's own rasterisation gives.
   * A primitive cut by the near/far plane is drawn twice: first unclamped (so its
   * depth inside the frustum is bit-identical to the caller's clipped rasterisation
   * and EQUAL shading matches), then clamped — emulated, or by EXT_depth_clamp —
   * for the clipped-away rest only (the near-plane caps). `cull` picks the faces
   * drawn: by default the potentially visible ones; inner layers pass others. `within`
   * (viewport-relative) narrows the product's area to where the ID texture was written.
   * `source` holds the IDs and the layer depth (default the offscreen target). An item's
   * `box` (viewport-relative), where known from a readback, narrows its draw to the
   * texels naming it: the transfer is the costliest pass of a small product (a texture
   * fetch per fragment over each primitive's whole footprint).
   */
  transfer(
    items: readonly TransferItem[],
    matchLayerDepth = false,
    cull: (p: Primitive) => RenderStateChange['cull'] = potentiallyVisibleCull,
    within: Rect = this.area,
    source: RenderTarget = this.target,
  ): void {
    if (items.length === 0) return;
    const { gl } = this;
    this.bindMain();
    // Inside the product's area only: outside it the ID texture still holds an earlier call's IDs. Within the caller's scissor box, if any.
    const [vx, vy] = this.viewport;
    const [ax, ay, aw, ah] = intersectRects([this.area, within], Number.MAX_SAFE_INTEGER, Number.MAX_SAFE_INTEGER);
    const area: Rect = [ax + vx, ay + vy, aw, ah];
    const caller = this.state.current.scissor;
    const box = caller.enabled
      ? intersectRects([area, caller.box], Number.MAX_SAFE_INTEGER, Number.MAX_SAFE_INTEGER)
      : area;
    this.state.push({
      depth: { test: true, func: 'less', write: true },
      colorMask: [false, false, false, false],
      stencil: { test: false },
      blend: { enabled: false },
      scissor: { enabled: true, box },
    });
    const cut = items.filter((i) => {
      const b = this.bounds.get(i.primitive)!;
      return b.crossesNear || b.crossesFar;
    });
    // Without the layer-depth test the transfer samples the ID texture only (SCS, per-primitive Goldfeather).
    const inside = (programs: CSGPrograms) => (matchLayerDepth ? programs.transferLayer : programs.transfer);
    const outside = matchLayerDepth ? this.exactPrograms.transferOutsideLayer : this.exactPrograms.transferOutside;
    const passes: { program: GpuProgram; items: typeof items; clampedOnly: boolean; nativeClamp: boolean }[] = [
      { program: inside(this.exactPrograms), items, clampedOnly: false, nativeClamp: false },
    ];
    if (cut.length > 0 && this.clamp === 'emulated')
      passes.push({ program: inside(this.programs), items: cut, clampedOnly: true, nativeClamp: false });
    if (cut.length > 0 && this.clamp === 'native')
      passes.push({ program: outside, items: cut, clampedOnly: true, nativeClamp: true });
    for (const [index, pass] of passes.entries()) {
      const { program } = pass;
      this.setNativeClamp(pass.nativeClamp);
      // The exact pass is the caller's shading where renderCSG was given `shade`; the caps passes stay depth-only.
      if (index === 0 && this.shade) {
        this.shadingTransfer(this.shade, pass.items, matchLayerDepth, cull, box, source);
        continue;
      }
      program.use();
      program.setTexture('uIds', source.colorTextures[0]!.handle);
      program.setTexture('uLayerDepth', source.depthTexture!.handle);
      program.set({
        uOrigin: [this.viewport[0], this.viewport[1]],
        uDepthRange: this.state.current.depth.range,
        uDepthTolerance: layerDepthTolerance,
        uClampedOnly: pass.clampedOnly,
      });
      for (const { primitive, mask, match, box: own } of pass.items) {
        const drawn = this.transferBox(box, own);
        if (!drawn) continue;
        noteWritten(this.owner, this.mainFramebuffer, drawn, primitive);
        this.state.push({ cull: cull(primitive), scissor: { enabled: true, box: drawn } });
        program.set({ uTransform: primitive.transform, uMask: mask, uMatch: match });
        this.drawPrimitive(primitive);
        this.state.pop();
      }
    }
    this.state.pop();
    for (const unit of [0, 1]) {
      gl.activeTexture(gl.TEXTURE0 + unit);
      gl.bindTexture(gl.TEXTURE_2D, null);
    }
  }

  /** The transfer's exact pass drawn by the caller's `shade`: the same draws and boxes, in colour. */
  private shadingTransfer(
    shade: NonNullable<CSGFrame['shade']>,
    items: readonly TransferItem[],
    matchLayerDepth: boolean,
    cull: (p: Primitive) => RenderStateChange['cull'],
    box: Rect,
    source: RenderTarget,
  ): void {
    const { gl } = this;
    const [vx, vy] = this.viewport;
    this.state.push({ colorMask: shade.colorMask });
    const common = {
      ids: source.colorTextures[0]!.handle,
      layerDepth: source.depthTexture!.handle,
      origin: [vx, vy] as const,
      testLayer: matchLayerDepth,
      depthRange: this.state.current.depth.range,
      depthTolerance: layerDepthTolerance,
    };
    // A throwing `shade` leaves these pushes to renderCSG, which unwinds the stack.
    for (const { primitive, mask, match, box: own } of items) {
      const drawn = this.transferBox(box, own);
      if (!drawn) continue;
      // Only the area, for shadeNearCaps: no shading pass follows that would close it and drop the primitives.
      noteWritten(this.owner, this.mainFramebuffer, drawn);
      this.state.push({ cull: cull(primitive), scissor: { enabled: true, box: drawn } });
      this.drawPrimitive(primitive, () =>
        shade.draw(gl, primitive, visibilityOf(gl, { ...common, mask, match }, this.visibilityLocations)),
      );
      this.state.pop();
    }
    this.state.pop();
  }

  /** The scissor box of one transfer draw: the pass's, narrowed to the item's own (viewport-relative) box; null if empty. */
  private transferBox(box: Rect, own: Rect | undefined): Rect | null {
    const [vx, vy] = this.viewport;
    const drawn = own
      ? intersectRects(
          [[own[0] + vx, own[1] + vy, own[2], own[3]], box],
          Number.MAX_SAFE_INTEGER,
          Number.MAX_SAFE_INTEGER,
        )
      : box;
    return drawn[2] === 0 || drawn[3] === 0 ? null : drawn;
  }
}
