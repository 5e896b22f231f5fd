import { GpuResource, type ResourceOwner } from '../gl/resources.js';
import type { CSGFrame } from './csg-frame.js';
import { idBoxes, type IdBoxes } from './id-boxes.js';
import type { Rect } from './screen-bounds.js';

/**
 * Frame-lagged readbacks of the ID texture, for contexts where a synchronous
 * readPixels is a round trip that drains the whole pipeline (browsers: the GPU process
 * finishes every command issued before it answers). SCS reads the ID texture back to
 * transfer only the primitives it names, each inside the box of its texels; layered
 * Goldfeather reads each layer back to keep the next one to the pixels that have one.
 * There, a call whose input repeats an earlier call's exactly — the key holds the
 * primitives' operations, convexities, bounds, transforms and geometry keys, the
 * options, and the inherited state the offscreen passes honour (viewport, depth range
 * and clip, polygon offset, front-face winding), so only calls whose every primitive has
 * a `geometryKey` get one — copies the texture into pixel-pack buffers behind a fence,
 * and the next call on that key reads the copies without waiting once the fence has
 * signalled. Identical input gives identical ID textures, so the readbacks are exactly
 * those a synchronous readback would have made: the same image, without the stalls.
 *
 * Copies are made only for a key seen before (a moving view, whose keys never repeat,
 * makes none), at most one set per key, and they are counted by the context's resource
 * registry. A key not called again within as many calls as the longest gap between its
 * calls (its call site moved on: the view or the geometry changed) has its copies deleted,
 * as have the copies of a call that ended early.
 */

/** One readback: {@link CSGFrame.idsIn}'s answer. */
export type IdReadback = IdBoxes;

/** A pixel-pack buffer holding one copy of the ID texture, counted by the registry. */
class PixelPackCopy extends GpuResource {
  readonly handle: WebGLBuffer | null;

  constructor(
    owner: ResourceOwner,
    readonly rect: Rect,
    readonly alpha: number | undefined,
  ) {
    super(owner, 'buffer', 'csg lagged ID readback');
    this.handle = owner.gl.createBuffer();
    this.byteSize = rect[2] * rect[3] * 4;
  }

  protected release(gl: WebGL2RenderingContext): void {
    gl.deleteBuffer(this.handle);
  }
}

/** What one key has: when it was last called, its copies in flight or its readbacks once read. */
interface Site {
  /** The owner's call count at the key's last call. */
  lastCall: number;
  /** The longest run of calls between two calls of the key; undefined after its first. */
  period?: number;
  copies?: PixelPackCopy[];
  sync?: WebGLSync;
  readbacks?: IdReadback[];
}

const cacheSize = 32;
const caches = new WeakMap<ResourceOwner, { epoch: number; calls: number; sites: Map<string, Site> }>();

function release(gl: WebGL2RenderingContext, site: Site): void {
  for (const copy of site.copies ?? []) copy.dispose();
  if (site.sync) gl.deleteSync(site.sync);
  delete site.copies;
  delete site.sync;
}

/** The ID-texture readbacks of one call: those of an earlier identical call, or copies for the next. */
export interface LaggedIdReadbacks {
  /** The readbacks of an earlier call on identical input, in the order it made them; undefined until they arrive. */
  readonly earlier?: readonly IdReadback[];
  /** Where copies are wanted (the key repeats and nothing is in flight): copies the ID texture inside `rect` ({@link CSGFrame.idsIn}'s `rect` and `alpha`; binds the offscreen target). */
  readonly copy?: (rect: Rect, alpha?: number) => void;
  /** Files readbacks this call made synchronously, for the next call on identical input. */
  keep(readbacks: IdReadback[]): void;
  /** Fences the copies made and files them; call once the call's last copy is made. */
  file(): void;
  /** Deletes the copies made and not filed (a call that ended early, e.g. a draw callback threw). */
  discard(): void;
}

