/**
 * Shadow mapping: the light is taken out of the main pass; the
 * casters' depth as the light sees them is rendered into a depth texture (a cube for
 * point lights, one pass per face), and a single-light pass adds the light's
 * contribution, which the standard shading multiplies by the percentage-closer
 * filtered comparison for shapes that are `Shadowed` by the light — other shapes in
 * the light get it unshadowed. Depth passes send positions only, and only the front
 * faces of closed casters; the map is reused while the light, its frustum and its
 * casters are unchanged.
 *
 * Soft shadows (single-sample soft shadows) are the same technique with two
 * additions: the map pass also writes each caster texel's distance from the light,
 * and a width pass turns the caster coverage into a shadow-width map on the GPU. The
 * lookup darkens a point in the hard shadow by how deep inside it lies relative to
 * the penumbra an area light of `lightSize` would cast there.
 */
import { mat3, mat4, vec3, type ReadonlyMat4 } from 'gl-matrix';
import { cubeFaces, CubeDepthTarget } from '../../gl/cube-depth-target.js';
import type { Light } from '../../scene/light.js';
import type { Material } from '../../scene/material.js';
import type { Texture } from '../../scene/texture.js';
import type { ShadowRole } from '../../scene/shadow.js';
import type { Shape } from '../../scene/shape.js';
import { composeShadowDepthProgram, shadowDepthProgramKey } from '../../shaders/shadow-depth-program.js';
import { shadowChunks } from '../../shaders/chunks/shadowed-lights.js';
import type { CasterSolids } from './caster-solids.js';
import type { Engine } from '../core/engine.js';
import type { FrameServices } from '../core/frame-services.js';
import { boxDistance, fitLightFrustum, lightModelViewProjection, type LightFrustum } from './light-frustum.js';
import { clipVolume } from '../culling/pass-culling.js';
import { color, depth, texture, type PassResource } from '../core/pass-declaration.js';
import type { PassView } from '../core/pass-view.js';
import { maskingShading, type ShadowedLight, type ShadowParticipant } from './declarations.js';
import type { ShadowMapLookup } from './lookup.js';
import { SoftShadowStorage, type ShadowMapStorage } from './map-cache.js';
import { SHADOW_WIDTH_MAP_LIMIT, SHADOW_WIDTH_MAX_TEXELS } from './width-map.js';
import { Technique, type ActivePass, type TechniqueFrame } from '../core/technique.js';
import { deformFeaturesOf } from '../resources/deformation-cache.js';
import { drawMeshBuffers, VertexStreams } from '../resources/mesh-buffers.js';

/** The vertex streams the shadow depth programs read beside the positions: none. */
const depthOnly = 0;

/** Texture coordinates and window depth from clip space: ×½ + ½ on every axis. */
const clipToTexture = mat4.fromValues(0.5, 0, 0, 0, 0, 0.5, 0, 0, 0, 0, 0.5, 0, 0.5, 0.5, 0.5, 1);

/** Draws one light's shadow with a shadow map. */
export class ShadowMapTechnique extends Technique {
  private frustum: LightFrustum | null = null;
  private storage: ShadowMapStorage | null = null;
  private current = false;
  /** No receiver is seen this frame: the map is not rendered; decided at the first map pass. */
  private unseen: boolean | undefined;
  private signature: unknown[] = [];
  private readonly mapPasses = new Map<string, number>();
  private lightPass = '';
  private restore: { framebuffer: WebGLFramebuffer | null; clearDepth: number } | null = null;
  private pushed = false;
  private readonly scratch = {
    modelViewProjection64: new Float64Array(16) as unknown as mat4,
    modelViewProjection32: new Float32Array(16),
  };
  /** Casters the light stands in or beside this frame: drawn with both faces (see `frontFacesOnly`). */
  private nearLight: ReadonlySet<Shape> = new Set();

  private widthPass = '';
  /** CSG casters met in the current map pass (made by csgEffects), or null when no caster is part of a CSG solid. */
  private readonly csg: CasterSolids | null;

  private readonly soft: boolean;
  private readonly merged: boolean;
  /** Whether some casters are parts of CSG solids: only then do map passes look for them. */
  private readonly csgCasters: boolean;

