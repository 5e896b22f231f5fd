import type { ResourceOwner } from '../gl/resources.js';
import type { CSGFrame } from './csg-frame.js';
import type { Rect } from './screen-bounds.js';

/**
 * Frame-lagged readbacks of the ID texture, for contexts where a synchronous
 * readPixels is a round trip that drains the whole pipeline (browsers: the GPU process
 * finishes every command issued before it answers). SCS reads the ID texture back to
 * transfer only the primitives it names, each inside the box of its texels; there, a
 * call keyed like the frame-lagged occlusion queries (identical input: primitives'
 * operations, convexities, bounds and transforms, viewport, depth range, options)
 * copies the texture into a pixel-pack buffer behind a fence instead, and a later
 * identical call reads it without waiting once the fence has signalled. Identical
 * input gives an identical ID texture, so the boxes are exactly those a synchronous
 * readback would have found: the same image, without the stall. A call that misses
 * the cache transfers without boxes (or reads synchronously where it always did).
 */

interface Entry {
  readonly rect: Rect;
  readonly alpha: number | undefined;
  /** The copy in flight; null once read. */
  buffer: WebGLBuffer | null;
  sync: WebGLSync | null;
  /** The primitive IDs and their boxes, once read. */
  ids?: Map<number, Rect>;
}

const cacheSize = 32;
const caches = new WeakMap<ResourceOwner, { epoch: number; entries: Map<string, Entry> }>();

function entries(owner: ResourceOwner): Map<string, Entry> {
  let cache = caches.get(owner);
  if (!cache || cache.epoch !== owner.epoch) {
    cache = { epoch: owner.epoch, entries: new Map() };
    caches.set(owner, cache);
  }
  return cache.entries;
}

function release(gl: WebGL2RenderingContext, entry: Entry): void {
  if (entry.buffer) gl.deleteBuffer(entry.buffer);
  if (entry.sync) gl.deleteSync(entry.sync);
  entry.buffer = null;
  entry.sync = null;
}

function store(owner: ResourceOwner, key: string, entry: Entry): void {
  const map = entries(owner);
  const old = map.get(key);
  if (old) release(owner.gl, old);
  map.delete(key);
  map.set(key, entry);
  while (map.size > cacheSize) {
    const [oldestKey, oldest] = map.entries().next().value as [string, Entry];
    release(owner.gl, oldest);
    map.delete(oldestKey);
  }
}

/**
 * The IDs (with their boxes) an earlier identical call filed under `key`: read from
 * its copy if the fence has signalled (without waiting), 'pending' while it has not,
 * undefined if nothing is filed.
 */
export function laggedIds(frame: CSGFrame, key: string): Map<number, Rect> | 'pending' | undefined {
  const map = entries(frame.owner);
  const entry = map.get(key);
  if (!entry) return undefined;
  // Most recently used last, so the oldest entry is evicted first.
  map.delete(key);
  map.set(key, entry);
  if (entry.ids) return entry.ids;
  const { gl } = frame;
  if (!entry.buffer || !entry.sync || gl.getSyncParameter(entry.sync, gl.SYNC_STATUS) !== gl.SIGNALED) return 'pending';
  const pixels = new Uint8Array(entry.rect[2] * entry.rect[3] * 4);
  const bound = gl.getParameter(gl.PIXEL_PACK_BUFFER_BINDING) as WebGLBuffer | null;
  gl.bindBuffer(gl.PIXEL_PACK_BUFFER, entry.buffer);
  gl.getBufferSubData(gl.PIXEL_PACK_BUFFER, 0, pixels);
  gl.bindBuffer(gl.PIXEL_PACK_BUFFER, bound);
  release(gl, entry);
  entry.ids = frame.idsOf(pixels, entry.rect, entry.alpha).ids;
  return entry.ids;
}

/** Files IDs read synchronously under `key`, for identical calls to come. */
export function fileIds(frame: CSGFrame, key: string, rect: Rect, ids: Map<number, Rect>): void {
  store(frame.owner, key, { rect, alpha: undefined, buffer: null, sync: null, ids });
}

/**
 * Copies the ID texture inside `rect` into a pixel-pack buffer behind a fence, filed
 * under `key` ({@link CSGFrame.idsIn}'s `rect` and `alpha`). Binds the offscreen target.
 */
export function requestIds(frame: CSGFrame, key: string, rect: Rect, alpha?: number): void {
  const { gl } = frame;
  const [x, y, w, h] = rect;
  const buffer = gl.createBuffer();
  if (!buffer) return;
  const bound = gl.getParameter(gl.PIXEL_PACK_BUFFER_BINDING) as WebGLBuffer | null;
  frame.bindOffscreen();
  gl.bindBuffer(gl.PIXEL_PACK_BUFFER, buffer);
  gl.bufferData(gl.PIXEL_PACK_BUFFER, w * h * 4, gl.STREAM_READ);
  gl.readPixels(x, y, w, h, gl.RGBA, gl.UNSIGNED_BYTE, 0);
  gl.bindBuffer(gl.PIXEL_PACK_BUFFER, bound);
  const sync = gl.fenceSync(gl.SYNC_GPU_COMMANDS_COMPLETE, 0);
  if (!sync) {
    gl.deleteBuffer(buffer);
    return;
  }
  store(frame.owner, key, { rect, alpha, buffer, sync });
}
