/**
 * glTF cameras and KHR_lights_punctual lights as effectgraph cameras and lights. A
 * glTF camera or light looks down its node's −Z with +Y up. effectgraph cameras are
 * not nodes, so a camera is placed in the world at import and again by `follow()`,
 * which reads the Transforms from the root to its node; a light stands where the
 * importer puts it and takes its frame from its node's Transform as a beacon.
 */
import type { Camera as GLTFCameraDef } from '@gltf-transform/core';
import { mat4, vec3, type ReadonlyMat4 } from 'gl-matrix';
import { OrthographicCamera, PerspectiveCamera, type Camera } from './camera.js';
import { linearToSrgb, type Color3 } from './color.js';
import { SceneError } from './errors.js';
import { GLTFImportError } from './gltf-errors.js';
import { isObject, subjectOf, type Json } from './gltf-file.js';
import type { Group } from './group.js';
import { DirectionalLight, PointLight, SpotLight, type PlacedLight } from './light.js';
import { matrix64, type Transform } from './transform.js';
import type { Vector3 } from './validation.js';

/** A glTF camera, placed where its node puts it in the imported scene. */
export interface GLTFCamera {
  /** The glTF camera's name, else its node's. */
  readonly name: string;
  /**
   * Placed in world space where its node stood at import. effectgraph cameras are not
   * nodes: after an animation (or the application) moves the node or an ancestor, call
   * `follow()` to place it again.
   */
  readonly camera: Camera;
  /** The file's width / height, if it gives one (the renderer uses the viewport's). */
  readonly aspectRatio: number | undefined;
  /** The group of the node that holds it. */
  readonly node: Group;
  /**
   * Places `camera` where its node stands now, from the matrices of the Transforms from
   * the imported root down to the node (call it after `AnimationPlayer.update`).
   * Returns whether the camera moved. Throws `InvalidValueError` naming the camera
   * when the node's matrix leaves no view direction (a scale of 0 along its −Z or +Y).
   */
  follow(): boolean;
}

/** A camera without zfar gets this many times its znear (effectgraph cameras have a far plane; depth precision keeps it cheap). */
const DEFAULT_FAR_RATIO = 1e6;

/** Where a camera whose node has the world matrix `world` stands, looks and has its up. */
function viewOf(world: ReadonlyMat4): { position: Vector3; target: Vector3; up: Vector3 } {
  // A glTF camera looks down its node's −Z with +Y up.
  const position = vec3.transformMat4(vec3.create(), [0, 0, 0], world);
  const target = vec3.transformMat4(vec3.create(), [0, 0, -1], world);
  const upPoint = vec3.transformMat4(vec3.create(), [0, 1, 0], world);
  const up = vec3.subtract(vec3.create(), upPoint, position);
  return {
    position: [position[0], position[1], position[2]],
    target: [target[0], target[1], target[2]],
    up: [up[0], up[1], up[2]],
  };
}

/**
 * The camera `camera` of the node `nodeName` whose world matrix is `world`; `chain` is
 * the Transforms from the imported root down to that node, whose product is `world`.
 */
export function placeCamera(
  camera: GLTFCameraDef,
  nodeName: string,
  world: ReadonlyMat4,
  chain: readonly Transform[],
  node: Group,
  subject: string,
): GLTFCamera {
  const name = camera.getName() || nodeName;
  const { position, target, up } = viewOf(world);
  const near = camera.getZNear();
  const far = camera.getType() === 'perspective' ? (camera.getZFar() ?? near * DEFAULT_FAR_RATIO) : camera.getZFar();
  const placement = { name, position, target, up, near, far };
  const followed = (made: Camera, aspectRatio: number | undefined): GLTFCamera => {
    const world = matrix64();
    return {
      name,
      camera: made,
      aspectRatio,
      node,
      follow() {
        mat4.identity(world);
        for (const transform of chain) mat4.multiply(world, world, transform.matrix);
        const version = made.version;
        const view = viewOf(world);
        made.setView(view.position, view.target, view.up);
        return made.version !== version;
      },
    };
  };
  try {
    if (camera.getType() === 'orthographic') {
      const x = camera.getXMag(),
        y = camera.getYMag();
      return followed(new OrthographicCamera({ ...placement, left: -x, right: x, bottom: -y, top: y }), x / y);
    }
    return followed(
      new PerspectiveCamera({ ...placement, fovY: camera.getYFov() }),
      camera.getAspectRatio() ?? undefined,
    );
  } catch (error) {
    if (error instanceof SceneError) throw new GLTFImportError(`${subject} camera`, error.message);
    throw error;
  }
}

/** One entry of the file's KHR_lights_punctual lights, and how messages name it. */
export interface LightDefinition {
  readonly json: Json;
  readonly subject: string;
}

/** The file's KHR_lights_punctual lights (none when it has no such extension). */
export function readLightDefinitions(json: Json): LightDefinition[] {
  const ext = isObject(json.extensions) ? json.extensions.KHR_lights_punctual : undefined;
  const defs = isObject(ext) && Array.isArray(ext.lights) ? ext.lights : [];
  return defs.map((def, i) => ({
    json: isObject(def) ? def : {},
    subject: `extension "KHR_lights_punctual" ${subjectOf('lights', i, isObject(def) ? def.name : undefined)}`,
  }));
}

/** A KHR_lights_punctual light: it shines down its node's −Z, which `beacon` supplies. */
export function makeLight(def: Json, subject: string, nodeName: string, beacon: Transform): PlacedLight {
  const name = typeof def.name === 'string' && def.name ? def.name : nodeName;
  const rgb = Array.isArray(def.color) ? def.color : [1, 1, 1];
  const color = rgb.map((c) => linearToSrgb(Math.min(1, Math.max(0, Number(c))))) as unknown as Color3;
  const intensity = def.intensity ?? 1;
  const range = def.range ?? 0;
  try {
    switch (def.type) {
      case 'directional':
        return new DirectionalLight({ name, color, intensity: intensity as number, direction: [0, 0, -1], beacon });
      case 'point':
        return new PointLight({ name, color, intensity: intensity as number, range: range as number, beacon });
      case 'spot': {
        const spot = isObject(def.spot) ? def.spot : {};
        const outer = Math.min(Number(spot.outerConeAngle ?? Math.PI / 4), Math.PI / 2 - 1e-6);
        const inner = Math.min(Number(spot.innerConeAngle ?? 0), outer);
        return new SpotLight({
          name,
          color,
          intensity: intensity as number,
          range: range as number,
          beacon,
          direction: [0, 0, -1],
          angle: outer,
          penumbra: outer > 0 ? (outer - inner) / outer : 0,
        });
      }
      default:
        throw new GLTFImportError(
          subject,
          `has type ${JSON.stringify(def.type)}; expected "directional", "point" or "spot"`,
        );
    }
  } catch (error) {
    if (error instanceof SceneError && !(error instanceof GLTFImportError))
      throw new GLTFImportError(subject, error.message);
    throw error;
  }
}
