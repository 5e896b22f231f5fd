/**
 * The StandardShader: the local technique every shape gets when no other
 * shader is responsible for it, or where the responsible one does not apply. It draws full-shading passes (all lights in effect,
 * ambient and emissive) and single-light passes (one light's contribution only, to
 * be added onto the frame), with per-fragment Blinn-Phong.
 */
import { assertLightUniformsFit } from './light-uniform-limit.js';
import { mat3, mat4 } from 'gl-matrix';
import {
  composeStandardProgram,
  standardFeatureKey,
  type StandardFeatures,
  type SurfaceModel,
} from '../../shaders/standard-program.js';
import type { GpuProgram, UniformSlot, UniformValue } from '../../gl/program.js';
import type { DrawItem } from '../core/draw-item.js';
import type { DrawRecorder, PlainDraw, RecordingShader } from '../core/shape-drawing.js';
import type { ShadowMapLookup } from '../shadows/lookup.js';
import { inverseSquare, packLights, type LightUniforms, type ViewLight } from './light-uniforms.js';
import { type PassView, viewToWorldRotation } from '../core/pass-view.js';
import type { RenderResources } from '../resources/render-resources.js';
import { Shader } from './shader.js';
import { LineShader } from './line-shader.js';
import type { ShadingOptions } from './options.js';
import { drawMeshBuffers, INSTANCE_FLOATS, type RecordedMeshDraw, VertexStreams } from '../resources/mesh-buffers.js';
import type { GpuTexture } from '../../gl/texture.js';
import type { RenderStateChange } from '../../gl/render-state.js';
import type { Light } from '../../scene/light.js';
import { deformFeaturesOf } from '../resources/deformation-cache.js';
import type { Texture } from '../../scene/texture.js';
import type { Material } from '../../scene/material.js';
import { srgbToLinear, type Color3 } from '../../scene/color.js';

const noLight = new Float32Array(3);
const identity3 = new Float64Array([1, 0, 0, 0, 1, 0, 0, 0, 1]);

/** `color` decoded from sRGB into `out`: the material's linear colour without an array per draw. */
function linear3(out: Float64Array, color: Color3): Float64Array {
  out[0] = srgbToLinear(color[0]);
  out[1] = srgbToLinear(color[1]);
  out[2] = srgbToLinear(color[2]);
  return out;
}

const fragmentDepthCode = { none: 0, 'linear-in-w': 1, logarithmic: 2 } as const;
const lightingCode = { 'blinn-phong': 0, toon: 1, gooch: 2, hatching: 3 } as const;
const shadowMapCode = { none: 0, '2d': 1, cube: 2, soft: 3 } as const;
const reflectionCode = { none: 0, cube: 1, screen: 2, surface: 3, 'screen-srgb': 4 } as const;

/**
 * The features of a draw without merged shadows or a surface model as one number
 * (what {@link standardFeatureKey} spells out, digit by digit), or -1 where a light
 * count does not fit its digit. `flags` holds the boolean features as bits.
 */
function featureCode(
  counts: { readonly directional: number; readonly point: number; readonly spot: number },
  options: ShadingOptions,
  view: PassView,
  lighting: StandardFeatures['lighting'],
  reflection: StandardFeatures['reflection'],
  flags: number,
): number {
  if (counts.directional > 63 || counts.point > 63 || counts.spot > 63) return -1;
  let code = counts.directional;
  code = code * 64 + counts.point;
  code = code * 64 + counts.spot;
  code = code * 8 + (options.shadow?.tapsPerSide ?? 1);
  code = code * 4 + shadowMapCode[options.shadow?.kind ?? 'none'];
  code = code * 8 + reflectionCode[reflection];
  code = code * 4 + lightingCode[lighting];
  code = code * 4 + fragmentDepthCode[view.fragmentDepth];
  return code * 8192 + flags;
}

/** Whether a light, if it falls off with distance at all, falls off as plain 1/d². */
function falloffIsInverseSquare(light: ViewLight): boolean {
  return light.kind === 'point' || light.kind === 'spot' ? inverseSquare(light) : true;
}

