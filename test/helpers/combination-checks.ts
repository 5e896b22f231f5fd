/**
 * References for the combination matrix: one check per effect family, each comparing an
 * effect's contribution inside another effect, per pixel, in one view, and returning
 * how many pixels it compared, how many are off and how many may be.
 *
 * - shadows: the darkening a light's shadow roles cause against the ray-traced shadow
 *   mask of that light (camera view, and a planar mirror's virtual scene);
 * - highlighting: the pixels a highlight changes beside the other effect against the
 *   pixels it changes on the shape alone (TextureEdges on the CSG solid: against the
 *   strokes computed from the ray-traced solid, test/helpers/solid-strokes.ts);
 * - transparency: the glass against the blend of the same scene with the subject opaque
 *   and fully clear;
 * - surface shading: the shape against the same shape shaded alone, where the other
 *   effect does not itself change the shape;
 * - mirrors: what a mirror shows against its virtual scene — for a planar mirror the
 *   reflected camera's view of the scene with mirrors as plain surfaces, flipped; for an
 *   environment mirror a lookup along the reflected ray into six views from its centre;
 * - CSG: the solid's id colours against the ray-traced CSG of the ball minus the box;
 * - global effects: the image against the global effect computed from plain renders of
 *   its sub-frames (lens samples, pixel offsets, the two eyes) or from the image (filters).
 */
import type { GLDevice } from '../../src/gl/device.js';
import { PerspectiveCamera, type Camera } from '../../src/scene/camera.js';
import { DepthOfField, MotionBlur, Stereo, Supersampling } from '../../src/scene/accumulation-effects.js';
import { GreyscaleFilter, type GlobalEffect } from '../../src/scene/global-effects.js';
import { OffsetCamera } from '../../src/techniques/global/offset-camera.js';
import { subFramesOf } from '../../src/techniques/global/sub-frames.js';
import type { Renderer } from '../../src/renderer.js';
import { ReferenceRayTracer } from '../reference/ray-tracer.js';
import { csgRayEntry, type CsgExpression } from '../reference/csg-visibility.js';
import { CameraRays } from '../reference/camera-rays.js';
import { solidStrokes } from './solid-strokes.js';
import { decodePaletteIds } from './id-palette.js';
import { mirroredLeftToRight } from './reflection-reference.js';
import { type Effect, matrixCamera, sceneOf, type Variant, type Vec3 } from './combination-scene.js';

/** One comparison of a cell. */
export interface Check {
  /** What was compared, in which view. */
  readonly what: string;
  /** Pixels compared. */
  readonly checked: number;
  /** Pixels off the reference. */
  readonly off: number;
  /** Pixels that may be off. */
  readonly tolerance: number;
  /** The check compares too few pixels to prove anything. */
  readonly vacuous?: boolean;
}

/** A view of a cell: a camera and the pixels of the frame it stands for. */
interface View {
  readonly name: string;
  readonly camera: Camera;
}

/** Everything a pixel sees, from the ray tracer. */
interface Seen {
  /** Shape name per pixel, '' for background. */
  readonly names: readonly string[];
  readonly points: readonly (Vec3 | null)[];
  readonly normals: readonly (Vec3 | null)[];
  readonly directions: readonly Vec3[];
}

const SHAPE_TOLERANCE = 8;
const dot = (a: Vec3, b: Vec3) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const decode = (v: number) => {
  const c = v / 255;
  return c <= 0.04045 ? c / 12.92 : ((c + 0.055) / 1.055) ** 2.4;
};
const encode = (v: number) =>
  Math.round(255 * Math.min(1, Math.max(0, v <= 0.0031308 ? v * 12.92 : 1.055 * v ** (1 / 2.4) - 0.055)));
const linear = (pixels: Uint8Array) => Float64Array.from(pixels, (v, k) => (k % 4 === 3 ? v / 255 : decode(v)));
const encoded = (image: Float64Array) => Uint8Array.from(image, (v, k) => (k % 4 === 3 ? 255 : encode(v)));

/** The cells' renders and ray-traced views, shared between cells. */
export class CombinationReferences {
  readonly #renders = new Map<string, Uint8Array>();
  readonly #seen = new Map<string, Seen>();

  constructor(
    readonly device: GLDevice,
    readonly renderer: Renderer,
    readonly size: number,
  ) {}

  /** Frames rendered so far (each cached frame once). */
  get renders(): number {
    return this.#renders.size;
  }

  /** Views ray-traced so far. */
  get traces(): number {
    return this.#seen.size;
  }

  /** The frame of `chosen` under `variant` from `view` (cached). */
  render(chosen: readonly Effect[], variant: Variant, view: View, csgIds = false): Uint8Array {
    const key = `${chosen.map((e) => e.name).join('+')}|${JSON.stringify(variant)}|${view.name}|${csgIds}`;
    let pixels = this.#renders.get(key);
    if (!pixels) {
      this.renderer.render(sceneOf(chosen, variant, csgIds), view.camera);
      pixels = this.device.readPixels();
      this.#renders.set(key, pixels);
    }
    return pixels;
  }