  /**
   * `why` says why this technique was chosen for the light, for `explain()`; `soft`
   * adds the width map; `merged` leaves the light in the main pass, which applies the
   * lookup itself, instead of adding it in a light pass of its own.
   */
  constructor(
    private readonly services: FrameServices,
    private readonly shadow: ShadowedLight,
    private readonly why: string,
    options: { soft?: boolean; merged?: boolean } = {},
  ) {
    super();
    this.soft = options.soft ?? false;
    this.merged = options.merged ?? false;
    this.csgCasters = shadow.casters.some((c) => c.csg);
    this.csg = this.csgCasters ? services.resources.makeCasterSolids() : null;
  }

  /** The textures this technique's light pass reads, which a merged main pass must read instead. */
  static textures(light: Light, soft: boolean): PassResource[] {
    const name = light.label();
    return soft ? [texture(`shadow-map:${name}`), texture(`shadow-width:${name}`)] : [texture(`shadow-map:${name}`)];
  }

  /** @inheritdoc */
  get label(): string {
    return `${this.soft ? 'SoftShadowMapTechnique' : 'ShadowMapTechnique'} for ${this.shadow.light.label()}`;
  }

  /** The light this technique shadows. */
  get light(): Light {
    return this.shadow.light;
  }

  /** @inheritdoc */
  override start(frame: TechniqueFrame): void {
    const { light, casters, receivers, instance } = this.shadow;
    const { mapSize, filterTaps, slopeBias } = light.shadow;
    const tapsPerSide = Math.sqrt(filterTaps);
    const kindWanted = this.soft ? 'soft' : '2d';
    const fit = fitted(this.shadow, kindWanted, [mapSize, tapsPerSide, slopeBias], () =>
      fitLightFrustum(
        instance,
        casters.map((c) => c.bounds),
        receivers.map((r) => r.bounds),
        mapSize,
        tapsPerSide,
      ),
    );
    const { frustum } = fit;
    // No receiver lies where a caster could shadow it: the light stays in the main pass,
    // and a merged main pass, which reads the map, gets it declared but not drawn.
    if (!frustum) {
      if (this.merged) {
        for (const t of ShadowMapTechnique.textures(light, this.soft)) {
          frame.requestPass({
            name: `${t.kind === 'texture' ? t.name : ''}:empty`,
            type: 'geometry-only',
            writes: [t],
            reason: 'no receiver lies where a caster could shadow it: nothing to draw',
          });
        }
      }
      return;
    }
    this.frustum = frustum;
    this.nearLight = castersNearLight(frustum, casters);
    const kind = frustum.kind === 'cube' ? 'cube' : this.soft ? 'soft' : '2d';
    this.signature = fit.signature ??= [
      kind,
      mapSize,
      slopeBias,
      ...(frustum.kind === 'cube'
        ? [...frustum.position, frustum.near, frustum.far]
        : [...frustum.view, ...frustum.projection]),
      ...casters.flatMap((c) => [c.shape.geometry, c.shape.geometry.version, ...c.worldMatrix, ...(c.csgKey ?? [])]),
    ];
    const acquired = this.services.resources.shadowMaps.acquire(light, kind, mapSize, this.signature, this.csgCasters);
    this.storage = acquired.storage;
    this.current = acquired.current;
    if (this.merged) {
      this.services.mergedShadows.set(light, this.lookup(frustum, tapsPerSide));
    } else {
      this.services.claimedLights.add(light);
      this.services.shadowLookups.set(light, this.lookup(frustum, tapsPerSide));
    }

    const name = light.label();
    const map = texture(`shadow-map:${name}`);
    const casterCount = `${casters.length} caster instance${casters.length === 1 ? '' : 's'}`;
    const filter = kind === 'soft' ? `soft, light size ${light.shadow.lightSize}` : `${filterTaps}-tap PCF`;
    const faces = frustum.kind === 'cube' ? cubeFaces.map((f) => `:${f}`) : [''];
    faces.forEach((face, index) => {
      const passName = `shadow-map:${name}${face}`;
      this.mapPasses.set(passName, index);
      // Casters are culled by the volume the map is drawn in: a fitted frustum holds every caster that can shadow a receiver.
      const faceView = frustum.kind === 'cube' ? frustum.faceViews[index]! : frustum.view;
      frame.requestPass({
        name: passName,
        type: 'geometry-only',
        writes: [map],
        culling: {
          kind: 'clip',
          clip: clipVolume(frustum.projection, faceView),
          what: frustum.kind === 'cube' ? `the ${face.slice(1)} face of the light's cube` : "the light's frustum",
        },
        reason: this.current
          ? 'reused: the light, its frustum and its casters are unchanged since the map was rendered'
          : `renders the depth of ${casterCount} into a ${mapSize}² ${frustum.kind === 'cube' ? 'cube face' : 'map'} (${describeFrustum(frustum)})` +
            (this.merged && index === faces.length - 1
              ? `; the main pass applies it to ${receivers.length} receiver instance${receivers.length === 1 ? '' : 's'} itself (${filter}; merged; ${this.why})`
              : ''),
      });
    });
    const reads = [depth(), map];
    if (kind === 'soft') {
      const width = texture(`shadow-width:${name}`);
      this.widthPass = `shadow-width:${name}`;
      frame.requestPass({
        name: this.widthPass,
        type: 'non-shading',
        reads: [map],
        writes: [width],
        reason: this.current
          ? 'reused with its map'
          : `turns the caster coverage into a ${Math.min(mapSize, SHADOW_WIDTH_MAP_LIMIT)}² shadow-width map on the GPU (distance transform up to ${SHADOW_WIDTH_MAX_TEXELS} of its texels)`,
      });
      reads.push(width);
    }
    if (this.merged) return;
    this.lightPass = `shadow-light:${name}`;
    frame.requestPass({
      name: this.lightPass,
      type: 'single-light',
      light,
      reads,
      writes: [color('add')],
      reason: `adds ${name}, shadowed on ${receivers.length} receiver instance${receivers.length === 1 ? '' : 's'} by ${casterCount} (${filter}; ${this.why})`,
    });
  }