/** A light of the item whose shadow lookup is merged into the full-shading program. */
interface ShadowedViewLight {
  readonly light: ViewLight;
  readonly lookup: ShadowMapLookup;
}

/** The suffixed light uniforms of merged light `j` (see shaders/chunks/shadowed-lights.ts). */
function shadowedLightUniforms({ light }: ShadowedViewLight, j: number): Record<string, UniformValue> {
  const values: Record<string, UniformValue> = { [`uShadowedColor_${j}`]: light.radiance };
  if (light.kind === 'directional' || light.kind === 'spot') values[`uShadowedDirection_${j}`] = light.direction;
  if (light.kind === 'point' || light.kind === 'spot') {
    values[`uShadowedPosition_${j}`] = light.position;
    values[`uShadowedFalloff_${j}`] = [light.range, light.decay];
  }
  if (light.kind === 'spot') values[`uShadowedCone_${j}`] = [light.cosOuter, light.cosInner];
  return values;
}

/** A draw's lights: those packed into the program's arrays, and the merged shadowed ones apart. */
interface LightSplit {
  readonly lights: LightUniforms;
  readonly packed: readonly ViewLight[];
  readonly shadowed: readonly ShadowedViewLight[];
}

const noShadowed: readonly ShadowedViewLight[] = [];

/** A material's colours decoded to linear light, with the sRGB arrays they were decoded from. */
interface LinearColors {
  readonly of: readonly [Color3, Color3, Color3];
  readonly diffuse: Float64Array;
  readonly specular: Float64Array;
  readonly emissive: Float64Array;
}

/** The per-draw uniforms of one standard program, found by name once. */
interface StandardSlots {
  readonly modelView: UniformSlot | undefined;
  readonly normalMatrix: UniformSlot | undefined;
  readonly projection: UniformSlot | undefined;
  readonly fragmentDepth: UniformSlot | undefined;
  readonly diffuse: UniformSlot | undefined;
  readonly specular: UniformSlot | undefined;
  readonly emissive: UniformSlot | undefined;
  readonly shininess: UniformSlot | undefined;
  readonly alpha: UniformSlot | undefined;
}

/** Each program's slots; shared by every StandardShader, as the programs are. */
const slotsOfPrograms = new WeakMap<GpuProgram, StandardSlots>();

function slotsOf(program: GpuProgram): StandardSlots {
  let slots = slotsOfPrograms.get(program);
  if (!slots) {
    slots = {
      modelView: program.uniform('uModelView'),
      normalMatrix: program.uniform('uNormalMatrix'),
      projection: program.uniform('uProjection'),
      fragmentDepth: program.uniform('uFragmentDepth'),
      diffuse: program.uniform('uDiffuse'),
      specular: program.uniform('uSpecular'),
      emissive: program.uniform('uEmissive'),
      shininess: program.uniform('uShininess'),
      alpha: program.uniform('uAlpha'),
    };
    slotsOfPrograms.set(program, slots);
  }
  return slots;
}

/** No extra uniforms: one record for every draw that has none. */
const noUniforms: Record<string, UniformValue> = Object.freeze({});

/** No change of the face culling in force. */
const keepCulling: RenderStateChange = Object.freeze({});

/** The face culling a draw pushes, one frozen change per case (faces, then winding), so the state cache merges each once. */
const cullChanges = (['front', 'back', 'both'] as const).map((faces) =>
  (['ccw', 'cw'] as const).map((frontFace) =>
    Object.freeze({
      cull: Object.freeze({
        enabled: faces !== 'both',
        face: faces === 'back' ? ('front' as const) : ('back' as const),
        frontFace,
      }),
    }),
  ),
);
const faceIndex = { front: 0, back: 1, both: 2 } as const;