  /** What each pixel of `view` sees in the scene of `chosen` (CSG evaluated as the ball minus the box). */
  seen(chosen: readonly Effect[], variant: Variant, view: View): Seen {
    const key = `${chosen.map((e) => e.name).join('+')}|${JSON.stringify(variant)}|${view.name}`;
    let seen = this.#seen.get(key);
    if (seen) return seen;
    const tracer = new ReferenceRayTracer(sceneOf(chosen, variant));
    const image = tracer.render(view.camera, this.size, this.size);
    const solid = solidOf(tracer);
    const names: string[] = [],
      points: (Vec3 | null)[] = [],
      normals: (Vec3 | null)[] = [],
      directions: Vec3[] = [];
    for (let j = 0; j < this.size; j++)
      for (let i = 0; i < this.size; i++) {
        const ray = image.rays.pixel(i, j);
        directions.push(ray.direction);
        let hit = solid
          ? tracer.traceFirst(ray.origin, ray.direction, { accept: (k) => !solid.members.has(k) })
          : image.hits[j * this.size + i]!;
        if (solid) {
          const entry = csgRayEntry(tracer, solid.tree, ray.origin, ray.direction);
          const distance = hit ? Math.hypot(...hit.point.map((v, k) => v - ray.origin[k]!)) : Infinity;
          if (entry && entry.distance < distance) hit = tracer.surface(entry, ray.origin, ray.direction);
        }
        names.push(hit ? tracer.triangles.instances[hit.instance]!.shape.name : '');
        points.push(hit ? hit.point : null);
        normals.push(hit ? hit.normal : null);
      }
    // Shadow rays need the tracer; keep what they need with the view.
    seen = { names, points, normals, directions };
    this.#seen.set(key, seen);
    this.#tracers.set(key, { tracer, solid });
    return seen;
  }

  readonly #tracers = new Map<string, { tracer: ReferenceRayTracer; solid: Solid | null }>();

  /** Whether the segment from `point` towards `direction` meets a shape named in `casters` (the CSG solid as one). */
  blocked(chosen: readonly Effect[], variant: Variant, view: View, point: Vec3, towards: Vec3, casters: Set<string>) {
    const key = `${chosen.map((e) => e.name).join('+')}|${JSON.stringify(variant)}|${view.name}`;
    const { tracer, solid } = this.#tracers.get(key)!;
    const name = (k: number) => tracer.triangles.instances[k]!.shape.name;
    const origin: Vec3 = [point[0] + towards[0] * 1e-4, point[1] + towards[1] * 1e-4, point[2] + towards[2] * 1e-4];
    if (
      tracer.traceFirst(origin, towards, {
        sides: 'both',
        accept: (k) => casters.has(name(k)) && !solid?.members.has(k),
      })
    )
      return true;
    return (
      solid !== null &&
      [...solid.members].some((k) => casters.has(name(k))) &&
      !!csgRayEntry(tracer, solid.tree, origin, towards)
    );
  }

