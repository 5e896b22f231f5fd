/**
 * The z-fighting measurement shared by test/extreme-cases.test.ts (headless-gl) and
 * the browser test harness (Chromium): two parallel planes a known distance apart,
 * tilted 70° away from the viewer so that one image covers a range of depths. The
 * far plane (green) is drawn first, then the near one (red): wherever depth cannot
 * tell them apart the near plane fails its test and green shows. Browser-safe.
 */
import { PerspectiveCamera } from '../../src/scene/camera.js';
import { plane } from '../../src/scene/generators.js';
import { Group } from '../../src/scene/group.js';
import { Scene } from '../../src/scene/scene.js';
import { Shape } from '../../src/scene/shape.js';
import { Transform } from '../../src/scene/transform.js';

/** Far-plane distance of every measurement; the ratio sets the near plane. */
export const zFightFar = 1000;
/** Distances between the two planes along their normal: 5e-4 and 1e-5 of the distance to them. */
export const zFightSeparations = [0.05, 0.001] as const;
/** far / near ratios of the table. */
export const zFightRatios = [1e3, 1e4, 1e5, 1e6, 1e7, 1e9] as const;

const tilt = (70 * Math.PI) / 180;

/** The two planes `separation` apart, centred 100 units in front of a camera at the origin looking down −Z. */
export function zFightScene(separation: number): Scene {
  const layer = (offset: number, colour: readonly [number, number, number]) =>
    new Group([
      // Centred at depth 100, normal tilted 70° from the view axis, `offset` along it.
      Transform.compose({ translation: [0, 0, -100] }),
      Transform.rotate(-tilt, [1, 0, 0]),
      Transform.translate(0, 0, offset),
      new Shape(plane({ width: 120, height: 150 }), {
        material: { diffuse: [0, 0, 0], specular: [0, 0, 0], emissive: colour },
      }),
    ]);
  return new Scene([layer(0, [0, 1, 0]), layer(separation, [1, 0, 0])], { background: [0, 0, 0, 1] });
}

/** The camera for one far/near ratio. */
export function zFightCamera(ratio: number): PerspectiveCamera {
  return new PerspectiveCamera({
    fovY: 0.8,
    near: zFightFar / ratio,
    far: zFightFar,
    position: [0, 0, 0],
    target: [0, 0, -1],
  });
}

/** Fraction of the planes' pixels where the far (green) plane shows through the near (red) one. */
export function zFightFraction(pixels: Uint8Array | Uint8ClampedArray): {
  wrong: number;
  covered: number;
  fraction: number;
} {
  let wrong = 0,
    covered = 0;
  for (let i = 0; i < pixels.length; i += 4) {
    const r = pixels[i]!,
      g = pixels[i + 1]!;
    if (r < 128 && g < 128) continue;
    covered++;
    if (g > r) wrong++;
  }
  return { wrong, covered, fraction: covered ? wrong / covered : 0 };
}
