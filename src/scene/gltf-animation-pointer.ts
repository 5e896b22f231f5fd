/**
 * KHR_animation_pointer: an animation channel that names its target by a JSON pointer
 * into the file. Node pointers (translation, rotation, scale, weights) become the
 * channels a plain glTF channel gives; material factors and KHR_lights_punctual colours
 * and intensities become value channels that write the imported `Material`,
 * `PBRShading` or light through its setters, converted as the import converts them
 * (colours to sRGB, factors clamped to [0, 1]); a camera's field of view, clip
 * distances and magnifications write the imported cameras. Other pointers are left out
 * with a warning that names them.
 */
import type { Document, Material as GLTFMaterial } from '@gltf-transform/core';
import { type AnimatedValue, propertyValue } from './animation-clip.js';
import { type OrthographicCamera, PerspectiveCamera } from './camera.js';
import { linearToSrgb, srgbToLinear } from './color.js';
import type { GLTFCamera } from './gltf-cameras-lights.js';
import { type GLTFMaterialMapper, hasTranslucentTexels, TEXTURE_ALPHA_ONLY } from './gltf-materials.js';
import type { PlacedLight } from './light.js';
import { Material } from './material.js';
import { PBRShading } from './pbr-shading.js';
import { Texture, type TexturePixels } from './texture.js';

/** What a pointer names: a node's property, values to write, or nothing the import animates (with the reason). */
export type PointerTarget =
  | { readonly kind: 'node'; readonly node: number; readonly path: 'translation' | 'rotation' | 'scale' | 'weights' }
  | { readonly kind: 'values'; readonly values: readonly AnimatedValue[]; readonly note?: string }
  | { readonly kind: 'skip'; readonly why: string };

/** What the import made, for resolving pointers. */
export interface PointerScene {
  readonly document: Document;
  readonly materials: GLTFMaterialMapper;
  /** The lights made of each KHR_lights_punctual light, by its index. */
  readonly lights: ReadonlyMap<number, readonly PlacedLight[]>;
  /** The cameras made of each glTF camera (one per node that holds it), by its index. */
  readonly cameras: ReadonlyMap<number, readonly GLTFCamera[]>;
}

const NODE = /^\/nodes\/(\d+)\/(translation|rotation|scale|weights)$/;
const MATERIAL =
  /^\/materials\/(\d+)\/(pbrMetallicRoughness\/baseColorFactor|pbrMetallicRoughness\/metallicFactor|pbrMetallicRoughness\/roughnessFactor|emissiveFactor|extensions\/KHR_materials_emissive_strength\/emissiveStrength)$/;
const LIGHT = /^\/extensions\/KHR_lights_punctual\/lights\/(\d+)\/(color|intensity)$/;
const CAMERA = /^\/cameras\/(\d+)\/(perspective|orthographic)\/(yfov|znear|zfar|xmag|ymag|aspectRatio)$/;

const clamp01 = (x: number): number => Math.min(1, Math.max(0, x));
const srgb = (v: Float64Array, i: number): number => linearToSrgb(clamp01(v[i]!));

/** What `pointer` names in the imported scene. */
export function resolvePointer(pointer: string, scene: PointerScene): PointerTarget {
  const node = NODE.exec(pointer);
  if (node) return { kind: 'node', node: Number(node[1]), path: node[2] as 'translation' };
  const material = MATERIAL.exec(pointer);
  if (material) return materialValues(Number(material[1]), material[2]!, scene);
  const light = LIGHT.exec(pointer);
  if (light) {
    const made = scene.lights.get(Number(light[1])) ?? [];
    if (made.length === 0) return { kind: 'skip', why: 'the pointed-to light is on no node of the imported scene' };
    return {
      kind: 'values',
      values: made.map((l) =>
        light[2] === 'intensity'
          ? propertyValue(l, 'intensity')
          : colorValue(`${l.label()}.color`, 3, l.color.map(srgbToLinear), (v) => {
              l.color = [srgb(v, 0), srgb(v, 1), srgb(v, 2)];
            }),
      ),
    };
  }
  const camera = CAMERA.exec(pointer);
  if (camera) return cameraValues(Number(camera[1]), camera[2]!, camera[3]!, scene);
  return {
    kind: 'skip',
    why: `its pointer ${JSON.stringify(pointer)} names a property the import does not animate (it animates node translation, rotation, scale and weights; material baseColorFactor, emissiveFactor, metallicFactor, roughnessFactor and emissiveStrength; KHR_lights_punctual color and intensity; camera yfov, znear, zfar, xmag and ymag)`,
  };
}

/** The nearest clip distance the cameras accept above 0, and the gap kept between near and far. */
const MIN_NEAR = 1e-20;
const CLIP_GAP = 1 + 1e-6;