  /** Frees the tracers. */
  dispose(): void {
    for (const { tracer } of this.#tracers.values()) tracer.dispose();
  }
}

interface Solid {
  readonly tree: CsgExpression;
  readonly members: Set<number>;
}

function solidOf(tracer: ReferenceRayTracer): Solid | null {
  const ball = tracer.triangles.instances.find((i) => i.shape.name === 'subject');
  const carved = tracer.triangles.instances.find((i) => i.shape.name === 'carved');
  if (!ball || !carved) return null;
  return {
    tree: { operation: 'subtraction', operands: [{ instance: ball.id }, { instance: carved.id }] },
    members: new Set([ball.id, carved.id]),
  };
}

/** The camera view. */
export const cameraView: View = { name: 'camera', camera: matrixCamera };

const reflect = (p: Vec3, point: Vec3, n: Vec3): Vec3 => {
  const d = 2 * ((p[0] - point[0]) * n[0] + (p[1] - point[1]) * n[1] + (p[2] - point[2]) * n[2]);
  return [p[0] - d * n[0], p[1] - d * n[1], p[2] - d * n[2]];
};

/** The camera reflected about a planar mirror's plane (vertical planes: up stays up). */
export function reflectedView(mirror: Effect): View {
  const m = mirror.mirror!;
  if (m.kind !== 'planar') throw new Error(`${mirror.name} is not planar`);
  const c = matrixCamera;
  return {
    name: `${mirror.name} reflected`,
    camera: new PerspectiveCamera({
      fovY: c.fovY,
      near: c.near,
      far: c.far,
      position: reflect([...c.position] as Vec3, m.point, m.normal),
      target: reflect([...c.target] as Vec3, m.point, m.normal),
    }),
  };
}

export const faceAxes: readonly { forward: Vec3; up: Vec3 }[] = [
  { forward: [1, 0, 0], up: [0, 1, 0] },
  { forward: [-1, 0, 0], up: [0, 1, 0] },
  { forward: [0, 1, 0], up: [0, 0, 1] },
  { forward: [0, -1, 0], up: [0, 0, 1] },
  { forward: [0, 0, 1], up: [0, 1, 0] },
  { forward: [0, 0, -1], up: [0, 1, 0] },
];

/** A view from the camera's side close to an environment mirror, which fills most of it. */
function closeUpView(mirror: Effect): View {
  const m = mirror.mirror!;
  if (m.kind !== 'environment') throw new Error(`${mirror.name} is not an environment mirror`);
  const c = m.centre,
    eye = [...matrixCamera.position] as Vec3;
  const d = Math.hypot(eye[0] - c[0], eye[1] - c[1], eye[2] - c[2]);
  return {
    name: `${mirror.name} close-up`,
    camera: new PerspectiveCamera({
      fovY: 0.6,
      near: 0.1,
      far: 60,
      position: [0, 1, 2].map((k) => c[k]! + (2 * (eye[k]! - c[k]!)) / d) as Vec3,
      target: c,
    }),
  };
}

/** The six 90° views from an environment mirror's centre. */
function faceViews(mirror: Effect): View[] {
  const m = mirror.mirror!;
  if (m.kind !== 'environment') throw new Error(`${mirror.name} is not an environment mirror`);
  const c = m.centre;
  return faceAxes.map((f, k) => ({
    name: `${mirror.name} face ${k}`,
    camera: new PerspectiveCamera({
      fovY: Math.PI / 2,
      near: 0.05,
      far: 60,
      position: c,
      target: [c[0] + f.forward[0], c[1] + f.forward[1], c[2] + f.forward[2]],
      up: f.up,
    }),
  }));
}

/** Pixels (1/0) whose seen shape is one of `names`, with an outline band of `band` px left out. */
function regionOf(seen: Seen, names: readonly string[], size: number, band = 1): Uint8Array {
  const wanted = new Set(names);
  const region = new Uint8Array(size * size);
  for (let j = 0; j < size; j++)
    for (let i = 0; i < size; i++) {
      let all = true;
      for (let dj = -band; dj <= band && all; dj++)
        for (let di = -band; di <= band && all; di++) {
          const x = i + di,
            y = j + dj;
          all = x >= 0 && y >= 0 && x < size && y < size && wanted.has(seen.names[y * size + x]!);
        }
      region[j * size + i] = all ? 1 : 0;
    }
  return region;
}

function dilate(mask: Uint8Array, size: number, radius: number): Uint8Array {
  const out = new Uint8Array(mask.length);
  for (let j = 0; j < size; j++)
    for (let i = 0; i < size; i++) {
      if (!mask[j * size + i]) continue;
      for (let dj = -radius; dj <= radius; dj++)
        for (let di = -radius; di <= radius; di++) {
          const x = i + di,
            y = j + dj;
          if (x >= 0 && y >= 0 && x < size && y < size) out[y * size + x] = 1;
        }
    }
  return out;
}

/** 1 where some colour channel of `a` and `b` differs by more than `tolerance`. */
function changed(a: Uint8Array, b: Uint8Array, tolerance: number): Uint8Array {
  return Uint8Array.from({ length: a.length / 4 }, (_, p) => {
    let d = 0;
    for (let c = 0; c < 3; c++) d = Math.max(d, Math.abs(a[4 * p + c]! - b[4 * p + c]!));
    return d > tolerance ? 1 : 0;
  });
}

/** 1 where the mask has a different value within `radius` px. */
function edgeBand(mask: Uint8Array, size: number, radius: number): Uint8Array {
  const band = new Uint8Array(mask.length);
  for (let j = 0; j < size; j++)
    for (let i = 0; i < size; i++) {
      const v = mask[j * size + i];
      let edge = false;
      for (let dj = -radius; dj <= radius && !edge; dj++)
        for (let di = -radius; di <= radius && !edge; di++) {
          const x = i + di,
            y = j + dj;
          edge = x >= 0 && y >= 0 && x < size && y < size && mask[y * size + x] !== v;
        }
      band[j * size + i] = edge ? 1 : 0;
    }
  return band;
}

const fraction = (checked: number, share: number) => Math.max(4, Math.ceil(checked * share));

/** Pixels of `region` where `a` and `b` differ by more than `tolerance` per channel. */
function compareIn(a: Uint8Array, b: Uint8Array, region: Uint8Array, tolerance = SHAPE_TOLERANCE) {
  const off = changed(a, b, tolerance);
  let checked = 0,
    n = 0;
  for (let p = 0; p < region.length; p++)
    if (region[p]) {
      checked++;
      n += off[p]!;
    }
  return { checked, off: n };
}

/** The cell's checks: what a pair must show, computed against the references. */
export class CombinationChecks {
  constructor(readonly refs: CombinationReferences) {}

  get size(): number {
    return this.refs.size;
  }

  /** Pixels of the camera view that show a mirror of `pair` (each mirror is its own view). */
  #mirrorPixels(pair: readonly Effect[], seen: Seen): Uint8Array {
    const mirrors = pair.filter((e) => e.mirror).map((e) => e.mirror!.shape);
    return dilate(regionOf(seen, mirrors, this.size, 0), this.size, 1);
  }