/**
 * The readbacks for `key` of this call: an earlier identical call's, read from its
 * copies if their fence has signalled (without waiting); copies asked for where the
 * key was called before and none are in flight. Also deletes the copies of keys whose
 * call site moved on.
 */
export function laggedIdReadbacks(frame: CSGFrame, key: string): LaggedIdReadbacks {
  const { owner, gl } = frame;
  let cache = caches.get(owner);
  if (!cache || cache.epoch !== owner.epoch) {
    // Copies of an older epoch died with their context.
    cache = { epoch: owner.epoch, calls: 0, sites: new Map() };
    caches.set(owner, cache);
  }
  const { sites } = cache;
  const call = ++cache.calls;
  for (const [other, site] of sites) {
    // In a frame that repeats, a key is called again at most `period` calls later (the longest gap: a key called
    // twice a frame alternates a short and a long one): a call there with another key means its call site moved on.
    if (other !== key && site.copies && call - site.lastCall >= (site.period ?? 0)) release(gl, site);
  }
  let site = sites.get(key);
  if (site) {
    site.period = Math.max(site.period ?? 0, call - site.lastCall);
    site.lastCall = call;
    // Most recently used last, so the oldest is evicted first.
    sites.delete(key);
  } else site = { lastCall: call };
  sites.set(key, site);
  while (sites.size > cacheSize) {
    const [oldestKey, oldest] = sites.entries().next().value as [string, Site];
    release(gl, oldest);
    sites.delete(oldestKey);
  }
  const current = site;
  if (current.copies && current.sync && gl.getSyncParameter(current.sync, gl.SYNC_STATUS) === gl.SIGNALED) {
    const bound = gl.getParameter(gl.PIXEL_PACK_BUFFER_BINDING) as WebGLBuffer | null;
    current.readbacks = current.copies.map((copy) => {
      const pixels = new Uint8Array(copy.rect[2] * copy.rect[3] * 4);
      gl.bindBuffer(gl.PIXEL_PACK_BUFFER, copy.handle);
      gl.getBufferSubData(gl.PIXEL_PACK_BUFFER, 0, pixels);
      return idBoxes(pixels, copy.rect, copy.alpha);
    });
    gl.bindBuffer(gl.PIXEL_PACK_BUFFER, bound);
    release(gl, current);
  }
  const copies: PixelPackCopy[] = [];
  const wanted = !current.readbacks && !current.copies && current.period !== undefined;
  return {
    ...(current.readbacks ? { earlier: current.readbacks } : {}),
    ...(wanted
      ? {
          copy(rect: Rect, alpha?: number) {
            const copy = new PixelPackCopy(owner, rect, alpha);
            copies.push(copy);
            if (!copy.handle) return;
            const [x, y, w, h] = rect;
            const bound = gl.getParameter(gl.PIXEL_PACK_BUFFER_BINDING) as WebGLBuffer | null;
            frame.bindOffscreen();
            gl.bindBuffer(gl.PIXEL_PACK_BUFFER, copy.handle);
            gl.bufferData(gl.PIXEL_PACK_BUFFER, w * h * 4, gl.STREAM_READ);
            gl.readPixels(x, y, w, h, gl.RGBA, gl.UNSIGNED_BYTE, 0);
            gl.bindBuffer(gl.PIXEL_PACK_BUFFER, bound);
          },
        }
      : {}),
    keep(readbacks) {
      release(gl, current);
      current.readbacks = readbacks;
    },
    file() {
      if (copies.length === 0) return;
      // A copy that raised an error (out of memory, a lost context) holds no IDs: its zeros would read as 'nothing
      // there'. The check is a round trip, but one per set of copies, so once per still view, not once per call.
      const failed = gl.getError() !== gl.NO_ERROR || copies.some((c) => !c.handle);
      const sync = failed ? null : gl.fenceSync(gl.SYNC_GPU_COMMANDS_COMPLETE, 0);
      current.copies = copies.splice(0);
      if (sync) current.sync = sync;
      else release(gl, current);
    },
    discard() {
      for (const copy of copies.splice(0)) copy.dispose();
    },
  };
}
