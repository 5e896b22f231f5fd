/**
 * glTF cameras and KHR_lights_punctual lights as effectgraph cameras and lights. A
 * glTF camera or light looks down its node's −Z with +Y up. effectgraph cameras are
 * not nodes, so a camera is placed in the world once; a light stands where the
 * importer puts it and takes its frame from its node's Transform as a beacon.
 */
import type { Camera as GLTFCameraDef } from '@gltf-transform/core';
import { vec3, type ReadonlyMat4 } from 'gl-matrix';
import { OrthographicCamera, PerspectiveCamera, type Camera } from './camera.js';
import { linearToSrgb, type Color3 } from './color.js';
import { SceneError } from './errors.js';
import { GLTFImportError } from './gltf-errors.js';
import { isObject, subjectOf, type Json } from './gltf-file.js';
import type { Group } from './group.js';
import { DirectionalLight, PointLight, SpotLight, type PlacedLight } from './light.js';
import type { Transform } from './transform.js';

/** A glTF camera, placed where its node puts it in the imported scene. */
export interface GLTFCamera {
  /** The glTF camera's name, else its node's. */
  readonly name: string;
  /** Placed in world space; effectgraph cameras are not nodes, so it does not follow later changes of the node. */
  readonly camera: Camera;
  /** The file's width / height, if it gives one (the renderer uses the viewport's). */
  readonly aspectRatio: number | undefined;
  /** The group of the node that holds it. */
  readonly node: Group;
}

/** A camera without zfar gets this many times its znear (effectgraph cameras have a far plane; depth precision keeps it cheap). */
const DEFAULT_FAR_RATIO = 1e6;

/** The camera `camera` of the node `nodeName` whose world matrix is `world`. */
export function placeCamera(
  camera: GLTFCameraDef,
  nodeName: string,
  world: ReadonlyMat4,
  node: Group,
  subject: string,
): GLTFCamera {
  const name = camera.getName() || nodeName;
  // A glTF camera looks down its node's −Z with +Y up.
  const position = vec3.transformMat4(vec3.create(), [0, 0, 0], world);
  const target = vec3.transformMat4(vec3.create(), [0, 0, -1], world);
  const upPoint = vec3.transformMat4(vec3.create(), [0, 1, 0], world);
  const up = vec3.subtract(vec3.create(), upPoint, position);
  const near = camera.getZNear();
  const far = camera.getType() === 'perspective' ? (camera.getZFar() ?? near * DEFAULT_FAR_RATIO) : camera.getZFar();
  const placement = {
    name,
    position: [...position] as [number, number, number],
    target: [...target] as [number, number, number],
    up: [...up] as [number, number, number],
    near,
    far,
  };
  try {
    if (camera.getType() === 'orthographic') {
      const x = camera.getXMag(),
        y = camera.getYMag();
      return {
        name,
        camera: new OrthographicCamera({ ...placement, left: -x, right: x, bottom: -y, top: y }),
        aspectRatio: x / y,
        node,
      };
    }
    return {
      name,
      camera: new PerspectiveCamera({ ...placement, fovY: camera.getYFov() }),
      aspectRatio: camera.getAspectRatio() ?? undefined,
      node,
    };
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