  /** Pixels where `other`'s own shapes (lids, mirror surfaces) are seen, widened by 2 px: they occlude legitimately. */
  #shapesOf(other: Effect | undefined, seen: Seen): Uint8Array {
    return dilate(regionOf(seen, other?.shapes ?? [], this.size, 0), this.size, 2);
  }

  /** Pixels the other effect changes alone, widened by 1 px: where it legitimately covers this one's contribution. */
  #changesOf(other: Effect, view: View): Uint8Array {
    const r = this.refs;
    return dilate(changed(r.render([other], {}, view), r.render([], {}, view), 3), this.size, 1);
  }

  /** Pixels (1/0) of the subject from which the ray tracer finds a shadow effect's light blocked. */
  #blockedOnSubject(shadow: Effect, pair: readonly Effect[]): Uint8Array {
    const r = this.refs;
    const seen = r.seen(pair, {}, cameraView);
    const towards = towardsLight(shadow);
    const casters = new Set([`${shadow.name} lid`, 'subject', 'carved']);
    return Uint8Array.from(seen.names, (name, p) =>
      name === 'subject' && r.blocked(pair, {}, cameraView, seen.points[p]!, towards, casters) ? 1 : 0,
    );
  }

  /** The shadow of `effect`'s light in `view` against the ray-traced mask. */
  shadow(effect: Effect, pair: readonly Effect[], view: View, variant: Variant, inside: Uint8Array | null): Check {
    const r = this.refs,
      size = this.size;
    const seen = r.seen(pair, variant, view);
    const lit = r.render(pair, variant, view);
    const unshadowed = r.render(pair, { ...variant, unshadowed: effect.name }, view);
    const npr = pair.some((e) => e.category === 'NPR surface');
    const glass = pair.some((e) => e.family === 'transparency');
    const receivers = new Set(['floor', ...(npr || glass ? [] : ['subject', 'carved'])]);
    const casters = new Set([`${effect.name} lid`, 'subject', 'carved']);
    const towards = towardsLight(effect);
    // Per pixel: 1 shadowed, 0 lit, 2 not compared (not a receiver, facing away from the light).
    const reference = Uint8Array.from(seen.names, (name, p) => {
      if (!receivers.has(name)) return 2;
      if (dot(seen.normals[p]!, towards) < 0.15) return 2;
      return r.blocked(pair, variant, view, seen.points[p]!, towards, casters) ? 1 : 0;
    });
    const other = pair.find((e) => e !== effect);
    const bandRadius = effect.technique === 'soft-shadow-map' ? 2 : 1;
    const band = edgeBand(reference, size, bandRadius);
    const idBand = edgeBand(
      Uint8Array.from(seen.names, (n) => hash(n)),
      size,
      bandRadius,
    );
    const occluders = view === cameraView ? this.#shapesOf(other, seen) : new Uint8Array(size * size);
    const overlays = other?.family === 'highlighting' ? this.#changesOf(other, view) : null;
    const mirrors = view === cameraView ? this.#mirrorPixels(pair, seen) : new Uint8Array(size * size);
    let checked = 0,
      off = 0,
      shadowed = 0;
    for (let p = 0; p < size * size; p++) {
      if (inside && !inside[p]) continue;
      if (reference[p] === 2 || band[p] || idBand[p] || occluders[p] || mirrors[p] || overlays?.[p]) continue;
      let drop = 0;
      for (let c = 0; c < 3; c++) drop = Math.max(drop, unshadowed[4 * p + c]! - lit[4 * p + c]!);
      const dark = drop > 6 ? 1 : 0;
      checked++;
      shadowed += reference[p]!;
      if (dark !== reference[p]) off++;
    }
    return {
      what: `${effect.name}'s shadow in the ${view.name} view against the ray-traced mask (${shadowed} px shadowed)`,
      checked,
      off,
      tolerance: fraction(shadowed, effect.technique === 'soft-shadow-map' ? 0.15 : 0.05),
      vacuous: checked < 50,
    };
  }

  /**
   * The pixels a highlight changes beside `other` against those it changes on the shape
   * alone. Beside a mirror the reference adds, inside a planar mirror, the pixels it
   * changes in the reflected view (an environment mirror's ball is left to the mirror's
   * check). Beside another highlight, which may cover it, the pair's pixels are compared
   * with the union of both highlights alone.
   */
  highlight(effect: Effect, other: Effect): Check {
    const r = this.refs,
      size = this.size;
    const pair = [effect, other];
    const seen = r.seen(pair, {}, cameraView);
    const skip = [this.#shapesOf(other.family === 'mirror' ? undefined : other, seen)];
    let got: Uint8Array, want: Uint8Array;
    if (other.family === 'highlighting') {
      const none = r.render([], {}, cameraView);
      got = changed(r.render(pair, {}, cameraView), none, 3);
      const a = changed(r.render([effect], {}, cameraView), none, 3),
        b = changed(r.render([other], {}, cameraView), none, 3);
      want = a.map((v, p) => v | b[p]!);
    } else if (other.family === 'mirror') {
      got = changed(r.render(pair, {}, cameraView), r.render([other], {}, cameraView), 3);
      const plain = { plainMirrors: true };
      want = changed(r.render(pair, plain, cameraView), r.render([other], plain, cameraView), 3);
      const m = other.mirror!;
      const region = regionOf(seen, [m.shape], size, 0);
      if (m.kind === 'planar') {
        const view = reflectedView(other);
        const planar = { plainMirrors: 'planar' as const };
        const reflected = mirroredLeftToRight4(
          changed(r.render(pair, planar, view), r.render([other], planar, view), 3),
          size,
        );
        want = want.map((v, p) => v | (region[p]! & reflected[p]!));
      } else skip.push(Uint8Array.from(region, (v, p) => v & (want[p]! ^ 1)));
    } else if (other.family === 'csg' && effect.name === 'TextureEdges') {
      got = changed(r.render(pair, {}, cameraView), r.render([other], {}, cameraView), 3);
      want = this.#solidStrokes(pair, seen);
    } else {
      got = changed(r.render(pair, {}, cameraView), r.render([other], {}, cameraView), 3);
      want = changed(r.render([effect], {}, cameraView), r.render([], {}, cameraView), 3);
    }
    skip.push(edgeBand(want, size, 1));
    let checked = 0,
      off = 0,
      marked = 0;
    for (let p = 0; p < size * size; p++) {
      if (skip.some((m) => m[p])) continue;
      checked++;
      marked += want[p]!;
      if (got[p] !== want[p]) off++;
    }
    const against =
      other.family === 'highlighting'
        ? `both highlights' pixels against the union of each alone (${marked} px)`
        : other.family === 'csg' && effect.name === 'TextureEdges'
          ? `${effect.name}'s pixels against the strokes computed from the ray-traced solid (${marked} px)`
          : `${effect.name}'s pixels against the shape highlighted alone${other.family === 'mirror' ? ' and in the reflected view' : ''} (${marked} px)`;
    return {
      what: `${against}, camera view`,
      checked,
      off,
      tolerance: fraction(marked, 0.02),
      vacuous: marked < 30,
    };
  }

  /**
   * The subject shaded by `effect` beside `other` against the subject shaded by it alone.
   * Beside a shadow effect, the reference per pixel is the shape alone lit by that light
   * where the ray tracer finds the light unblocked, and without that light where it is
   * blocked (NPR shading takes no shadow: lit everywhere).
   */
  surface(effect: Effect, other: Effect, inner: Effect = effect): Check {
    const r = this.refs,
      size = this.size;
    const pair = [effect, other];
    const opaque: Variant = other.family === 'transparency' ? { alpha: 1 } : {};
    const shadow = other.family === 'shadow';
    const npr = inner.category === 'NPR surface';
    const region = regionOf(r.seen(pair, opaque, cameraView), ['subject'], size);
    const alone = shadow ? [inner, other] : [inner];
    const aloneRegion = regionOf(r.seen(alone, {}, cameraView), ['subject'], size);
    const lit = r.render(alone, shadow ? { unshadowed: other.name } : {}, cameraView);
    let want = lit;
    let covered: Uint8Array | null = null;
    if (shadow && !npr && inner === effect) {
      const blocked = this.#blockedOnSubject(other, pair);
      const unlit = r.render(alone, { unlit: other.name }, cameraView);
      want = lit.map((v, k) => (blocked[k >> 2] ? unlit[k]! : v));
      covered = edgeBand(blocked, size, other.technique === 'soft-shadow-map' ? 4 : 2);
    } else if (!shadow && other.family !== 'transparency' && inner === effect)
      covered = this.#changesOf(other, cameraView);
    const inside = Uint8Array.from(region, (v, p) => (v && aloneRegion[p] && !covered?.[p] ? 1 : 0));
    const { checked, off } = compareIn(r.render(pair, opaque, cameraView), want, inside);
    const how =
      other.family === 'transparency'
        ? ' (drawn opaque; the glass is checked by its blend)'
        : shadow
          ? npr
            ? `, lit by ${other.name}'s light unshadowed (NPR takes no shadow)`
            : `, with ${other.name}'s light where the ray tracer finds it unblocked`
          : '';
    return {
      what: `${effect === inner ? effect.name : `the inner ${inner.name}`} on the subject in the camera view against the shape shaded alone${how}`,
      checked,
      off,
      tolerance: fraction(checked, 0.01),
      vacuous: checked < 50,
    };
  }

  /**
   * Two Bumpmaps for different lights on the subject: `inner` bumps its own light, the
   * `outer` one the rest. Light adds up, so the reference is, in linear light, the outer
   * one alone (without the inner one's light), plus the inner one's light: the inner one
   * alone minus the same without its light.
   */
  bumps(outer: Effect, inner: Effect): Check {
    const r = this.refs,
      size = this.size;
    const pair = [outer, inner];
    const unlit: Variant = { unlit: inner.name };
    const a = linear(r.render([outer], {}, cameraView)),
      b = linear(r.render([inner], {}, cameraView)),
      c = linear(r.render([inner], unlit, cameraView));
    const sum = a.map((v, k) => v + b[k]! - c[k]!);
    const got = r.render(pair, {}, cameraView);
    // Where the sum saturates, the frame clamps each light's share otherwise than the sum does.
    const saturated = (p: number) => [0, 1, 2].some((k) => sum[4 * p + k]! >= 1);
    const region = regionOf(r.seen(pair, {}, cameraView), ['subject'], size);
    const inside = Uint8Array.from(region, (v, p) => (v && !saturated(p) ? 1 : 0));
    const { checked, off } = compareIn(got, encoded(sum), inside);
    return {
      what: `both Bumpmaps on the subject in the camera view against the sum of each light's share, each bumped by its own map`,
      checked,
      off,
      tolerance: fraction(checked, 0.01),
      vacuous: checked < 50,
    };
  }

  /** The glass against the blend of the same scene with the subject opaque and clear (alpha 0.5). */
  transparency(effect: Effect, other: Effect | undefined, ignoresOther = false): Check {
    const r = this.refs,
      size = this.size;
    const pair = other ? [effect, other] : [effect];
    const base = ignoresOther ? [effect] : pair;
    const seen = r.seen(pair, {}, cameraView);
    const skip = [
      this.#mirrorPixels(pair, seen),
      ...(other?.family === 'highlighting' ? [this.#changesOf(other, cameraView)] : []),
    ];
    const region = regionOf(seen, ['subject', 'carved'], size);
    const front = linear(r.render(base, { alpha: 1 }, cameraView));
    const behind = linear(r.render(base, { alpha: 0 }, cameraView));
    const blend = encoded(front.map((v, k) => 0.5 * v + 0.5 * behind[k]!));
    // Where the opaque subject's colour saturates, the glass (which weighs its colour before the frame clamps) has no reference.
    const saturated = (p: number) => front[4 * p]! >= 1 || front[4 * p + 1]! >= 1 || front[4 * p + 2]! >= 1;
    const inside = Uint8Array.from(region, (v, p) => (v && !saturated(p) && !skip.some((m) => m[p]) ? 1 : 0));
    const { checked, off } = compareIn(r.render(pair, {}, cameraView), blend, inside, 4);
    return {
      what: `${effect.name}'s glass in the camera view against the blend of the opaque and the clear subject`,
      checked,
      off,
      tolerance: fraction(checked, 0.01),
      vacuous: checked < 50,
    };
  }

  /** What `mirror` shows, with everything of `pair` in it, against its virtual scene. */
  mirror(mirror: Effect, pair: readonly Effect[]): Check[] {
    const size = this.size;
    const m = mirror.mirror!;
    if (m.kind === 'environment')
      return [cameraView, closeUpView(mirror)].map((view) => this.#environment(mirror, pair, view));
    const { got, region } = this.#mirrorRegion(mirror, pair, cameraView);
    const view = reflectedView(mirror);
    // One bounce for planar mirrors; an environment mirror shows its cube map in a planar one.
    const want = mirroredLeftToRight(this.refs.render(pair, { plainMirrors: 'planar' }, view), size);
    const { checked, off } = compareIn(got, want, region);
    const checks: Check[] = [
      {
        what: `${mirror.name}: the mirror against the reflected camera's view of the scene, flipped`,
        checked,
        off,
        tolerance: fraction(checked, 0.005),
        vacuous: checked < 200,
      },
    ];
    // The virtual scene's own shadows against the ray tracer, inside the mirror.
    for (const e of pair)
      if (e.family === 'shadow')
        checks.push(this.shadow(e, pair, view, { plainMirrors: 'planar' }, mirroredLeftToRight4(region, size)));
    return checks;
  }

  /** The frame of `pair` from `view` and the pixels where it shows `mirror`, highlights drawn over it left out. */
  #mirrorRegion(mirror: Effect, pair: readonly Effect[], view: View) {
    const r = this.refs,
      size = this.size;
    const seen = r.seen(pair, {}, view);
    // Highlights of the shapes in front, drawn in this view, may lie over the mirror.
    const overlays = pair.some((e) => e.family === 'highlighting')
      ? [
          dilate(
            changed(r.render(pair, { plainMirrors: true }, view), r.render([mirror], { plainMirrors: true }, view), 3),
            size,
            1,
          ),
        ]
      : [];
    const region = Uint8Array.from(regionOf(seen, [mirror.mirror!.shape], size), (v, p) =>
      v && !overlays.some((o) => o[p]) ? 1 : 0,
    );
    return { seen, region, got: r.render(pair, {}, view) };
  }

  /** An environment mirror in `view` against a lookup along each pixel's reflected ray into six views from its centre. */
  #environment(mirror: Effect, pair: readonly Effect[], view: View): Check {
    const r = this.refs,
      size = this.size;
    const shape = mirror.mirror!.shape;
    const { seen, region, got } = this.#mirrorRegion(mirror, pair, view);
    const faces = faceViews(mirror).map((v) => linear(r.render(pair, { plainMirrors: true, hide: [shape] }, v)));
    const want = new Float64Array(got.length);
    for (let p = 0; p < size * size; p++) {
      if (!region[p]) continue;
      const dir = seen.directions[p]!,
        n = seen.normals[p]!;
      const k = 2 * dot(dir, n);
      const rd: Vec3 = [dir[0] - k * n[0], dir[1] - k * n[1], dir[2] - k * n[2]];
      want.set(lookup(faces, rd, size), 4 * p);
    }
    const { checked, off } = compareIn(got, encoded(want), region);
    return {
      what: `${mirror.name} in the ${view.name} view: the ball against a lookup of its reflected rays in six views from its centre`,
      checked,
      off,
      tolerance: fraction(checked, 0.02),
      vacuous: checked < 200,
    };
  }

  /**
   * TextureEdges' strokes of the ball minus the box as computed from the ray-traced
   * solid (test/helpers/solid-strokes.ts): its primitives' edges on its surface and the
   * curves where the box cuts the ball.
   */
  #solidStrokes(pair: readonly Effect[], seen: Seen): Uint8Array {
    const size = this.size;
    const rays = new CameraRays(matrixCamera, size, size);
    const ids = Int32Array.from(seen.names, (n) => (n === 'subject' ? 0 : n === 'carved' ? 1 : -1));
    const depthOf = (f: (p: Vec3) => number) =>
      Float64Array.from(seen.points, (p, k) => (ids[k]! >= 0 && p ? f(p) : 1));
    const tracer = new ReferenceRayTracer(sceneOf(pair));
    const primitives = tracer.triangles.instances
      .filter((i) => i.shape.name === 'subject' || i.shape.name === 'carved')
      .map((i) => ({ mesh: i.shape.geometry, worldMatrix: i.worldMatrix }));
    tracer.dispose();
    const strokes = solidStrokes(
      { ids, windowDepth: depthOf((p) => rays.windowDepth(p)), viewDepth: depthOf((p) => rays.viewDepth(p)) },
      primitives,
      matrixCamera,
      size,
      { width: 3, stroke: 'ink' },
    );
    return strokes.meshEdges.map((v, p) => v | strokes.curves[p]!);
  }

  /**
   * The CSG solid's id colours beside `other` against the ray-traced ball minus box. NPR
   * shading draws no emissive id colours, so beside it the solid's coverage is compared
   * instead (the pixels it changes against the scene without it).
   */
  csg(csg: Effect, other: Effect | undefined): Check {
    const r = this.refs,
      size = this.size;
    const pair = other ? [csg, other] : [csg];
    const variant: Variant = other?.family === 'transparency' ? { alpha: 1 } : {};
    const seen = r.seen(pair, variant, cameraView);
    const coverage = other?.category === 'NPR surface';
    const reference = Int32Array.from(seen.names, (n) =>
      n === 'subject' ? 1 : n === 'carved' ? (coverage ? 1 : 2) : -1,
    );
    const ids = coverage
      ? Int32Array.from(
          changed(
            r.render(pair, variant, cameraView),
            r.render(pair, { ...variant, hide: ['subject'] }, cameraView),
            3,
          ),
          (v) => (v ? 1 : -1),
        )
      : decodePaletteIds(r.render(pair, variant, cameraView, true), 3, 40);
    const skip = [
      this.#mirrorPixels(pair, seen),
      // TextureEdges strokes over the solid: its ids are compared where no stroke covers them.
      ...(other?.name === 'TextureEdges'
        ? [changed(r.render(pair, variant, cameraView, true), r.render([csg], variant, cameraView, true), 3)]
        : []),
      edgeBand(
        Uint8Array.from(reference, (v) => v + 1),
        size,
        1,
      ),
    ];
    let checked = 0,
      off = 0;
    for (let p = 0; p < size * size; p++) {
      if (skip.some((m) => m[p])) continue;
      if (reference[p]! < 0 && ids[p]! <= 0) continue;
      checked++;
      if (Math.max(0, reference[p]!) !== Math.max(0, ids[p]!)) off++;
    }
    const how = variant.alpha === 1 ? ' (drawn opaque)' : coverage ? ' (its coverage: NPR draws no id colours)' : '';
    return {
      what: `the CSG solid's ${coverage ? 'pixels' : 'ids'} in the camera view against the ray-traced ball minus box${how}`,
      checked,
      off,
      tolerance: fraction(checked, 0.005),
      vacuous: checked < 100,
    };
  }

  /** The frame of `pair` with its global effects against those effects computed from plain renders. */
  global(pair: readonly Effect[]): Check {
    const r = this.refs,
      size = this.size;
    const globals = sceneOf(pair).effects;
    let renders = 0;
    // The subject posed at `time` by a variant, as a MotionBlur's sub-frame poses it.
    const plain = (camera: Camera, time: number) =>
      linear(
        r.render(
          pair,
          { noGlobalEffects: true, ...(time ? { time } : {}) },
          { name: `sub-frame ${renders++}`, camera },
        ),
      );
    const mean = (images: Float64Array[]) => {
      const sum = new Float64Array(4 * size * size);
      for (const image of images) for (let k = 0; k < sum.length; k++) sum[k]! += image[k]! / images.length;
      return sum;
    };
    const evaluate = (level: number, camera: Camera, time: number): Float64Array => {
      if (level === 0) return plain(camera, time);
      const effect: GlobalEffect = globals[level - 1]!;
      if (effect instanceof DepthOfField || effect instanceof Supersampling) {
        const frames = subFramesOf(effect, camera, size, size);
        return mean(Array.from({ length: frames.count }, (_, i) => evaluate(level - 1, frames.camera(i), time)));
      }
      if (effect instanceof MotionBlur) {
        // The shutter's times at the centres of equal slices, independent of the library's own sub-frames.
        const n = effect.samples;
        return mean(Array.from({ length: n }, (_, i) => evaluate(level - 1, camera, (effect.shutter * (i + 0.5)) / n)));
      }
      if (effect instanceof Stereo) {
        const half = effect.eyeSeparation / 2;
        const left = evaluate(
          level - 1,
          new OffsetCamera(camera, { eye: [-half, 0], focus: effect.convergence }),
          time,
        );
        const right = evaluate(
          level - 1,
          new OffsetCamera(camera, { eye: [half, 0], focus: effect.convergence }),
          time,
        );
        return right.map((v, k) => (k % 4 === 0 ? left[k]! : v));
      }
      if (effect instanceof GreyscaleFilter) {
        const image = evaluate(level - 1, camera, time);
        for (let p = 0; p < size * size; p++) {
          const y = 0.2126 * image[4 * p]! + 0.7152 * image[4 * p + 1]! + 0.0722 * image[4 * p + 2]!;
          image.fill(y, 4 * p, 4 * p + 3);
        }
        return image;
      }
      throw new Error(`no reference for ${effect.label()}`);
    };
    const want = encoded(evaluate(globals.length, matrixCamera, 0));
    const { checked, off } = compareIn(r.render(pair, {}, cameraView), want, new Uint8Array(size * size).fill(1), 4);
    return {
      what: `the frame against ${[...globals]
        .reverse()
        .map((g) => g.constructor.name)
        .join(' of ')} computed from ${renders} plain renders`,
      checked,
      off,
      tolerance: fraction(checked, 0.005),
    };
  }
}