  /** @inheritdoc */
  override preparePass(pass: ActivePass): boolean {
    const { device } = this.services.resources;
    const { gl } = device;
    const face = this.mapPasses.get(pass.name);
    if (face !== undefined) {
      if (this.current) return false;
      if (this.receiversUnseen()) {
        pass.skip(
          `none of the ${this.shadow.receivers.length} receiver instance(s) is in the camera's view or a mirror's: the map is not rendered`,
        );
        return false;
      }
      const storage = this.storage!;
      const target = storage instanceof SoftShadowStorage ? storage.map : storage;
      const size = target instanceof CubeDepthTarget ? target.size : target.width;
      // The binding is answered from the client side; DEPTH_CLEAR_VALUE would wait for the GPU
      // in Chrome, so the frame's clear depth comes from its convention instead.
      this.restore = {
        framebuffer: gl.getParameter(gl.FRAMEBUFFER_BINDING) as WebGLFramebuffer | null,
        clearDepth: this.services.view.convention.clearDepth,
      };
      gl.bindFramebuffer(gl.FRAMEBUFFER, target instanceof CubeDepthTarget ? target.faces[face]! : target.handle);
      const soft = storage instanceof SoftShadowStorage;
      device.state.push({
        viewport: [0, 0, size, size],
        scissor: { enabled: false },
        depth: { test: true, write: true, func: 'less', clip: 'negative-one-to-one' },
        colorMask: soft ? [true, false, false, false] : [false, false, false, false],
        blend: { enabled: false },
        stencil: { test: false },
        // Culled per caster (render): open meshes and single planes cast from both faces. The slope-scaled offset keeps receivers from shadowing themselves.
        cull: { enabled: false },
        polygonOffset: { enabled: true, factor: this.shadow.light.shadow.slopeBias, units: 2 },
      });
      this.pushed = true;
      gl.clearDepth(1);
      if (soft) {
        // Texels no caster covers are infinitely far: the width passes read that as "lit".
        // (A typed array: headless-gl crashes on a plain one.)
        gl.clearBufferfv(gl.COLOR, 0, new Float32Array([1e30, 0, 0, 0]));
      }
      gl.clear(gl.DEPTH_BUFFER_BIT);
      return true;
    }
    if (pass.name === this.widthPass) {
      const storage = this.storage as SoftShadowStorage;
      if (!this.current && !this.receiversUnseen())
        storage.width.compute(this.services.resources, storage.map.colorTextures[0]!);
      return false;
    }
    if (pass.name === this.lightPass) {
      device.state.push({
        depth: { func: 'equal', write: false },
        blend: { enabled: true, equation: ['add', 'add'], func: ['one', 'one', 'zero', 'one'] },
      });
      this.pushed = true;
      return true;
    }
    return false;
  }

