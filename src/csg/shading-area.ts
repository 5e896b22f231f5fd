import type { ResourceOwner } from '../gl/resources.js';
import type { Primitive } from './primitive.js';
import { intersectRects, type Rect } from './screen-bounds.js';

/**
 * Where renderCSG wrote depth since the last shading pass, per context, so that
 * {@link shadingScissor} can keep the EQUAL pass to it: outside, no CSG surface lies in
 * the depth buffer, yet the pass would rasterise and depth-test every primitive's whole
 * footprint there (a third of a Basic frame's CPU time in OpenCSG's exact scenes).
 */
interface WrittenArea {
  /** The framebuffer written; renderCSG into several before one shading pass leaves the area unknown. */
  framebuffer: WebGLFramebuffer | null;
  /** Framebuffer pixels `[x0, y0, x1, y1]` (exclusive ends); undefined: nothing written yet. */
  box?: [number, number, number, number];
  /** The same per primitive: where the transfers drew it. */
  readonly byPrimitive: Map<Primitive, [number, number, number, number]>;
  /** More primitives than MAX_NOTED_PRIMITIVES noted without a shading pass: their boxes are dropped. */
  primitivesLost: boolean;
  /** Written into more than one framebuffer: the shading pass is not narrowed. */
  mixed: boolean;
  /** A shading pass has run since: the next renderCSG starts a new area. */
  shaded: boolean;
}

const areas = new WeakMap<ResourceOwner, WrittenArea>();

// An application that never shades through this module (depth only, or an EQUAL pass of
// its own) would otherwise keep every primitive it ever rendered reachable from here.
const MAX_NOTED_PRIMITIVES = 4096;

/** Called as renderCSG starts: after a shading pass, the products of a new frame (or pass) begin. */
export function beginProduct(owner: ResourceOwner, framebuffer: WebGLFramebuffer | null): void {
  const area = areas.get(owner);
  if (!area || area.shaded)
    areas.set(owner, { framebuffer, mixed: false, shaded: false, byPrimitive: new Map(), primitivesLost: false });
  else if (area.framebuffer !== framebuffer) area.mixed = true;
}

/**
 * Notes that a visibility transfer drew `primitive` inside `rect` (framebuffer pixels)
 * of `framebuffer`; without `primitive`, that it wrote depth there, drawn by no later
 * shading pass primitive by primitive.
 */
export function noteWritten(
  owner: ResourceOwner,
  framebuffer: WebGLFramebuffer | null,
  rect: Rect,
  primitive?: Primitive,
): void {
  const area = areas.get(owner);
  if (!area) return;
  if (area.framebuffer !== framebuffer) {
    area.mixed = true;
    return;
  }
  const [x, y, w, h] = rect;
  if (w === 0 || h === 0) return;
  area.box = widen(area.box, x, y, w, h);
  if (area.primitivesLost || !primitive) return;
  if (area.byPrimitive.size >= MAX_NOTED_PRIMITIVES && !area.byPrimitive.has(primitive)) {
    area.byPrimitive.clear();
    area.primitivesLost = true;
    return;
  }
  area.byPrimitive.set(primitive, widen(area.byPrimitive.get(primitive), x, y, w, h));
}

function widen(
  b: [number, number, number, number] | undefined,
  x: number,
  y: number,
  w: number,
  h: number,
): [number, number, number, number] {
  return b
    ? [Math.min(b[0], x), Math.min(b[1], y), Math.max(b[2], x + w), Math.max(b[3], y + h)]
    : [x, y, x + w, y + h];
}

/**
 * Per primitive, the box {@link shadingScissor} would give for the pixels its transfers
 * drew (a primitive no transfer drew is absent: none of its surfaces is in the depth
 * buffer), or undefined where the area is unknown or more than MAX_NOTED_PRIMITIVES
 * primitives were rendered since the last shading pass. Marks the area as shaded.
 */
export function primitiveShadingScissors(
  owner: ResourceOwner,
  framebuffer: WebGLFramebuffer | null,
  caller: { readonly enabled: boolean; readonly box: Rect },
): Map<Primitive, Rect> | undefined {
  const area = areas.get(owner);
  if (!area) return undefined;
  area.shaded = true;
  if (area.mixed || area.primitivesLost || area.framebuffer !== framebuffer) return undefined;
  const boxes = new Map<Primitive, Rect>();
  for (const [p, b] of area.byPrimitive) {
    const own: Rect = [b[0], b[1], b[2] - b[0], b[3] - b[1]];
    boxes.set(
      p,
      caller.enabled ? intersectRects([own, caller.box], Number.MAX_SAFE_INTEGER, Number.MAX_SAFE_INTEGER) : own,
    );
  }
  return boxes;
}

/**
 * The scissor box a shading pass into `framebuffer` may keep to (within the caller's
 * scissor box, if on), or undefined where it must not be narrowed: no renderCSG since
 * the context was first used, or renderCSG into other framebuffers too. Marks the area
 * as shaded; it stays valid for further shading passes until renderCSG runs again.
 */
export function shadingScissor(
  owner: ResourceOwner,
  framebuffer: WebGLFramebuffer | null,
  caller: { readonly enabled: boolean; readonly box: Rect },
): Rect | undefined {
  const area = areas.get(owner);
  if (!area) return undefined;
  area.shaded = true;
  if (area.mixed || area.framebuffer !== framebuffer) return undefined;
  const b = area.box;
  const own: Rect = b ? [b[0], b[1], b[2] - b[0], b[3] - b[1]] : [0, 0, 0, 0];
  return caller.enabled ? intersectRects([own, caller.box], Number.MAX_SAFE_INTEGER, Number.MAX_SAFE_INTEGER) : own;
}