/** A tangent-space normal map applied by a shader built on the standard program (Bumpmap). */
export interface SurfaceNormalMap {
  /** The `linear` tangent-space normal map. */
  readonly texture: Texture;
  /** Scales the bump's tilt: 0 is flat, 1 the map as it is. */
  readonly strength: number;
  /**
   * Placed by the mesh's second uv set (`Mesh.uvs1`), which its generated tangents then
   * follow; the surface model's `NORMAL_MAP_UV1` define samples it there. Absent: the first set.
   */
  readonly secondUvSet?: boolean;
  /**
   * Where Bumpmaps name their lights: the normal each light sees, 0 the smooth one, 1
   * this map's, 2 `second`'s. Absent: every light sees this map's.
   */
  readonly lightNormal?: (light: Light) => 0 | 1 | 2;
  /** A second map, for the lights `lightNormal` gives 2. */
  readonly second?: {
    /** Its `linear` tangent-space normal map. */
    readonly texture: Texture;
    /** Its tilt scale. */
    readonly strength: number;
  };
}

/** A lighting model of another shader (PBR) drawn with the standard program: its GLSL, uniforms and textures. */
export interface SurfaceModelDraw {
  /** The model's GLSL and defines. */
  readonly model: SurfaceModel;
  /** Its uniforms. */
  readonly uniforms: Record<string, UniformValue>;
  /** Its textures by sampler uniform, 2D unless a target is given. */
  readonly textures: readonly (readonly [uniform: string, texture: WebGLTexture, target?: GLenum])[];
}

/** Draws draw items with the standard program for their feature set. */
export class StandardShader extends Shader implements RecordingShader {
  /** Where plain draws go while a pass records its draw list. */
  private recorder: DrawRecorder | undefined;
  private readonly packed = new WeakMap<readonly ViewLight[], LightSplit>();
  /**
   * Programs by {@link featureCode}, for draws without merged shadows or a surface
   * model: a number is found without building and hashing the feature key per draw.
   */
  private readonly byCode = new Map<number, GpuProgram>();
  /** Materials' linear colours, decoded once per (frozen) sRGB colour. */
  private readonly linearColors = new WeakMap<Material, LinearColors>();
  /** Per-draw values computed into these, so that a steady frame allocates nothing per draw. */
  private readonly scratch = {
    normalMatrix64: new Float64Array(9),
    modelView32: new Float32Array(16),
    normalMatrix32: new Float32Array(9),
  };
  /** Draws line and point meshes; made when a frame first has one. */
  private lines: LineShader | undefined;

  constructor(
    private readonly resources: RenderResources,
    private readonly lighting: StandardFeatures['lighting'] = 'blinn-phong',
  ) {
    super();
  }

  /** @inheritdoc */
  get label(): string {
    return 'StandardShader';
  }

  /** Hands every draw to `recorder` (a pass recording its draw list) until called with undefined. */
  recordInto(recorder: DrawRecorder | undefined): void {
    this.recorder = recorder;
  }

  /**
   * Whether its program discards fragments of an opaque surface of its own accord (an
   * alpha cutoff): such a surface cannot write the CSG depth while it shades.
   */
  discardsFragments(): boolean {
    return false;
  }

  /** Draws `item` as seen in `view`. */
  eval(item: DrawItem, view: PassView, options: ShadingOptions): void {
    if (item.shape.geometry.isSurface) this.draw(item, view, options, noUniforms);
    else this.lineShader().eval(item, view, options);
  }

  /** The shader of line and point meshes. */
  private lineShader(): LineShader {
    return (this.lines ??= new LineShader(this.resources, (material) => this.linearColorsOf(material).diffuse));
  }

  /**
   * Draws `items` — shapes of one mesh, material, texture, light set and handedness,
   * with the same options — in one instanced draw call, each with its own model-view
   * matrix; the image is the one `eval` would draw item by item.
   */
  evalInstanced(items: readonly DrawItem[], view: PassView, options: ShadingOptions): void {
    if (!items[0]!.shape.geometry.isSurface) {
      for (const item of items) this.lineShader().eval(item, view, options);
      return;
    }
    if (items.length === 1) {
      this.draw(items[0]!, view, options, noUniforms);
      return;
    }
    const matrices = new Float32Array(items.length * INSTANCE_FLOATS);
    items.forEach((item, i) => {
      matrices.set(item.modelView as ArrayLike<number>, i * INSTANCE_FLOATS);
      matrices.set(mat3.normalFromMat4(new Float64Array(9), item.modelView) ?? mat3.create(), i * INSTANCE_FLOATS + 16);
    });
    this.draw(items[0]!, view, options, noUniforms, undefined, { matrices, count: items.length });
  }