  /**
   * Whether no receiver can show the shadow this frame: none in the camera's view nor
   * in a stencil mirror's reflected view, and no other reflection pass (texture mirrors,
   * cube faces, whose views are not checked) in the frame. Asked in the map passes, when
   * every technique has started and named its reflection passes.
   */
  private receiversUnseen(): boolean {
    if (this.unseen !== undefined) return this.unseen;
    const { culling, reflectionPasses, mirrorViews } = this.services;
    const checked = reflectionPasses.every((name) => mirrorViews.some((m) => name === `mirror:${m.name}`));
    const views = [undefined, ...mirrorViews.map((m) => m.view)];
    this.unseen = checked && !this.shadow.receivers.some((r) => views.some((v) => culling.sees(r.bounds, v)));
    return this.unseen;
  }

  /** Map passes draw the light's casters; the light pass draws what the light reaches. */
  override prepareEval(pass: ActivePass, _shape: Shape, engine: Engine): boolean {
    const { light } = this.shadow;
    if (this.mapPasses.has(pass.name))
      return engine.poly('shadow-casting').some((a) => (a.attribute as ShadowRole).light === light);
    if (pass.name === this.lightPass) return engine.poly('light').some((a) => a.attribute === light);
    return true;
  }

  /** @inheritdoc */
  override render(pass: ActivePass, shape: Shape, engine: Engine): boolean {
    const face = this.mapPasses.get(pass.name);
    if (face === undefined) return false;
    const { resources } = this.services;
    const frustum = this.frustum!;
    // Part of a CSG solid: drawn as the solid when the pass ends.
    if (this.csg?.add(shape, engine)) return true;
    const soft = this.storage instanceof SoftShadowStorage;
    const posed = resources.posedVertices.buffersOf(shape, resources.meshes);
    const deform = posed ? undefined : deformFeaturesOf(shape);
    const cutout = alphaCutout(shape, engine);
    // Wholly below its cutoff, the shape is drawn nowhere, so it casts nothing.
    if (cutout?.dropped) return true;
    const texture = cutout?.texture ? resources.textures.get(cutout.texture) : null;
    const cut = texture !== null;
    const program = resources.programs.get(shadowDepthProgramKey(soft, deform, cut), () =>
      composeShadowDepthProgram(soft, deform, cut),
    );
    program.use();
    if (texture) {
      program.set({ uAlpha: cutout!.alpha, uAlphaCutoff: cutout!.cutoff });
      program.setTexture('uDiffuseMap', texture.handle);
    }
    const skin = resources.deformations.bind(program, shape, deform);
    const view = frustum.kind === 'cube' ? frustum.faceViews[face]! : frustum.view;
    // Into scratch arrays: a map re-rendered every frame allocates nothing per caster.
    const { modelViewProjection64, modelViewProjection32 } = this.scratch;
    mat4.multiply(modelViewProjection64, view, engine.worldMatrix);
    const frontFace = determinant3(modelViewProjection64) < 0 ? 'cw' : 'ccw';
    mat4.multiply(modelViewProjection64, frustum.projection, modelViewProjection64);
    modelViewProjection32.set(modelViewProjection64);
    program.setOne('uLightModelViewProjection', modelViewProjection32);
    if (soft && frustum.kind === '2d') {
      program.set({
        uLightModelView: Float32Array.from(
          mat4.multiply(new Float64Array(16) as unknown as mat4, view, engine.worldMatrix),
        ),
        uPerspective: frustum.perspective,
      });
    }
    const { device } = resources;
    const cullable =
      frontFacesOnly(shape) && (frustum.position === undefined || (!shape.deforms && !this.nearLight.has(shape)));
    device.state.push(cullable ? cullBackFaces[frontFace] : cullNothing);
    try {
      const streams = depthOnly | skin | (cut ? VertexStreams.uvs : 0);
      if (posed) drawMeshBuffers(device, posed, streams);
      else resources.meshes.draw(shape.geometry, streams);
    } finally {
      // The next caster most often pushes the same culling.
      device.state.popKeepingCull();
    }
    resources.countDraw(shape.geometry.triangleCount);
    return true;
  }

  /** @inheritdoc */
  override finishPass(pass: ActivePass): void {
    const face = this.mapPasses.get(pass.name);
    if (face !== undefined && this.pushed && this.csg && !this.csg.empty) this.drawCSG(face, this.csg);
    if (!this.pushed) return;
    this.pushed = false;
    const { device } = this.services.resources;
    device.state.pop();
    if (face === undefined || !this.restore) return;
    device.gl.bindFramebuffer(device.gl.FRAMEBUFFER, this.restore.framebuffer);
    device.gl.clearDepth(this.restore.clearDepth);
    this.restore = null;
    if (face === this.mapPasses.size - 1)
      this.services.resources.shadowMaps.rendered(this.shadow.light, this.signature);
  }

