/**
 * Pre-inspection: one traversal before the passes that finds where every
 * node instance is in the world, which lights there are and where they stand
 * (resolving beacons), and the world bounds of every shape instance.
 */
import { mat4, vec3, type ReadonlyMat4, type ReadonlyVec3 } from 'gl-matrix';
import { BeaconError } from '../../scene/errors.js';
import { matrix64 } from '../../scene/transform.js';
import { DirectionalLight, Light, PlacedLight, PointLight, SpotLight } from '../../scene/light.js';
import type { Bounds } from '../../scene/mesh.js';
import type { SceneNode } from '../../scene/node.js';
import type { Shape } from '../../scene/shape.js';
import { Engine, type TraversalVisitor } from './engine.js';

/** One place where a shape is reached. */
export interface ShapeInstance {
  /** The shape. */
  readonly shape: Shape;
  /** Its object → world, float64. */
  readonly worldMatrix: ReadonlyMat4;
  /** World-space axis-aligned bounds of this instance. */
  readonly bounds: Bounds;
  /** Nodes from the root to the shape. */
  readonly path: readonly SceneNode[];
}

/** One place where a light is reached. */
export interface LightInstance {
  /** The light. */
  readonly light: Light;
  /** The transform where the light stands: its scope. */
  readonly worldMatrix: ReadonlyMat4;
  /** The frame its position and direction are in: the beacon's world matrix, or `worldMatrix`. */
  readonly frame: ReadonlyMat4;
  /** World position of point and spot lights. */
  readonly worldPosition: ReadonlyVec3 | undefined;
  /** World direction (unit) of directional and spot lights. */
  readonly worldDirection: ReadonlyVec3 | undefined;
  /** Nodes from the root to the light. */
  readonly path: readonly SceneNode[];
}

/** What `inspect` found. */
export class Inspection {
  /**
   * World matrices of every node, one per instance (a shared subgraph gives several).
   * A Transform's entry includes its own matrix: it is the frame the Transform
   * establishes, which is what a beacon on it means.
   */
  readonly worldMatrices: ReadonlyMap<SceneNode, readonly ReadonlyMat4[]>;
  /** Light instances in traversal order. */
  readonly lights: readonly LightInstance[];
  /** Shape instances in traversal order. */
  readonly shapes: readonly ShapeInstance[];
  /** Union of the shapes' world bounds; undefined when there are none. */
  readonly bounds: Bounds | undefined;

  constructor(
    worldMatrices: ReadonlyMap<SceneNode, readonly ReadonlyMat4[]>,
    lights: readonly LightInstance[],
    shapes: readonly ShapeInstance[],
  ) {
    this.worldMatrices = worldMatrices;
    this.lights = lights;
    this.shapes = shapes;
    this.bounds = shapes.length === 0 ? undefined : union(shapes.map((s) => s.bounds));
  }

  /** The world frame of a light's beacon, if it has one that was inspected. */
  beaconFrame(light: Light): ReadonlyMat4 | undefined {
    const beacon = light instanceof PlacedLight ? light.beacon : undefined;
    return beacon ? this.worldMatrices.get(beacon)?.[0] : undefined;
  }

  /** The frame a light's position and direction are in, for a light met where `where` is current. */
  lightFrame(light: Light, where: ReadonlyMat4): mat4 {
    return mat4.copy(matrix64(), this.beaconFrame(light) ?? where);
  }
}

/**
 * Inspects the graph below `root`. Throws `BeaconError` if a light's beacon is not
 * reached exactly once, since its frame would then be missing or ambiguous. `also`
 * runs in the same traversal, so a caller's own pre-inspection costs no second one.
 */
export function inspect(root: SceneNode, also: Pick<TraversalVisitor, 'leave' | 'shape'> = {}): Inspection {
  const worldMatrices = new Map<SceneNode, ReadonlyMat4[]>();
  const reached: { light: Light; worldMatrix: ReadonlyMat4; path: readonly SceneNode[] }[] = [];
  const shapes: ShapeInstance[] = [];
  new Engine().traverse(root, {
    // Recorded on leave, when a Transform's own matrix is already applied.
    leave(node, engine) {
      const list = worldMatrices.get(node);
      if (list) list.push(engine.worldMatrix);
      else worldMatrices.set(node, [engine.worldMatrix]);
      if (node instanceof Light) reached.push({ light: node, worldMatrix: engine.worldMatrix, path: engine.path });
      also.leave?.(node, engine);
    },
    shape(shape, engine) {
      const worldMatrix = engine.worldMatrix;
      shapes.push({
        shape,
        worldMatrix,
        bounds: transformBounds(shape.bounds, worldMatrix),
        path: engine.path,
      });
      also.shape?.(shape, engine);
    },
  });
  const lights = reached.map(({ light, worldMatrix, path }): LightInstance => {
    const frame =
      light instanceof PlacedLight && light.beacon ? beaconFrame(light, light.beacon, worldMatrices) : worldMatrix;
    const position = light instanceof PointLight ? vec3.transformMat4(vec3.create(), light.position, frame) : undefined;
    const direction =
      light instanceof DirectionalLight || light instanceof SpotLight
        ? transformDirection(light.direction, frame)
        : undefined;
    return { light, worldMatrix, frame, worldPosition: position, worldDirection: direction, path };
  });
  return new Inspection(worldMatrices, lights, shapes);
}

function beaconFrame(
  light: Light,
  beacon: SceneNode,
  worldMatrices: ReadonlyMap<SceneNode, readonly ReadonlyMat4[]>,
): ReadonlyMat4 {
  const frames = worldMatrices.get(beacon) ?? [];
  if (frames.length !== 1) {
    const how =
      frames.length === 0
        ? 'which is not reached (not in the scene, or under an inactive Switch child)'
        : `which is reached ${frames.length} times (it is in a shared subgraph)`;
    throw new BeaconError(
      `${light.label()} takes its position from beacon ${beacon.label()}, ${how}; a beacon must be reached exactly once`,
    );
  }
  return frames[0]!;
}

function transformDirection(direction: ReadonlyVec3, m: ReadonlyMat4): vec3 {
  const out = vec3.fromValues(
    m[0] * direction[0] + m[4] * direction[1] + m[8] * direction[2],
    m[1] * direction[0] + m[5] * direction[1] + m[9] * direction[2],
    m[2] * direction[0] + m[6] * direction[1] + m[10] * direction[2],
  );
  return vec3.normalize(out, out);
}

/** The axis-aligned box around the eight transformed corners. */
export function transformBounds(bounds: Bounds, m: ReadonlyMat4): Bounds {
  const min = vec3.fromValues(Infinity, Infinity, Infinity);
  const max = vec3.fromValues(-Infinity, -Infinity, -Infinity);
  const corner = vec3.create();
  for (let i = 0; i < 8; i++) {
    vec3.set(
      corner,
      i & 1 ? bounds.max[0] : bounds.min[0],
      i & 2 ? bounds.max[1] : bounds.min[1],
      i & 4 ? bounds.max[2] : bounds.min[2],
    );
    vec3.transformMat4(corner, corner, m);
    vec3.min(min, min, corner);
    vec3.max(max, max, corner);
  }
  return { min, max };
}

function union(list: readonly Bounds[]): Bounds {
  const min = vec3.clone(list[0]!.min),
    max = vec3.clone(list[0]!.max);
  for (const b of list) {
    vec3.min(min, min, b.min);
    vec3.max(max, max, b.max);
  }
  return { min, max };
}
