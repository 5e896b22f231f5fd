import type { ResourceOwner } from '../gl/resources.js';
import type { CSGFrame } from './csg-frame.js';
import type { Rect } from './screen-bounds.js';

/**
 * Frame-lagged readbacks of the ID texture, for contexts where a synchronous
 * readPixels is a round trip that drains the whole pipeline (browsers: the GPU process
 * finishes every command issued before it answers). SCS reads the ID texture back to
 * transfer only the primitives it names, each inside the box of its texels; layered
 * Goldfeather reads each layer back to keep the next one to the pixels that have one.
 * There, a call keyed like the frame-lagged occlusion queries (identical input:
 * primitives' operations, convexities, bounds and transforms, viewport, depth range,
 * options) copies the texture into pixel-pack buffers behind a fence instead, and a
 * later identical call reads the copies without waiting once the fence has signalled.
 * Identical input gives identical ID textures, so the readbacks are exactly those a
 * synchronous readback would have made: the same image, without the stalls. A call
 * that misses the cache runs as without readbacks (or reads synchronously where it
 * always did).
 */

/** One readback: {@link CSGFrame.idsIn}'s answer. */
export type IdReadback = ReturnType<CSGFrame['idsIn']>;

interface Copy {
  readonly rect: Rect;
  readonly alpha: number | undefined;
  buffer: WebGLBuffer | null;
}

interface Entry {
  /** The copies in flight, in order; null once read. */
  copies: Copy[] | null;
  sync: WebGLSync | null;
  /** The readbacks, once read. */
  readbacks?: IdReadback[];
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
  for (const copy of entry.copies ?? []) if (copy.buffer) gl.deleteBuffer(copy.buffer);
  if (entry.sync) gl.deleteSync(entry.sync);
  entry.copies = null;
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
 * The readbacks an earlier identical call filed under `key`, in the order it made them:
 * read from its copies if their fence has signalled (without waiting), 'pending' while
 * it has not, undefined if nothing is filed.
 */
export function laggedReadbacks(frame: CSGFrame, key: string): IdReadback[] | 'pending' | undefined {
  const map = entries(frame.owner);
  const entry = map.get(key);
  if (!entry) return undefined;
  // Most recently used last, so the oldest entry is evicted first.
  map.delete(key);
  map.set(key, entry);
  if (entry.readbacks) return entry.readbacks;
  const { gl } = frame;
  if (!entry.copies || !entry.sync || gl.getSyncParameter(entry.sync, gl.SYNC_STATUS) !== gl.SIGNALED) return 'pending';
  const bound = gl.getParameter(gl.PIXEL_PACK_BUFFER_BINDING) as WebGLBuffer | null;
  const readbacks = entry.copies.map((copy) => {
    const pixels = new Uint8Array(copy.rect[2] * copy.rect[3] * 4);
    gl.bindBuffer(gl.PIXEL_PACK_BUFFER, copy.buffer);
    gl.getBufferSubData(gl.PIXEL_PACK_BUFFER, 0, pixels);
    return frame.idsOf(pixels, copy.rect, copy.alpha);
  });
  gl.bindBuffer(gl.PIXEL_PACK_BUFFER, bound);
  release(gl, entry);
  entry.readbacks = readbacks;
  return readbacks;
}

/** Files readbacks made synchronously under `key`, for identical calls to come. */
export function fileReadbacks(frame: CSGFrame, key: string, readbacks: IdReadback[]): void {
  store(frame.owner, key, { copies: null, sync: null, readbacks });
}

/**
 * Copies of the ID texture for identical calls to come: `copy` copies it inside `rect`
 * into a pixel-pack buffer ({@link CSGFrame.idsIn}'s `rect` and `alpha`; binds the
 * offscreen target), `file` fences the copies made and files them under `key`.
 */
export function readbackRecorder(frame: CSGFrame): { copy(rect: Rect, alpha?: number): void; file(key: string): void } {
  const { gl } = frame;
  const copies: Copy[] = [];
  return {
    copy(rect, alpha) {
      const [x, y, w, h] = rect;
      const buffer = gl.createBuffer();
      const bound = gl.getParameter(gl.PIXEL_PACK_BUFFER_BINDING) as WebGLBuffer | null;
      frame.bindOffscreen();
      gl.bindBuffer(gl.PIXEL_PACK_BUFFER, buffer);
      gl.bufferData(gl.PIXEL_PACK_BUFFER, w * h * 4, gl.STREAM_READ);
      gl.readPixels(x, y, w, h, gl.RGBA, gl.UNSIGNED_BYTE, 0);
      gl.bindBuffer(gl.PIXEL_PACK_BUFFER, bound);
      copies.push({ rect, alpha, buffer });
    },
    file(key) {
      const sync = gl.fenceSync(gl.SYNC_GPU_COMMANDS_COMPLETE, 0);
      const entry: Entry = { copies, sync };
      if (!sync || copies.some((c) => !c.buffer)) release(gl, entry);
      else store(frame.owner, key, entry);
    },
  };
}