/** The unit direction towards a shadow effect's light. */
function towardsLight(effect: Effect): Vec3 {
  const d = effect.light!;
  const l = Math.hypot(...d);
  return [-d[0] / l, -d[1] / l, -d[2] / l];
}

/** A one-value-per-pixel mask flipped left to right. */
function mirroredLeftToRight4(mask: Uint8Array, size: number): Uint8Array {
  const out = new Uint8Array(mask.length);
  for (let y = 0; y < size; y++) for (let x = 0; x < size; x++) out[y * size + x] = mask[y * size + size - 1 - x]!;
  return out;
}

/**
 * Where direction `d` meets the six 90° views along {@link faceAxes}: the face it looks
 * through, and its position there in texels of a `size`² face (x right, y up, 0…size).
 */
export function facePosition(d: readonly number[], size: number): { face: number; x: number; y: number } {
  const v: Vec3 = [d[0]!, d[1]!, d[2]!];
  let face = 0;
  for (let k = 1; k < 6; k++) if (dot(v, faceAxes[k]!.forward) > dot(v, faceAxes[face]!.forward)) face = k;
  const { forward, up } = faceAxes[face]!;
  const right: Vec3 = [
    forward[1] * up[2] - forward[2] * up[1],
    forward[2] * up[0] - forward[0] * up[2],
    forward[0] * up[1] - forward[1] * up[0],
  ];
  const z = dot(v, forward);
  return { face, x: ((dot(v, right) / z + 1) / 2) * size, y: ((dot(v, up) / z + 1) / 2) * size };
}

