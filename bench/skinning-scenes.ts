/**
 * The skinning benchmark's scene as plain data, built alike by effectgraph
 * (bench/skinning-page.ts) and three.js: `count` skinned bars (the test suite's bar,
 * 8 joints, 4 influences per vertex) standing on a floor in a square grid, lit by
 * ambient light and a shadow-mapped sun, every joint swinging about z on a 2 s clip
 * of LINEAR rotation keys. Every frame advances the animation by 1/60 s, so each
 * frame poses the skins anew and re-renders the shadow map, in both libraries.
 */
import { skinnedBar, BAR } from '../test/helpers/skinned-bar.js';

/** Key times of the swing, s. */
export const SWING_TIMES = [0, 0.25, 0.5, 0.75, 1, 1.25, 1.5, 1.75, 2];

/** The swing's rotation keys about z, quaternions `[x, y, z, w]`, one per time. */
export function swingRotations(phase: number): number[] {
  return SWING_TIMES.flatMap((t) => {
    const half = 0.5 * 0.25 * Math.sin(Math.PI * t + phase);
    return [0, 0, Math.sin(half), Math.cos(half)];
  });
}

/** The bar's arrays for both libraries. */
export function barArrays(): {
  positions: Float32Array;
  normals: Float32Array;
  indices: Uint32Array;
  joints: Uint16Array;
  weights: Float32Array;
} {
  const mesh = skinnedBar(4);
  return {
    positions: mesh.positions,
    normals: mesh.normals!,
    indices: Uint32Array.from(mesh.indices!),
    joints: mesh.skin!.joints,
    weights: mesh.skin!.weights,
  };
}

/** Where bar `i` of `count` stands (a square grid 2 units apart, centred), and its phase. */
export function barPlacement(i: number, count: number): { x: number; z: number; phase: number } {
  const side = Math.ceil(Math.sqrt(count));
  return { x: (i % side) * 2 - side + 1, z: Math.floor(i / side) * 2 - side + 1, phase: i * 0.7 };
}

/** Joint spacing along the bar and the joint count. */
export const JOINTS = { count: BAR.joints, spacing: BAR.length / BAR.joints } as const;

/** The camera: every bar of the largest grid in view. */
export function cameraFor(count: number): { position: [number, number, number]; target: [number, number, number] } {
  const side = Math.ceil(Math.sqrt(count));
  return { position: [side * 1.4 + 3, side * 1.1 + 4, side * 1.8 + 6], target: [0, 1.5, 0] };
}