  /**
   * The CSG casters of a map pass, as solids seen from the light: their depth
   * is the map's. A soft map also needs each texel's caster distance: the solid's
   * primitives write it with depth EQUAL on the depth the solid laid down, through the
   * distance program, which rasterises the same matrix.
   */
  private drawCSG(face: number, solids: CasterSolids): void {
    const { resources } = this.services;
    const frustum = this.frustum!;
    const view = frustum.kind === 'cube' ? frustum.faceViews[face]! : frustum.view;
    const clip = (worldMatrix: ReadonlyMat4) => Float32Array.from(lightModelViewProjection(frustum, view, worldMatrix));
    if (!(this.storage instanceof SoftShadowStorage && frustum.kind === '2d')) {
      solids.draw(clip);
      return;
    }
    const program = resources.programs.get(shadowDepthProgramKey(true), () => composeShadowDepthProgram(true));
    solids.draw(clip, (worldMatrix, shapes) => {
      program.use();
      program.set({
        uLightModelViewProjection: clip(worldMatrix),
        uPerspective: frustum.perspective,
        uLightModelView: Float32Array.from(mat4.multiply(new Float64Array(16) as unknown as mat4, view, worldMatrix)),
      });
      for (const shape of shapes) {
        resources.meshes.draw(shape.geometry, depthOnly);
        resources.countDraw(shape.geometry.triangleCount);
      }
    });
  }

  private lookup(frustum: LightFrustum, tapsPerSide: number): ShadowMapLookup {
    const { light } = this.shadow;
    const { mapSize, normalBias } = light.shadow;
    const storage = this.storage!;
    const handle =
      storage instanceof CubeDepthTarget
        ? storage.handle
        : (storage instanceof SoftShadowStorage ? storage.map : storage).depthTexture!.handle;
    const soft =
      storage instanceof SoftShadowStorage
        ? { casterDistance: storage.map.colorTextures[0]!.handle, width: storage.width.result.handle }
        : undefined;
    const cache = new WeakMap<PassView, ReturnType<ShadowMapLookup['uniforms']>>();
    return {
      kind: soft ? 'soft' : frustum.kind,
      texture: handle,
      ...(soft ? { soft } : {}),
      tapsPerSide,
      chunks: shadowChunks,
      uniforms(view) {
        const cached = cache.get(view);
        if (cached) return cached;
        const viewToWorld = mat4.invert(new Float64Array(16) as unknown as mat4, view.view)!;
        const lightPosition = frustum.position
          ? vec3.transformMat4(vec3.create(), frustum.position, view.view)
          : vec3.create();
        const common = {
          uShadowTexel: frustum.texelPerUnit,
          uShadowPerspective: frustum.kind === 'cube' || frustum.perspective,
          uShadowNormalOffset: normalBias,
          uShadowLightPosition: Float32Array.from(lightPosition),
          uShadowMapSize: mapSize,
        };
        let uniforms: ReturnType<ShadowMapLookup['uniforms']>;
        if (frustum.kind === 'cube') {
          const { near: n, far: f } = frustum;
          uniforms = {
            ...common,
            uShadowViewToCube: Float32Array.from(mat3.fromMat4(new Float64Array(9) as unknown as mat3, viewToWorld)),
            uShadowDepthFromDistance: [f / (f - n), (f * n) / (f - n)],
          };
        } else {
          const m = mat4.multiply(new Float64Array(16) as unknown as mat4, frustum.view, viewToWorld);
          mat4.multiply(m, frustum.projection, m);
          mat4.multiply(m, clipToTexture, m);
          uniforms = soft
            ? {
                // In shadow-map texels: the width map may be coarser than the map.
                ...common,
                uShadowMatrix: Float32Array.from(m),
                uShadowMaxWidth: SHADOW_WIDTH_MAX_TEXELS * (storage as SoftShadowStorage).width.scale,
                uShadowLightSize: light.shadow.lightSize,
                uShadowDepthRange: orthographicRange(frustum.projection),
              }
            : { ...common, uShadowMatrix: Float32Array.from(m) };
        }
        cache.set(view, uniforms);
        return uniforms;
      },
    };
  }
}

/** Face culling of a caster whose back faces may be left out, by the winding its front faces have in the map. */
const cullBackFaces = {
  ccw: { cull: { enabled: true, face: 'back', frontFace: 'ccw' } },
  cw: { cull: { enabled: true, face: 'back', frontFace: 'cw' } },
} as const;
const cullNothing = { cull: { enabled: false } } as const;

