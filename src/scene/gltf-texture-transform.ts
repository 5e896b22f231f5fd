/**
 * KHR_texture_transform: an offset, rotation and scale of a texture's uvs. effectgraph
 * meshes carry one uv set, so the transform of a material's textures is applied to the
 * mesh's uvs at import — exact, since the transform is affine and uvs are interpolated
 * linearly. Textures of one material with different transforms cannot all be placed
 * that way; the mapper warns about those.
 */
import { GLTFImportError } from './gltf-errors.js';

/** A texture reference's JSON, for its extensions. */
interface TextureInfoJson {
  readonly extensions?: Readonly<Record<string, unknown>>;
}

/** A texture reference's uv transform, with the extension's defaults filled in. */
export interface UvTransform {
  readonly offset: readonly [number, number];
  /** Radians; the uvs turn counter-clockwise, the image clockwise. */
  readonly rotation: number;
  readonly scale: readonly [number, number];
  /** The uv set it reads instead of the texture reference's `texCoord`, if given. */
  readonly texCoord: number | undefined;
}

/** The transform of a texture reference, or undefined without the extension. Throws naming the slot on bad values. */
export function readTextureTransform(raw: TextureInfoJson | undefined, subject: string): UvTransform | undefined {
  const ext = raw?.extensions?.KHR_texture_transform;
  if (ext === undefined) return undefined;
  const bad = (what: string) =>
    new GLTFImportError(subject, `KHR_texture_transform ${what}; see the extension's schema`);
  if (typeof ext !== 'object' || ext === null) throw bad('is not an object');
  const { offset, rotation, scale, texCoord } = ext as Record<string, unknown>;
  const pair = (value: unknown, name: string, fallback: [number, number]): [number, number] => {
    if (value === undefined) return fallback;
    if (!Array.isArray(value) || value.length !== 2 || !value.every((x) => typeof x === 'number' && Number.isFinite(x)))
      throw bad(`${name} is ${JSON.stringify(value)}, not two finite numbers`);
    return [value[0] as number, value[1] as number];
  };
  if (rotation !== undefined && !(typeof rotation === 'number' && Number.isFinite(rotation)))
    throw bad(`rotation is ${JSON.stringify(rotation)}, not a finite number`);
  if (texCoord !== undefined && !(Number.isInteger(texCoord) && (texCoord as number) >= 0))
    throw bad(`texCoord is ${JSON.stringify(texCoord)}, not an index`);
  return {
    offset: pair(offset, 'offset', [0, 0]),
    rotation: (rotation as number | undefined) ?? 0,
    scale: pair(scale, 'scale', [1, 1]),
    texCoord: texCoord as number | undefined,
  };
}

/** A key that is equal exactly for equal transforms (absent = identity). */
export function uvTransformKey(t: UvTransform | undefined): string {
  if (!t) return '';
  return `${t.offset.join(',')}/${t.rotation}/${t.scale.join(',')}`;
}

/**
 * Applies `t` in place to uvs in glTF's layout (v down the image): translation ×
 * rotation × scale, with the rotation that turns the extension's worked example —
 * offset (0, 1), rotation π/2, scale ½ — onto the image's lower-left quadrant.
 */
export function applyUvTransform(uvs: Float32Array, t: UvTransform): void {
  const cos = Math.cos(t.rotation);
  const sin = Math.sin(t.rotation);
  const [ox, oy] = t.offset;
  const [sx, sy] = t.scale;
  for (let i = 0; i < uvs.length; i += 2) {
    const u = uvs[i]! * sx;
    const v = uvs[i + 1]! * sy;
    uvs[i] = ox + cos * u + sin * v;
    uvs[i + 1] = oy - sin * u + cos * v;
  }
}

/**
 * `t` as a points mesh's `spriteUvTransform`: the uvs of a point's square (x right, y up),
 * which shows the image upright untransformed — glTF uv (x, 1 − y) — transformed by `t`
 * and turned into effectgraph's v-up uvs. Affine, so three corners give it exactly.
 */
export function spriteUvTransform(t: UvTransform): number[] {
  // The corners (0, 0), (1, 0), (0, 1) of the square, in glTF's v-down layout.
  const corners = new Float32Array([0, 1, 1, 1, 0, 0]);
  applyUvTransform(corners, t);
  const [u0, v0, u1, v1, u2, v2] = Array.from(corners, (c, i) => (i % 2 === 0 ? c : 1 - c)) as [
    number,
    number,
    number,
    number,
    number,
    number,
  ];
  return [u1 - u0, v1 - v0, u2 - u0, v2 - v0, u0, v0];
}
