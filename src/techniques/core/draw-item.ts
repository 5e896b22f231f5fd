/**
 * A shape instance as a pass draws it: the attributes in effect where the traversal
 * met it, resolved against the pass's view. Techniques that draw shapes out of
 * traversal order (sorted transparency) keep these and draw them later.
 */
import { mat4, type ReadonlyMat4, vec3 } from 'gl-matrix';
import type { Attribute } from '../../scene/attribute.js';
import { InvalidValueError } from '../../scene/errors.js';
import type { Light } from '../../scene/light.js';
import { Material } from '../../scene/material.js';
import type { ShadowRole } from '../../scene/shadow.js';
import type { Shape } from '../../scene/shape.js';
import type { Texture } from '../../scene/texture.js';
import type { ActiveAttribute, Engine } from './engine.js';
import { fitsFloat32, largestMagnitude } from './float32-range.js';
import type { Inspection } from './inspection.js';
import { viewLight, type ViewLight } from '../shading/light-uniforms.js';
import type { PassView } from './pass-view.js';

/** The material used where none is active. */
const defaultMaterial = new Material({ name: 'default' });

/** One shape instance, ready to draw. */
export interface DrawItem {
  /** The shape drawn. */
  readonly shape: Shape;
  /** Object → world, float64. */
  readonly worldMatrix: mat4;
  /** Object → view, float64: the camera translation is subtracted before anything is rounded. */
  readonly modelView: mat4;
  /** The material in effect (a default one where none is). */
  readonly material: Material;
  /** The texture in effect, or null. */
  readonly texture: Texture | null;
  /** The lights in effect for the shape, in view space. */
  readonly lights: readonly ViewLight[];
  /** View-space depth of the bounds' centre (negative in front of the camera). */
  readonly viewDepth: number;
  /** The surface-shading attributes in effect, outermost first; the last is responsible. */
  readonly shading: readonly Attribute[];
  /** Lights whose shadow the shape receives (`Shadowed`). */
  readonly shadowedBy: readonly Light[];
}

/**
 * Makes draw items for one view. Lights are resolved once per view and light set,
 * not once per shape: a scene of 1000 boxes under three lights resolves three lights.
 */
export class DrawItemCollector {
  private readonly lightSets = new Map<string, readonly ViewLight[]>();
  private readonly serials = new Map<ActiveAttribute, number>();

  constructor(
    private readonly view: PassView,
    private readonly inspection: Inspection,
  ) {}

  /** The draw item for `shape` with the engine's current state. */
  collect(shape: Shape, engine: Engine): DrawItem {
    const { view } = this.view;
    const material = (engine.mono('material')?.attribute as Material | undefined) ?? defaultMaterial;
    const texture = (engine.mono('texture')?.attribute as Texture | undefined) ?? null;
    const worldMatrix = mat4.copy(new Float64Array(16), engine.worldMatrix);
    const modelView = mat4.multiply(new Float64Array(16), view, worldMatrix);
    if (!fitsFloat32(modelView)) {
      throw new InvalidValueError(
        this.view.camera.label(),
        'position',
        `is so far from ${shape.label()} that its camera-relative transform reaches ${largestMagnitude(modelView)}, beyond float32 (±3.4e38)`,
      );
    }
    const { min, max } = shape.geometry.bounds;
    for (const corner of [min, max]) {
      const v = vec3.transformMat4(new Float64Array(3), corner, modelView);
      if (!fitsFloat32(v)) {
        throw new InvalidValueError(
          shape.label(),
          'geometry',
          `reaches ${largestMagnitude(v)} in view space under its transform, beyond float32 (±3.4e38)`,
        );
      }
    }
    const centre = vec3.lerp(new Float64Array(3), min as vec3, max as vec3, 0.5);
    const viewCentre = vec3.transformMat4(centre, centre, modelView);
    return {
      shape,
      worldMatrix,
      modelView,
      material,
      texture,
      lights: this.lights(engine.poly('light')),
      viewDepth: viewCentre[2]!,
      shading: engine.monoStack('surface-shader').map((a) => a.attribute),
      shadowedBy: engine.poly('shadowed').map((a) => (a.attribute as ShadowRole).light),
    };
  }

  private lights(active: readonly ActiveAttribute[]): readonly ViewLight[] {
    // Keyed by the engine's entries, not the lights: one light reached under two
    // transforms (a shared subgraph) is two entries with two frames.
    const key = active.map((a) => this.serial(a)).join(',');
    const cached = this.lightSets.get(key);
    if (cached) return cached;
    const resolved = active.map((a) => {
      const light = a.attribute as Light;
      return viewLight(light, this.inspection.lightFrame(light, a.worldMatrix), this.view.view);
    });
    this.lightSets.set(key, resolved);
    return resolved;
  }

  private serial(entry: ActiveAttribute): number {
    let n = this.serials.get(entry);
    if (n === undefined) this.serials.set(entry, (n = this.serials.size));
    return n;
  }
}

/** A shape instance (a mirror, a reflector, a highlighted shape) with its world matrix. */
export interface ShapePlacement {
  readonly shape: Shape;
  readonly worldMatrix: ReadonlyMat4;
}

/** Whether `shape` reached under `worldMatrix` is the instance `placement` (exact: both are float64 copies of one traversal's matrices). */
export function isPlacedAt(placement: ShapePlacement, shape: Shape, worldMatrix: ReadonlyMat4): boolean {
  if (placement.shape !== shape) return false;
  for (let i = 0; i < 16; i++) if (placement.worldMatrix[i] !== worldMatrix[i]) return false;
  return true;
}
