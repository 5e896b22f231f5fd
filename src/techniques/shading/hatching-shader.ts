/**
 * The HatchingShader: the local technique of `HatchingShading`, the standard
 * program's `hatching` lighting variant (shaders/chunks/npr-lighting.ts).
 *
 * The strokes are laid out in screen space, anchored at the shape's projected origin:
 * their spacing is exactly the declared number of pixels wherever the shape is and
 * however it is meshed (no UVs needed, no stretching at a sphere's poles), and they
 * travel with the shape when it moves across the screen. They do not turn with it —
 * the "shower door" effect of screen-space strokes under rotation, accepted for a
 * spacing that stays legible at every distance. In a planar mirror's reflected view
 * the strokes are laid out as the reflected camera lays them out, flipped left to
 * right with the rest of the reflection.
 */
import { mat4, vec4 } from 'gl-matrix';
import type { UniformValue } from '../../gl/program.js';
import { srgbColorToLinear } from '../../scene/color.js';
import type { HatchingShading } from '../../scene/npr-shading.js';
import type { DrawItem } from '../core/draw-item.js';
import { NprShader } from './npr-shader.js';
import type { PassView } from '../core/pass-view.js';
import type { RenderResources } from '../resources/render-resources.js';

/** Evaluates `HatchingShading`. */
export class HatchingShader extends NprShader {
  constructor(
    resources: RenderResources,
    private readonly attribute: HatchingShading,
  ) {
    super(resources, 'hatching');
  }

  /** @inheritdoc */
  override get label(): string {
    return `HatchingShader for ${this.attribute.label()}`;
  }

  /** @inheritdoc */
  protected uniforms(item: DrawItem, view: PassView): Record<string, UniformValue> {
    const a = this.attribute;
    return {
      uHatchInk: srgbColorToLinear(a.ink),
      uHatchPaper: srgbColorToLinear(a.paper),
      uHatchSpacing: a.spacing,
      uHatchOrigin: screenOrigin(item, view),
      // A view matrix with a reflection in it draws the reflected camera's image flipped left to right.
      uHatchAxes: mat4.determinant(view.view) < 0 ? [-1, 1] : [1, 1],
    };
  }
}

/** Where anchors may lie, in pixels: far enough for any view, small enough for float32 to keep sub-pixel steps. */
const ORIGIN_LIMIT = 1e5;

/** The pixel position of the shape's origin in `view`; the viewport's corner when it is behind the eye. */
function screenOrigin(item: DrawItem, view: PassView): [number, number] {
  const eye = vec4.transformMat4(new Float64Array(4) as unknown as vec4, [0, 0, 0, 1], item.modelView);
  const clip = vec4.transformMat4(new Float64Array(4) as unknown as vec4, eye, view.projection);
  if (!(clip[3] > 0)) return [0, 0];
  const clamp = (v: number) => Math.max(-ORIGIN_LIMIT, Math.min(ORIGIN_LIMIT, v));
  return [
    clamp(((clip[0] / clip[3]) * 0.5 + 0.5) * view.width),
    clamp(((clip[1] / clip[3]) * 0.5 + 0.5) * view.height),
  ];
}
