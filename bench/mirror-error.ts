/**
 * The error of a mirror technique against the ray-traced one-bounce reflection
 * (DESIGN §5; test/reference/mirror-image.ts), measured as test/mirrors.test.ts does:
 * in the id frame (bench/mirror-frame.ts) every pixel of the mirror shows the
 * colour of the instance its reflection sees; decoded to ids, it is compared with
 * the reference's outside a 1-px band at id changes, as a share of the mirror's
 * pixels. An environment mirror is measured twice: against the exact reflection
 * (which includes a cube map's parallax, r/D radians) and against the cube-map model
 * (the reflected rays traced from the reflector's centre: what a cube holds).
 */
import { ReferenceRayTracer } from '../test/reference/ray-tracer.js';
import { compareLabels } from '../test/reference/metrics.js';
import { mirrorImage, NOT_A_MIRROR } from '../test/reference/mirror-image.js';
import type { Vec3 } from '../test/reference/camera-rays.js';
import { idBackground, paletteColor } from './mirror-frame.js';
import { effectgraphMirrorScene, type MirrorBenchScene } from './mirror-scenes.js';

/** The reference id images of a scene (the same for every technique and cube size). */
export interface MirrorReference {
  readonly width: number;
  readonly height: number;
  readonly instances: number;
  /** Per pixel: the instance the exact reflection sees, −1 background, NOT_A_MIRROR off the mirror. */
  readonly exact: Int32Array;
  /** The cube-map model (environment mirrors only): the same rays from the reflector's centre. */
  readonly cubeModel?: Int32Array;
  /** Mirror pixels. */
  readonly region: number;
  /** Distinct instances the mirror shows. */
  readonly seen: number;
  readonly seconds: number;
}

/** How an id frame differs from the reference. */
export interface MirrorError {
  /** Share of the mirror's pixels whose id differs outside the 1-px band: the error figure. */
  readonly fraction: number;
  /** The same against the cube-map model (environment mirrors). */
  readonly cubeModel?: number;
  /** Share of the band's pixels that differ. */
  readonly band: number;
}

/** Ray-traces the scene's mirror ids at `width`×`height` (once per scene). */
export function mirrorReference(spec: MirrorBenchScene, width: number, height: number): MirrorReference {
  const started = performance.now();
  const setting =
    spec.name === 'wall' ? ({ kind: 'wall', technique: 'stencil' } as const) : ({ kind: 'sphere', size: 64 } as const);
  const { scene, camera, materials } = effectgraphMirrorScene(spec, { setting, ids: true });
  const tracer = new ReferenceRayTracer(scene);
  try {
    const instances = tracer.triangles.instances;
    // bench/mirror-frame.ts colours shapes by their order; that must be the tracer's instance order.
    if (
      instances.length !== materials.length ||
      instances.some((inst, i) => !inst.shape.attributes.includes(materials[i]!))
    ) {
      throw new Error(
        `the ray tracer orders the ${instances.length} instances differently from the scene's ${materials.length} shapes; the id colours would not match`,
      );
    }
    const mirror = instances.length - 1;
    const kind = spec.name === 'wall' ? 'planar' : 'environment';
    const image = tracer.render(camera, width, height);
    const exact = mirrorImage(tracer, image, {
      isMirror: (i) => (i === mirror ? kind : false),
      visibleInMirror: (i, m) => i !== m,
    });
    let cubeModel: Int32Array | undefined;
    if (kind === 'environment') {
      cubeModel = Int32Array.from(exact);
      const centre = [...spec.mirror.centre] as Vec3;
      image.hits.forEach((hit, p) => {
        if (!hit || hit.instance !== mirror) return;
        const d = image.rays.pixel(p % width, Math.floor(p / width)).direction;
        const n = hit.normal;
        const k = 2 * (d[0] * n[0] + d[1] * n[1] + d[2] * n[2]);
        const seen = tracer.traceFirst(centre, [d[0] - k * n[0], d[1] - k * n[1], d[2] - k * n[2]], {
          accept: (i) => i !== mirror,
        });
        cubeModel![p] = seen ? seen.instance : -1;
      });
    }
    return {
      width,
      height,
      instances: instances.length,
      exact,
      ...(cubeModel ? { cubeModel } : {}),
      region: exact.filter((v) => v !== NOT_A_MIRROR).length,
      seen: new Set(exact.filter((v) => v >= 0)).size,
      seconds: (performance.now() - started) / 1000,
    };
  } finally {
    tracer.dispose();
  }
}

/** Decodes an id frame (RGBA8, GL row order) to the nearest palette id, −1 for the background. */
export function decodeIds(pixels: Uint8Array, instances: number): Int32Array {
  const ids = new Int32Array(pixels.length / 4);
  const palette = Array.from({ length: instances }, (_, i) => paletteColor(i));
  const bg = idBackground.map((c) => c * 255);
  for (let p = 0; p < ids.length; p++) {
    const r = pixels[4 * p]!,
      g = pixels[4 * p + 1]!,
      b = pixels[4 * p + 2]!;
    let best = -1,
      bestDistance = Math.hypot(r - bg[0]!, g - bg[1]!, b - bg[2]!);
    palette.forEach((c, i) => {
      const d = Math.hypot(r - c[0], g - c[1], b - c[2]);
      if (d < bestDistance) {
        bestDistance = d;
        best = i;
      }
    });
    ids[p] = best;
  }
  return ids;
}

/** Compares an id frame with the reference over the mirror's pixels. */
export function mirrorError(pixels: Uint8Array, reference: MirrorReference): MirrorError {
  const { width, height, exact } = reference;
  const gl = decodeIds(pixels, reference.instances);
  const actual = Int32Array.from(gl, (id, p) => (exact[p] !== NOT_A_MIRROR ? id : NOT_A_MIRROR));
  const share = (expected: Int32Array) =>
    compareLabels(actual, expected, width, height, 1).outside.mismatched / Math.max(1, reference.region);
  const m = compareLabels(actual, exact, width, height, 1);
  return {
    fraction: share(exact),
    ...(reference.cubeModel ? { cubeModel: share(reference.cubeModel) } : {}),
    band: m.band.pixels === 0 ? 0 : m.band.mismatched / m.band.pixels,
  };
}

/** The decoded ids painted (palette colour, white background, black off the mirror), GL row order, to look at. */
export function paintIds(ids: Int32Array): Uint8Array {
  const data = new Uint8Array(ids.length * 4);
  ids.forEach((id, p) => {
    const c = id >= 0 ? paletteColor(id) : id === NOT_A_MIRROR ? [0, 0, 0] : [255, 255, 255];
    data.set([c[0]!, c[1]!, c[2]!, 255], 4 * p);
  });
  return data;
}