/** The face and the index (row by row) of the texel of a `size`² face that direction `d` meets. */
export function faceTexel(d: readonly number[], size: number): { face: number; index: number } {
  const { face, x, y } = facePosition(d, size);
  const i = Math.min(size - 1, Math.max(0, Math.floor(x)));
  const j = Math.min(size - 1, Math.max(0, Math.floor(y)));
  return { face, index: j * size + i };
}

/** Linear RGBA along direction `d` from six face images (bilinear within a face), each a 90° view along {@link faceAxes}. */
export function lookup(faces: readonly Float64Array[], d: Vec3, size: number): number[] {
  const position = facePosition(d, size);
  const x = position.x - 0.5,
    y = position.y - 0.5;
  const face = faces[position.face]!;
  const i0 = Math.max(0, Math.min(size - 2, Math.floor(x))),
    j0 = Math.max(0, Math.min(size - 2, Math.floor(y)));
  const fx = Math.min(1, Math.max(0, x - i0)),
    fy = Math.min(1, Math.max(0, y - j0));
  const out = [0, 0, 0, 1];
  for (let c = 0; c < 3; c++) {
    const at = (i: number, j: number) => face[4 * (j * size + i) + c]!;
    out[c] =
      (1 - fy) * ((1 - fx) * at(i0, j0) + fx * at(i0 + 1, j0)) +
      fy * ((1 - fx) * at(i0, j0 + 1) + fx * at(i0 + 1, j0 + 1));
  }
  return out;
}

function hash(name: string): number {
  let h = 0;
  for (const ch of name) h = (h * 31 + ch.charCodeAt(0)) & 0xff;
  return h;
}