/**
 * Whether only the caster's front faces need to be drawn into the map: along every ray
 * from a light outside it, a closed mesh is entered through a front face before any back
 * face, so its back faces never win the depth test and drawing them only costs fill and
 * triangle setup (three.js draws back faces only, which moves the stored depth to the
 * far side). A skin or morph keeps the mesh closed; where a pose folds or mirrors part
 * of it, a ray still crosses a front face there, so the part still casts, from its far
 * side. Open meshes cast from both faces; so do casters a spot or point light stands in
 * or right beside (`castersNearLight`), and deformed ones under such lights, whose posed
 * box is not their mesh's.
 */
function frontFacesOnly(shape: Shape): boolean {
  return shape.geometry.topology().closed;
}

/**
 * The casters whose world box lies within a perspective map's near distance of its light:
 * inside a closed caster (a lamp housing) every face the light sees is a back face, and a
 * near plane through a caster clips the front faces a ray would enter by.
 */
function castersNearLight(frustum: LightFrustum, casters: readonly ShadowParticipant[]): ReadonlySet<Shape> {
  const position = frustum.position;
  if (!position) return new Set();
  // OpenGL's perspective matrix: m[10] = (f + n) / (n − f), m[14] = 2fn / (n − f).
  const near = frustum.projection[14]! / (frustum.projection[10]! - 1);
  return new Set(casters.filter((c) => boxDistance(position, c.bounds) <= near * 1.0001).map((c) => c.shape));
}

/**
 * The alpha test a caster's shading applies (a `PBRShading` with `alphaCutoff`): its
 * material's alpha, the base texture whose alpha multiplies it (where the mesh has uvs),
 * and whether the material's alpha alone is below the cutoff (then nothing is drawn).
 * Undefined where no cutoff applies. Vertex-colour alpha is not read here.
 */
function alphaCutout(
  shape: Shape,
  engine: Engine,
): { cutoff: number; alpha: number; texture: Texture | undefined; dropped: boolean } | undefined {
  const cutoff = maskingShading(engine)?.alphaCutoff;
  if (cutoff === undefined) return undefined;
  const alpha = ((engine.mono('material')?.attribute as Material | undefined) ?? shape.material)?.alpha ?? 1;
  const texture = shape.geometry.uvs ? (engine.mono('texture')?.attribute as Texture | undefined) : undefined;
  return { cutoff, alpha, texture, dropped: !texture && alpha < cutoff };
}

/** The determinant of a 4×4 matrix's upper-left 3×3 block: negative where it mirrors. */
function determinant3(m: ReadonlyMat4): number {
  return (
    m[0]! * (m[5]! * m[10]! - m[6]! * m[9]!) -
    m[4]! * (m[1]! * m[10]! - m[2]! * m[9]!) +
    m[8]! * (m[1]! * m[6]! - m[2]! * m[5]!)
  );
}

/** A light's fitted frustum and map signature, for one pre-inspection's shadow declaration and settings. */
interface Fit {
  readonly settings: readonly unknown[];
  readonly frustum: LightFrustum | null;
  signature?: unknown[];
}

/**
 * Fits are kept per declared shadow: the renderer reuses its pre-inspection while the
 * scene stands still, so a walkthrough fits each frustum and builds each signature
 * once, not once a frame (10 000 casters: some 60 ms a frame).
 */
const fits = new WeakMap<ShadowedLight, Fit>();

function fitted(
  shadow: ShadowedLight,
  kind: string,
  settings: readonly unknown[],
  fit: () => LightFrustum | null,
): Fit {
  const key = [kind, ...settings];
  const known = fits.get(shadow);
  if (known && known.settings.length === key.length && known.settings.every((v, i) => v === key[i])) return known;
  const entry: Fit = { settings: key, frustum: fit() };
  fits.set(shadow, entry);
  return entry;
}

/** Near and far distances of an OpenGL orthographic projection. */
function orthographicRange(p: mat4): [number, number] {
  // p[10] = −2/(f−n), p[14] = −(f+n)/(f−n).
  const span = -2 / p[10]!;
  const sum = -p[14]! * span;
  return [(sum - span) / 2, (sum + span) / 2];
}

function describeFrustum(frustum: LightFrustum): string {
  if (frustum.kind === 'cube')
    return `90° faces, near ${frustum.near.toPrecision(3)}, far ${frustum.far.toPrecision(3)}`;
  return frustum.perspective
    ? 'perspective, fitted to the casters within the cone'
    : "orthographic, fitted to the casters' footprint";
}