  /**
   * Draws `item` with extra uniforms (for shaders built on the standard program); with
   * `instances`, as many shapes at once; with `surface`, lit by that model instead of Blinn-Phong.
   */
  protected draw(
    item: DrawItem,
    view: PassView,
    options: ShadingOptions,
    uniforms: Record<string, UniformValue>,
    normalMap?: SurfaceNormalMap,
    instances?: { matrices: Float32Array; count: number },
    surface?: SurfaceModelDraw,
  ): void {
    const { material, shape } = item;
    const { geometry } = shape;
    const { lights, packed, shadowed } = this.split(item.lights, options);
    // An image still loading has no GPU texture yet: the shape is drawn without it.
    const texture = item.texture && geometry.uvs ? this.resources.textures.get(item.texture) : null;
    const bump = normalMap && geometry.uvs ? this.resources.textures.get(normalMap.texture) : null;
    const secondBump = bump && normalMap?.second ? this.resources.textures.get(normalMap.second.texture) : null;
    const lightNormal = bump ? normalMap?.lightNormal : undefined;
    // Only bumped draws bind tangents; they come from the mesh, or are generated where it has none (normals too),
    // along the uv set that places the map.
    const meshes = bump
      ? normalMap?.secondUvSet && geometry.uvs1
        ? this.resources.tangentMeshes1
        : this.resources.tangentMeshes
      : this.resources.meshes;
    // Posed once this frame for all its draws, a deforming shape is drawn by the plain program.
    const posed = this.resources.posedVertices.buffersOf(shape, meshes);
    const deform = posed ? undefined : deformFeaturesOf(shape);
    const normals = geometry.normals !== undefined || meshes !== this.resources.meshes;
    const reflectionKind = options.reflection ? (options.singleLight ? 'surface' : options.reflection.kind) : 'none';
    const doubleSided = material.doubleSided || options.csg !== undefined;
    const inverseSquareFalloff =
      lights.inverseSquare && (shadowed.length === 0 || shadowed.every(({ light }) => falloffIsInverseSquare(light)));
    const code =
      shadowed.length === 0 && !surface && !lightNormal && !deform
        ? featureCode(
            lights.counts,
            options,
            view,
            this.lighting,
            reflectionKind,
            (texture ? 1 : 0) |
              (doubleSided ? 2 : 0) |
              (view.output === 'srgb' ? 4 : 0) |
              (options.opaque ? 8 : 0) |
              (normals ? 16 : 0) |
              (bump ? 32 : 0) |
              (options.csg ? 64 : 0) |
              (options.peel ? 128 : 0) |
              (instances ? 256 : 0) |
              (geometry.colors ? 512 : 0) |
              (inverseSquareFalloff ? 1024 : 0) |
              (view.camera.orthographic ? 2048 : 0) |
              (options.csg?.visibility ? 4096 : 0),
          )
        : -1;
    let program = code >= 0 ? this.byCode.get(code) : undefined;
    if (!program?.alive) {
      const features: StandardFeatures = {
        directionalLights: lights.counts.directional,
        pointLights: lights.counts.point,
        spotLights: lights.counts.spot,
        diffuseMap: texture !== null,
        doubleSided,
        output: view.output,
        fragmentDepth: view.fragmentDepth,
        opaque: options.opaque,
        lighting: this.lighting,
        normals,
        normalMap: bump !== null,
        ...(lightNormal ? { lightNormalMaps: secondBump ? 2 : 1 } : {}),
        clipFromObject: options.csg !== undefined,
        ...(options.csg?.visibility ? { csgVisibility: true } : {}),
        shadowMap: options.shadow?.kind ?? 'none',
        shadowTapsPerSide: options.shadow?.tapsPerSide ?? 1,
        reflection: reflectionKind,
        shadowedLights: shadowed.map(({ light, lookup }) => ({
          light: light.kind as 'directional' | 'point' | 'spot',
          map: lookup.kind,
          tapsPerSide: lookup.tapsPerSide,
        })),
        ...(options.peel ? { depthPeel: true } : {}),
        ...(instances ? { instanced: true } : {}),
        ...(geometry.colors ? { vertexColors: true } : {}),
        ...(surface ? { surfaceModel: surface.model } : {}),
        ...(deform ? { deform } : {}),
        ...(inverseSquareFalloff ? { inverseSquareFalloff } : {}),
        ...(view.camera.orthographic ? { orthographic: true } : {}),
      };
      program = this.resources.programs.get(standardFeatureKey(features), () => {
        assertLightUniformsFit(this.resources.device, shape, lights.counts);
        return composeStandardProgram(features, options.shadow?.chunks ?? shadowed[0]?.lookup.chunks);
      });
      if (code >= 0) this.byCode.set(code, program);
    }
    program.use();
    const slots = slotsOf(program);
    const single = options.singleLight !== undefined;
    const scratch = this.scratch;
    if (item.float32 && !instances) {
      // Rounded once per placement by the collector: a shape standing still converts nothing per draw.
      program.setUnchangingAt(slots.modelView, item.float32.modelView);
      program.setUnchangingAt(slots.normalMatrix, item.float32.normalMatrix);
    } else if (!instances) {
      // A singular model-view matrix (a zero scale) leaves the identity's normals.
      const normalMatrix = mat3.normalFromMat4(scratch.normalMatrix64 as unknown as mat3, item.modelView)
        ? scratch.normalMatrix64
        : identity3;
      scratch.modelView32.set(item.modelView);
      scratch.normalMatrix32.set(normalMatrix);
      program.setAt(slots.modelView, scratch.modelView32);
      program.setAt(slots.normalMatrix, scratch.normalMatrix32);
    }
    // A light set's uniforms are one record shared by many draws: one check while it stands.
    program.setGroup(lights.values);
    program.setUnchangingAt(slots.projection, view.projection);
    program.setUnchangingAt(slots.fragmentDepth, view.fragmentDepthCoefficients);
    const colors = this.linearColorsOf(material);
    program.setUnchangingAt(slots.diffuse, colors.diffuse);
    program.setUnchangingAt(slots.specular, colors.specular);
    program.setUnchangingAt(slots.emissive, single ? noLight : colors.emissive);
    program.setAt(slots.shininess, material.shininess);
    program.setAt(slots.alpha, material.alpha);
    program.set(uniforms);
    if (surface) {
      program.set(surface.uniforms);
      for (const [name, handle, target] of surface.textures) program.setTexture(name, handle, target);
    }
    // A mirroring transform (negative determinant) flips the winding of front faces,
    // also a reflected camera's (a mirror pass's view), and the sense of n x t.
    const mirrored = item.float32 ? item.float32.mirrored : mat4.determinant(item.modelView) < 0;
    if (options.csg) program.set({ uClipFromObject: options.csg.clipFromObject });
    options.csg?.visibility?.use(program);
    if (texture) program.setTexture('uDiffuseMap', texture.handle);
    if (bump) {
      program.set({ uBumpStrength: normalMap!.strength, uBitangentSign: mirrored ? -1 : 1 });
      program.setTexture('uNormalMap', bump.handle);
      if (secondBump) {
        program.set({ uBumpStrength1: normalMap!.second!.strength });
        program.setTexture('uNormalMap1', secondBump.handle);
      }
      // A second map still loading: its lights see the first one's bumps meanwhile.
      if (lightNormal)
        this.setLightNormals(program, packed, shadowed, (l) => Math.min(lightNormal(l), secondBump ? 2 : 1));
    }
    if (options.peel) {
      program.set({ uPeelFarther: options.peel.farther, uPeelEpsilon: options.peel.epsilon });
      program.setTexture('uPeelDepth', options.peel.depth);
    }
    if (options.shadow) this.bindShadow(program, options.shadow, view, '');
    const skin = this.resources.deformations.bind(program, shape, deform);
    const reflection = options.reflection;
    if (reflection) {
      program.set({ uReflectionBrightness: reflection.brightness, uReflectionTint: reflection.tint });
      if (!options.singleLight && reflection.kind === 'cube') {
        program.set({ uViewToWorld: viewToWorldRotation(view) });
        program.setTexture('uEnvironmentMap', reflection.texture, this.resources.device.gl.TEXTURE_CUBE_MAP);
      } else if (!options.singleLight) {
        program.set({ uViewportSize: [view.width, view.height] });
        program.setTexture('uMirrorTexture', reflection.texture);
      }
    }
    shadowed.forEach((entry, j) => {
      this.bindShadow(program, entry.lookup, view, `_${j}`);
      program.set(shadowedLightUniforms(entry, j));
    });
    const { device } = this.resources;
    const faces = material.doubleSided || options.csg ? (options.faces ?? 'both') : 'front';
    // During the CSG transfer the library's culling picks the faces that can be visible.
    const cull = options.csg?.visibility ? keepCulling : cullChanges[faceIndex[faces]]![mirrored ? 1 : 0]!;
    // A draw list replays what this draw sent only where that is all of it: no per-draw textures but the diffuse map, no extra uniforms.
    const recorder = this.recorder;
    const plain =
      recorder !== undefined &&
      item.float32 !== undefined &&
      uniforms === noUniforms &&
      !normalMap &&
      !instances &&
      !surface &&
      !deform &&
      !posed &&
      !options.csg &&
      !options.peel &&
      !options.shadow &&
      !options.reflection &&
      !single &&
      shadowed.length === 0 &&
      // An image still loading: the list would keep drawing without it.
      !(item.texture && geometry.uvs && texture === null);
    if (recorder && !plain) recorder.refuse();
    device.state.push(cull);
    try {
      // The streams the program reads (USE_NORMALS, USE_UV, USE_NORMAL_MAP), and no others.
      const streams =
        (normals ? VertexStreams.normals : 0) |
        (texture || bump || surface?.model.readsUv ? VertexStreams.uvs : 0) |
        (bump ? VertexStreams.tangents : 0) |
        (geometry.colors ? VertexStreams.colors : 0) |
        skin;
      if (instances) meshes.drawInstanced(geometry, instances.matrices, instances.count, streams);
      else if (recorder && plain) {
        const mesh = meshes.recordDraw(geometry, streams);
        recorder.add(this.plainDraw(program, slots, item, view, colors, lights.values, texture, cull, mesh));
      } else if (posed) drawMeshBuffers(device, posed, streams);
      else meshes.draw(geometry, streams);
    } finally {
      // The next draw most often pushes the same culling.
      device.state.popKeepingCull();
    }
    this.resources.countDraw(geometry.triangleCount * (instances?.count ?? 1));
  }

