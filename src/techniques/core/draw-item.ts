/**
 * A shape instance as a pass draws it: the attributes in effect where the traversal
 * met it, resolved against the pass's view. Techniques that draw shapes out of
 * traversal order (sorted transparency) keep these and draw them later.
 */
import { mat3, mat4, type ReadonlyMat4, vec3 } from 'gl-matrix';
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
  /** `modelView` and its normal matrix rounded to float32, made once per placement; absent in items made elsewhere. */
  readonly float32?: RoundedMatrices;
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
  /** The light set of the last shape, and the engine's entries it was resolved from. */
  private lastLights: { active: readonly ActiveAttribute[]; resolved: readonly ViewLight[] } | undefined;
  /** Scratch for the bounds' corners in view space. */
  private readonly corner = new Float64Array(3);
  /** This collector's view matrix as found in `recentViews`. */
  private sharedView: ReadonlyMat4 | undefined;

  constructor(
    private readonly view: PassView,
    private readonly inspection: Inspection,
  ) {}

  /** The draw item for `shape` with the engine's current state. */
  collect(shape: Shape, engine: Engine): DrawItem {
    return this.collectInstance(recordedShape(shape, engine));
  }

  /** The draw item of a shape instance recorded by an earlier traversal (see `recordedShape`). */
  collectInstance(instance: RecordedShape): DrawItem {
    const { shape, worldMatrix } = instance;
    const placed = this.placed(instance.placements, shape, worldMatrix, this.canonicalView());
    const lights = this.lights(instance.lights);
    // Items are never written: a placement drawn again with the same state (every frame of a still scene) reuses its item.
    const last = placed.item;
    if (
      last &&
      last.material === instance.material &&
      last.texture === instance.texture &&
      last.lights === lights &&
      last.shading === instance.shading &&
      last.shadowedBy === instance.shadowedBy
    )
      return last;
    const { modelView, viewDepth, float32 } = placed;
    placed.item = {
      shape,
      worldMatrix,
      modelView,
      float32,
      material: instance.material,
      texture: instance.texture,
      lights,
      viewDepth,
      shading: instance.shading,
      shadowedBy: instance.shadowedBy,
    };
    return placed.item;
  }

  /**
   * The view matrix as one object shared by every collector whose view has the same
   * values: placements are then found by identity, not by comparing 16 numbers per draw.
   */
  private canonicalView(): ReadonlyMat4 {
    if (this.sharedView) return this.sharedView;
    const { view } = this.view;
    let shared = recentViews.find((v) => mat4.exactEquals(v, view));
    if (!shared) {
      shared = mat4.copy(new Float64Array(16), view);
      // A few views per frame (the camera, mirrors, cube faces): the oldest makes room.
      if (recentViews.length >= VIEWS_KEPT) recentViews.shift();
      recentViews.push(shared);
    }
    this.sharedView = shared;
    return shared;
  }

  /**
   * The shape's model-view matrix and view depth, checked against float32's range. A
   * shape standing still under a camera standing still gets last frame's objects: no
   * allocation and no checks per draw (the engine hands out the same world matrix).
   */
  private placed(placements: PlacedInView[], shape: Shape, world: mat4, view: ReadonlyMat4): PlacedInView {
    for (const p of placements) if (p.world === world && p.view === view) return p;
    const modelView = mat4.multiply(new Float64Array(16), view, world);
    if (!fitsFloat32(modelView)) {
      throw new InvalidValueError(
        this.view.camera.label(),
        'position',
        `is so far from ${shape.label()} that its camera-relative transform reaches ${largestMagnitude(modelView)}, beyond float32 (±3.4e38)`,
      );
    }
    const { min, max } = shape.bounds;
    const corner = this.corner;
    for (const bound of [min, max]) {
      vec3.transformMat4(corner, bound, modelView);
      if (!fitsFloat32(corner)) {
        throw new InvalidValueError(
          shape.label(),
          'geometry',
          `reaches ${largestMagnitude(corner)} in view space under its transform, beyond float32 (±3.4e38)`,
        );
      }
    }
    const centre = vec3.transformMat4(corner, vec3.lerp(corner, min as vec3, max as vec3, 0.5), modelView);
    const placed = { world, view, modelView, float32: rounded(modelView), viewDepth: centre[2]!, item: undefined };
    // A few views per shape (the camera, a mirror's, a cube's faces…): the oldest makes room.
    if (placements.length >= PLACEMENTS_KEPT) placements.shift();
    placements.push(placed);
    return placed;
  }

  private lights(active: readonly ActiveAttribute[]): readonly ViewLight[] {
    // Neighbouring shapes mostly stand under the same lights: no key to build for them.
    const last = this.lastLights;
    if (last && sameEntries(last.active, active)) return last.resolved;
    // Keyed by the engine's entries, not the lights: one light reached under two
    // transforms (a shared subgraph) is two entries with two frames.
    const key = active.map((a) => this.serial(a)).join(',');
    let resolved = this.lightSets.get(key);
    if (!resolved) {
      resolved = active.map((a) => {
        const light = a.attribute as Light;
        return viewLight(light, this.inspection.lightFrame(light, a.worldMatrix), this.view.view);
      });
      this.lightSets.set(key, resolved);
    }
    this.lastLights = { active, resolved };
    return resolved;
  }

  private serial(entry: ActiveAttribute): number {
    let n = this.serials.get(entry);
    if (n === undefined) this.serials.set(entry, (n = this.serials.size));
    return n;
  }
}