function cameraValues(index: number, type: string, property: string, scene: PointerScene): PointerTarget {
  const made = scene.cameras.get(index) ?? [];
  if (made.length === 0) return { kind: 'skip', why: 'the pointed-to camera is on no node of the imported scene' };
  const perspective = made[0]!.camera instanceof PerspectiveCamera;
  if (perspective !== (type === 'perspective'))
    return { kind: 'skip', why: `its pointer names the ${type} fields of a camera that is not ${type}` };
  if (property === 'aspectRatio')
    return { kind: 'skip', why: "a camera's aspectRatio is not animated: the renderer takes the viewport's" };
  if (!perspective && property === 'yfov') return { kind: 'skip', why: 'an orthographic camera has no yfov' };
  if (perspective && (property === 'xmag' || property === 'ymag'))
    return { kind: 'skip', why: `a perspective camera has no ${property}` };
  const values = made.map(({ camera }): AnimatedValue => {
    const label = `${camera.label()}.${property}`;
    switch (property) {
      case 'yfov': {
        const lens = camera as PerspectiveCamera;
        // Clamped into the open range the camera takes, as factors are clamped to theirs.
        return scalar(label, lens.fovY, (x) => {
          lens.fovY = Math.min(Math.PI - 1e-6, Math.max(1e-6, x));
        });
      }
      case 'znear':
        // Far stays (a camera the file gave no zfar got 10⁶ × its first znear), pushed out only past near.
        return scalar(label, camera.near, (x) => {
          const near = Math.max(MIN_NEAR, x);
          camera.setClipRange(near, Math.max(camera.far, near * CLIP_GAP));
        });
      case 'zfar':
        return scalar(label, camera.far, (x) => camera.setClipRange(camera.near, Math.max(x, camera.near * CLIP_GAP)));
      default: {
        const box = camera as OrthographicCamera;
        const x = property === 'xmag';
        return scalar(label, x ? box.right : box.top, (v) => {
          const m = Math.max(Math.abs(v), MIN_NEAR);
          if (x) box.setVolume(-m, m, box.bottom, box.top);
          else box.setVolume(box.left, box.right, -m, m);
        });
      }
    }
  });
  return { kind: 'values', values };
}

/** One number, read as it stood at import and written by `write`. */
function scalar(label: string, rest: number, write: (x: number) => void): AnimatedValue {
  return { label, components: 1, read: () => [rest], write: (v) => write(v[0]!) };
}

function materialValues(index: number, property: string, scene: PointerScene): PointerTarget {
  const gltf: GLTFMaterial | undefined = scene.document.getRoot().listMaterials()[index];
  if (!gltf) return { kind: 'skip', why: 'the pointed-to material does not exist' };
  if (scene.materials.shading !== 'pbr')
    return { kind: 'skip', why: "material pointers are imported under materials: 'pbr' only" };
  const made = scene.materials.madeFor(gltf);
  if (made.length === 0) return { kind: 'skip', why: 'the pointed-to material is used by no imported shape' };
  const values: AnimatedValue[] = [];
  for (const attributes of made) {
    const material = attributes.find((a): a is Material => a instanceof Material)!;
    const shading = attributes.find((a): a is PBRShading => a instanceof PBRShading)!;
    switch (property) {
      case 'pbrMetallicRoughness/baseColorFactor': {
        // Alpha drives the material's alpha only in BLEND mode (MASK bakes its cutoff into the texture, OPAQUE has none),
        // kept just under 1 over a texture with translucent texels, as the import keeps a static factor of 1.
        const blend = gltf.getAlphaMode() === 'BLEND';
        const texture = attributes.find((a): a is Texture => a instanceof Texture);
        const cap = texture && hasTranslucentTexels(texture.source as TexturePixels) ? TEXTURE_ALPHA_ONLY : 1;
        values.push(
          colorValue(`${material.label()}.diffuse`, 4, gltf.getBaseColorFactor(), (v) => {
            material.diffuse = [srgb(v, 0), srgb(v, 1), srgb(v, 2)];
            if (blend) material.alpha = Math.min(cap, clamp01(v[3]!));
          }),
        );
        break;
      }
      case 'emissiveFactor':
        values.push(
          colorValue(`${material.label()}.emissive`, 3, gltf.getEmissiveFactor(), (v) => {
            material.emissive = [srgb(v, 0), srgb(v, 1), srgb(v, 2)];
          }),
        );
        break;
      case 'pbrMetallicRoughness/metallicFactor':
        values.push(
          clampedValue(`${shading.label()}.metallic`, gltf.getMetallicFactor(), (x) => (shading.metallic = x)),
        );
        break;
      case 'pbrMetallicRoughness/roughnessFactor':
        values.push(
          clampedValue(`${shading.label()}.roughness`, gltf.getRoughnessFactor(), (x) => (shading.roughness = x)),
        );
        break;
      default:
        values.push(propertyValue(shading, 'emissiveStrength'));
    }
  }
  const mode = gltf.getAlphaMode();
  return property === 'pbrMetallicRoughness/baseColorFactor' && mode !== 'BLEND'
    ? {
        kind: 'values',
        values,
        note: `the alpha of its baseColorFactor is not animated: the material's alphaMode is ${mode}`,
      }
    : { kind: 'values', values };
}

/** A linear colour the file animates, kept linear between keys and written converted by `write`. */
function colorValue(
  label: string,
  components: number,
  rest: readonly number[],
  write: (value: Float64Array) => void,
): AnimatedValue {
  const start = rest.slice(0, components);
  return { label, components, read: () => start, write };
}

/** A factor in [0, 1]: the file's values between keys, clamped as the import clamps it. */
function clampedValue(label: string, rest: number, write: (x: number) => void): AnimatedValue {
  return scalar(label, rest, (x) => write(clamp01(x)));
}
