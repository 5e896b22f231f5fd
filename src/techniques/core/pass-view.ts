/**
 * The view a pass renders: camera matrices under the frame's depth convention, the
 * target's size and how colour is encoded. Techniques derive other views from it
 * (a mirror's reflected camera, a light's frustum) and hand them to the shader.
 */
import { mat3, mat4 } from 'gl-matrix';
import type { Camera } from '../../scene/camera.js';
import type { DepthConvention, FragmentDepth } from './depth-convention.js';
import { srgbToLinear, type Color4 } from '../../scene/color.js';
import { float32Vector } from './float32-range.js';

/** How the pass's colour target takes values. */
export type ColorOutput =
  /** The shader encodes sRGB itself (a plain RGBA8 target or the canvas drawn directly). */
  | 'srgb'
  /** The shader writes linear values; an sRGB or float target stores and blends them in linear light. */
  | 'linear';

/** Everything a shader needs to know about where and how a pass draws. */
export interface PassView {
  /** The camera (or a reflected or offset one) the pass sees with. */
  readonly camera: Camera;
  /** World → view, float64. */
  readonly view: mat4;
  /** View → clip under the depth convention, float32. */
  readonly projection: Float32Array;
  /** Width of the target in pixels. */
  readonly width: number;
  /** Height of the target in pixels. */
  readonly height: number;
  /** Whether the target receives linear light or sRGB values. */
  readonly output: ColorOutput;
  /** The frame's depth convention. */
  readonly convention: DepthConvention;
  /** What the fragment stage writes to gl_FragDepth for this camera. */
  readonly fragmentDepth: FragmentDepth;
  /** The `k₀, k₁` of that depth: `k₀·gl_FragCoord.w + k₁`. */
  readonly fragmentDepthCoefficients: readonly [number, number];
  /** The projection has no far plane (a frame with shadow volumes). */
  readonly infiniteFar: boolean;
}

/** The view of `camera` on a `width`×`height` target; `infiniteFar` drops a perspective camera's far plane. */
export function passView(
  camera: Camera,
  convention: DepthConvention,
  width: number,
  height: number,
  output: ColorOutput,
  infiniteFar = false,
): PassView {
  const infinite = infiniteFar && !camera.orthographic;
  return {
    camera,
    view: camera.viewMatrix(),
    projection: float32Vector(camera, 'projectionMatrix', convention.projection(camera, width / height, infinite)),
    width,
    height,
    output,
    convention,
    fragmentDepth: camera.orthographic ? 'none' : convention.fragmentDepth,
    fragmentDepthCoefficients: convention.fragmentDepthCoefficients(camera, infinite),
    infiniteFar: infinite,
  };
}

/**
 * An sRGB colour with alpha as a target of `output` stores it: linear or sRGB values,
 * premultiplied by alpha like every colour the passes write (clears and region fills).
 */
export function premultipliedColor(color: Color4, output: ColorOutput): [number, number, number, number] {
  const encode = output === 'linear' ? srgbToLinear : (c: number) => c;
  const a = color[3];
  return [encode(color[0]) * a, encode(color[1]) * a, encode(color[2]) * a, a];
}

const rotations = new WeakMap<PassView, Float32Array>();

/** The rotation part of `view`'s inverse: view-space directions → world directions (once per view). */
export function viewToWorldRotation(view: PassView): Float32Array {
  let rotation = rotations.get(view);
  if (!rotation) {
    const inverse = mat4.invert(new Float64Array(16) as unknown as mat4, view.view)!;
    rotations.set(view, (rotation = Float32Array.from(mat3.fromMat4(new Float64Array(9) as unknown as mat3, inverse))));
  }
  return rotation;
}