/** A shape instance placed in one view. */
export interface PlacedInView {
  /** Object → world, the engine's object. */
  readonly world: ReadonlyMat4;
  /** The view matrix, one of `recentViews`. */
  readonly view: ReadonlyMat4;
  /** Object → view, float64. */
  readonly modelView: mat4;
  /** The model-view and normal matrices rounded to float32, as the standard program takes them. */
  readonly float32: RoundedMatrices;
  /** View-space depth of the bounds' centre. */
  readonly viewDepth: number;
  /** The last draw item made of this placement (see `DrawItemCollector.collectInstance`). */
  item?: DrawItem;
}

/** A model-view matrix and its normal matrix, rounded to float32 once per placement. */
export interface RoundedMatrices {
  /** The model-view matrix. */
  readonly modelView: Float32Array;
  /** Inverse transpose of its upper 3×3; the identity where it is singular (a zero scale). */
  readonly normalMatrix: Float32Array;
  /** Whether the matrix mirrors (negative determinant), which flips the winding of front faces. */
  readonly mirrored: boolean;
}

const identity3 = new Float64Array([1, 0, 0, 0, 1, 0, 0, 0, 1]);

function rounded(modelView: mat4): RoundedMatrices {
  const normal = new Float64Array(9);
  return {
    modelView: new Float32Array(modelView),
    normalMatrix: new Float32Array(mat3.normalFromMat4(normal as unknown as mat3, modelView) ? normal : identity3),
    mirrored: mat4.determinant(modelView) < 0,
  };
}

/** The last placements of `shape` in views, shared by its instances. */
function placementsOf(shape: Shape): PlacedInView[] {
  let placements = placedInViews.get(shape);
  if (!placements) placedInViews.set(shape, (placements = []));
  return placements;
}

/** Each shape's last placements in a view (see `DrawItemCollector.placed`). */
const placedInViews = new WeakMap<Shape, PlacedInView[]>();
const PLACEMENTS_KEPT = 8;
/** The view matrices of the last collectors, never written: a placement's view is one of these (or was). */
const recentViews: ReadonlyMat4[] = [];
const VIEWS_KEPT = 16;

/**
 * What drawing a shape instance needs of the traversal's state, without the view: a
 * traversal that draws with no technique looking at single shapes can be recorded as
 * a list of these and replayed while the scene stands still (`TraversalRecorder`).
 */
export interface RecordedShape {
  /** The shape. */
  readonly shape: Shape;
  /** Object → world, float64 (the engine's object, never written). */
  readonly worldMatrix: mat4;
  /** The material in effect (a default one where none is). */
  readonly material: Material;
  /** The texture in effect, or null. */
  readonly texture: Texture | null;
  /** The engine's light entries in effect. */
  readonly lights: readonly ActiveAttribute[];
  /** The surface-shading attributes in effect, outermost first. */
  readonly shading: readonly Attribute[];
  /** Lights whose shadow the shape receives. */
  readonly shadowedBy: readonly Light[];
  /** The shape's last placements in views (a replayed instance finds them without a lookup). */
  readonly placements: PlacedInView[];
}

/** `shape` with the engine's current state. */
export function recordedShape(shape: Shape, engine: Engine): RecordedShape {
  return {
    shape,
    // The engine's world matrices are never written after they are made: the instance keeps the object.
    worldMatrix: engine.worldMatrix as mat4,
    material: (engine.mono('material')?.attribute as Material | undefined) ?? defaultMaterial,
    texture: (engine.mono('texture')?.attribute as Texture | undefined) ?? null,
    lights: engine.poly('light'),
    shading: attributesOf(engine.monoStack('surface-shader')),
    shadowedBy: lightsOf(engine.poly('shadowed')),
    placements: placementsOf(shape),
  };
}

function sameEntries(a: readonly ActiveAttribute[], b: readonly ActiveAttribute[]): boolean {
  if (a.length !== b.length) return false;
  for (let i = 0; i < a.length; i++) if (a[i] !== b[i]) return false;
  return true;
}

const noAttributes: readonly Attribute[] = [];
const noLights: readonly Light[] = [];

// Most shapes have no surface shading and receive no shadow: they share one empty list.
function attributesOf(active: readonly ActiveAttribute[]): readonly Attribute[] {
  return active.length === 0 ? noAttributes : active.map((a) => a.attribute);
}

function lightsOf(shadowed: readonly ActiveAttribute[]): readonly Light[] {
  return shadowed.length === 0 ? noLights : shadowed.map((a) => (a.attribute as ShadowRole).light);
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