  /** What a plain draw sent, for a draw list (see `draw`). */
  private plainDraw(
    program: GpuProgram,
    slots: StandardSlots,
    item: DrawItem,
    view: PassView,
    colors: LinearColors,
    lights: Record<string, UniformValue>,
    texture: GpuTexture | null,
    cull: RenderStateChange,
    mesh: RecordedMeshDraw,
  ): PlainDraw {
    const arrays: [UniformSlot | undefined, ArrayLike<number>][] = [
      [slots.modelView, item.float32!.modelView],
      [slots.normalMatrix, item.float32!.normalMatrix],
      [slots.projection, view.projection],
      [slots.fragmentDepth, view.fragmentDepthCoefficients],
      [slots.diffuse, colors.diffuse],
      [slots.specular, colors.specular],
      [slots.emissive, colors.emissive],
    ];
    const numbers: [UniformSlot | undefined, number][] = [
      [slots.shininess, item.material.shininess],
      [slots.alpha, item.material.alpha],
    ];
    const used = <T>(pairs: [UniformSlot | undefined, T][]) =>
      pairs.filter((p): p is [UniformSlot, T] => p[0] !== undefined);
    return {
      program,
      lights,
      arraySlots: used(arrays).map(([slot]) => slot),
      arrays: used(arrays).map(([, value]) => value),
      numberSlots: used(numbers).map(([slot]) => slot),
      numbers: used(numbers).map(([, value]) => value),
      texture: texture ? { uniform: 'uDiffuseMap', source: item.texture!, gpu: texture } : null,
      cull,
      mesh,
      triangles: item.shape.geometry.triangleCount,
    };
  }

  /** The normal index each packed and each merged light sees, in the order of their uniforms. */
  private setLightNormals(
    program: GpuProgram,
    packed: readonly ViewLight[],
    shadowed: readonly ShadowedViewLight[],
    normalOf: (light: Light) => number,
  ): void {
    const byKind = { directional: [] as number[], point: [] as number[], spot: [] as number[] };
    for (const l of packed) if (l.kind !== 'ambient') byKind[l.kind].push(normalOf(l.light));
    if (byKind.directional.length > 0) program.set({ uDirectionalNormal: byKind.directional });
    if (byKind.point.length > 0) program.set({ uPointNormal: byKind.point });
    if (byKind.spot.length > 0) program.set({ uSpotNormal: byKind.spot });
    shadowed.forEach(({ light }, j) => {
      program.set({ [`uShadowedNormal_${j}`]: normalOf(light.light) });
    });
  }

  /**
   * The material's colours in linear light, found by one lookup per draw. Its colours
   * are frozen arrays that a setter replaces, so the same arrays mean the same values.
   */
  private linearColorsOf(material: Material): LinearColors {
    const known = this.linearColors.get(material);
    if (
      known &&
      known.of[0] === material.diffuse &&
      known.of[1] === material.specular &&
      known.of[2] === material.emissive
    )
      return known;
    const colors = {
      of: [material.diffuse, material.specular, material.emissive] as const,
      diffuse: linear3(new Float64Array(3), material.diffuse),
      specular: linear3(new Float64Array(3), material.specular),
      emissive: linear3(new Float64Array(3), material.emissive),
    };
    this.linearColors.set(material, colors);
    return colors;
  }

  private bindShadow(program: GpuProgram, lookup: ShadowMapLookup, view: PassView, suffix: string): void {
    const values = lookup.uniforms(view);
    if (suffix === '') program.set(values);
    else for (const name in values) program.set({ [`${name}${suffix}`]: values[name]! });
    const { gl } = this.resources.device;
    program.setTexture(
      `uShadowMap${suffix}`,
      lookup.texture,
      lookup.kind === 'cube' ? gl.TEXTURE_CUBE_MAP : gl.TEXTURE_2D,
    );
    if (lookup.soft) {
      program.setTexture(`uShadowCasterDistance${suffix}`, lookup.soft.casterDistance);
      program.setTexture(`uShadowWidth${suffix}`, lookup.soft.width);
    }
  }

  /** The lights packed into the program's arrays, and the merged shadowed ones apart. */
  private split(lights: readonly ViewLight[], options: ShadingOptions): LightSplit {
    const merged = options.shadowedLights;
    if (!merged || merged.size === 0 || options.singleLight) return this.lightsFor(lights, options);
    const shadowed: ShadowedViewLight[] = [];
    const rest: ViewLight[] = [];
    for (const l of lights) {
      const lookup = l.kind === 'ambient' ? undefined : merged.get(l.light);
      if (lookup) shadowed.push({ light: l, lookup });
      else rest.push(l);
    }
    if (shadowed.length === 0) return this.lightsFor(lights, options);
    return { ...this.lightsFor(rest, options), shadowed };
  }

  /** The uniforms of the lights a draw packs, and those lights in packing order; no merged ones. */
  private lightsFor(lights: readonly ViewLight[], options: ShadingOptions): LightSplit {
    const { singleLight, excludedLights } = options;
    if (singleLight) {
      const packed = lights.filter((l) => l.light === singleLight && l.kind !== 'ambient');
      const uniforms = packLights(packed);
      uniforms.values.uAmbient = noLight;
      return { lights: uniforms, packed, shadowed: noShadowed };
    }
    if (excludedLights && excludedLights.size > 0 && lights.some((l) => excludedLights.has(l.light))) {
      const packed = lights.filter((l) => !excludedLights.has(l.light));
      return { lights: packLights(packed), packed, shadowed: noShadowed };
    }
    // A light set is one array per view and frame, shared by its shapes: one split for all their draws.
    let split = this.packed.get(lights);
    if (!split) this.packed.set(lights, (split = { lights: packLights(lights), packed: lights, shadowed: noShadowed }));
    return split;
  }
}
