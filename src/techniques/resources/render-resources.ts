/**
 * GPU objects shared by the shaders and techniques of one renderer, and the frame's
 * counters. Everything here is recreated from scene data after a context restore.
 */
import type { GLDevice } from '../../gl/device.js';
import { ProgramCache } from '../../shaders/program-cache.js';
import type { EdgeGeometryCache } from '../highlighting/edge-geometry.js';
import type { EnvironmentMapCache } from '../mirrors/environment-map-cache.js';
import type { EnvironmentLightingCache } from '../shading/environment-lighting.js';
import { DeformationCache } from './deformation-cache.js';
import { PosedVertexCache } from './posed-vertices.js';
import { MeshBufferCache, uvStream } from './mesh-buffers.js';
import { OutlineGeometryCache } from './outline-geometry.js';
import type { CasterSolids } from '../shadows/caster-solids.js';
import type { ShadowMapCache } from '../shadows/map-cache.js';
import type { ShadowVolumeCache } from '../shadows/volume-cache.js';
import { tangentStreams } from '../shading/tangent-streams.js';
import { TextureCache } from './texture-cache.js';

/** Counters of one frame. */
export interface FrameCounters {
  /** Draw calls so far. */
  drawCalls: number;
  /** Triangles they sent. */
  triangles: number;
}

/** A cache an effect module adds to a renderer's resources (see effect-module.ts). */
export interface ModuleCache {
  /** Frees the GPU copies that no frame used since `frame`. */
  evictUnusedSince(frame: number): void;
  /** Frees every GPU object of the cache. */
  dispose(): void;
  /** Dynamic textures rendered so far, if the cache holds such (shadow maps). */
  readonly renders?: number;
  /** Forgets what its dynamic textures show, so each is rendered again when next used. */
  invalidate?(): void;
}

/** The caches effect modules add, by name. */
export interface ModuleCaches {
  /** Shadow maps by light. */
  readonly shadowMaps: ShadowMapCache;
  /** Shadow volumes by mesh and light position. */
  readonly shadowVolumes: ShadowVolumeCache;
  /** Edge instance buffers for TextureEdges and Halo. */
  readonly edges: EdgeGeometryCache;
  /** Dynamic cube maps of environment mirrors. */
  readonly environmentMaps: EnvironmentMapCache;
  /** Prefiltered environment lights (image-based lighting). */
  readonly environmentLighting: EnvironmentLightingCache;
}

/** Frames a mesh, texture or shadow map may go unused before its GPU copy is freed (about 2 s at 60 Hz). */
const EVICT_AFTER_FRAMES = 120;
/**
 * Over budget, what the last frames used is still kept: an application that renders
 * several views per animation frame (split screens, several canvases, an offscreen
 * view then the screen) calls `render()` once per view, and freeing one view's copies
 * for the next would upload them again every time.
 */
const KEEP_RECENT_FRAMES = 4;

/** The caches and counters of one renderer. */
export class RenderResources {
  /** Compiled programs by feature key. */
  readonly programs: ProgramCache;
  /** Vertex and index buffers of meshes: positions, normals and uvs. */
  readonly meshes: MeshBufferCache;
  /** Bump-mapped meshes, uploaded with their tangents (generated where they have none). */
  readonly tangentMeshes: MeshBufferCache;
  /** Meshes whose normal map reads their second uv set (`uvs1`): tangents generated along that set. */
  readonly tangentMeshes1: MeshBufferCache;
  /** Smoothed outline normals (Silhouette, Halo, motion trails). */
  readonly outlines: OutlineGeometryCache;
  /** GPU copies of scene textures. */
  readonly textures: TextureCache;
  /** Joint-matrix and morph-delta textures of deforming shapes. */
  readonly deformations: DeformationCache;
  /** Posed vertex buffers of deforming shapes drawn more than once a frame. */
  readonly posedVertices: PosedVertexCache;
  /** Draw calls and triangles of the current frame. */
  readonly counters: FrameCounters = { drawCalls: 0, triangles: 0 };
  /** Frames rendered so far; caches stamp what each frame uses. */
  readonly clock = {
    /** The current frame's number. */
    frame: 0,
  };
  /** The effect modules' caches with the frames they keep an unused entry. */
  private readonly moduleCaches = new Map<keyof ModuleCaches, { cache: ModuleCache; keepFrames: number }>();
  /** Makes collectors of CSG shadow casters; installed by csgEffects. */
  private casterSolidsFactory: (() => CasterSolids) | undefined;

  constructor(
    /** The device the resources live on. */
    readonly device: GLDevice,
    /** Bytes of GPU memory above which `endFrame` frees cached copies the frame did not use, oldest first. */
    readonly memoryBudget = Infinity,
  ) {
    this.programs = new ProgramCache(device);
    // Tangents only for bump mapping (tangentMeshes): no other program reads them.
    this.meshes = new MeshBufferCache(device, this.clock, (mesh) => ({
      normals: mesh.normals,
      uvs: uvStream(mesh),
      colors: mesh.colors,
    }));
    this.tangentMeshes = new MeshBufferCache(
      device,
      this.clock,
      (mesh) => tangentStreams(mesh, 'uvs'),
      ' with tangents',
    );
    this.tangentMeshes1 = new MeshBufferCache(
      device,
      this.clock,
      (mesh) => tangentStreams(mesh, 'uvs1'),
      ' with tangents of uvs1',
    );
    this.outlines = new OutlineGeometryCache(device, this.clock);
    this.textures = new TextureCache(device, this.clock);
    this.deformations = new DeformationCache(device, this.clock);
    this.posedVertices = new PosedVertexCache(device, this.clock, this.deformations);
  }

  /** Adds an effect module's cache, freed with the others; an entry unused for `keepFrames` frames is evicted. */
  addCache<K extends keyof ModuleCaches>(name: K, cache: ModuleCaches[K], keepFrames = EVICT_AFTER_FRAMES): void {
    this.moduleCaches.set(name, { cache, keepFrames });
  }

  /** A cache an effect module added; throws naming it when the renderer has no such module. */
  cache<K extends keyof ModuleCaches>(name: K): ModuleCaches[K] {
    const entry = this.moduleCaches.get(name);
    if (!entry)
      throw new Error(
        `RenderResources: no ${name} cache; the renderer was made without the effect module that adds it`,
      );
    return entry.cache as ModuleCaches[K];
  }

  /** Installs how CSG shadow casters are collected and drawn (csgEffects does, once). */
  installCasterSolids(make: () => CasterSolids): void {
    this.casterSolidsFactory = make;
  }

  /** Whether {@link makeCasterSolids} can make one: the renderer has the CSG module. */
  get drawsCasterSolids(): boolean {
    return this.casterSolidsFactory !== undefined;
  }

  /** A collector of CSG shadow casters; throws when the renderer has no CSG module (then no caster is CSG). */
  makeCasterSolids(): CasterSolids {
    if (!this.casterSolidsFactory)
      throw new Error('RenderResources: CSG shadow casters need csgEffects, which this renderer was made without');
    return this.casterSolidsFactory();
  }

  /** Shadow maps by light (added by shadowEffects). */
  get shadowMaps(): ShadowMapCache {
    return this.cache('shadowMaps');
  }

  /** Shadow volumes by mesh and light position (added by shadowEffects). */
  get shadowVolumes(): ShadowVolumeCache {
    return this.cache('shadowVolumes');
  }

  /** Edge instance buffers (added by highlightEffects). */
  get edges(): EdgeGeometryCache {
    return this.cache('edges');
  }

  /** Dynamic cube maps of environment mirrors (added by mirrorEffects). */
  get environmentMaps(): EnvironmentMapCache {
    return this.cache('environmentMaps');
  }

  /** Dynamic textures (shadow maps, environment cubes) rendered so far; cached ones are not rendered again. */
  get dynamicTextureRenders(): number {
    let renders = 0;
    for (const { cache } of this.moduleCaches.values()) renders += cache.renders ?? 0;
    return renders;
  }

  /** Makes every cached dynamic texture (shadow maps, environment cubes) render again when next used. */
  invalidateDynamicTextures(): void {
    for (const { cache } of this.moduleCaches.values()) cache.invalidate?.();
  }

  /**
   * Ends a frame: frees the cached copies no frame used for a while, and, while the
   * device holds more than the budget, those unused longest, in bands of halving age
   * down to everything the last `KEEP_RECENT_FRAMES` frames did not use.
   */
  endFrame(): void {
    this.evictUnusedSince(this.clock.frame - EVICT_AFTER_FRAMES, true);
    for (
      let age = EVICT_AFTER_FRAMES / 2;
      age >= KEEP_RECENT_FRAMES && this.device.resources.byteSize() > this.memoryBudget;
      age >>= 1
    )
      this.evictUnusedSince(this.clock.frame - age + 1, false);
    this.clock.frame++;
  }

  /**
   * Frees what no frame used since `frame`. With `ownWindows` each module cache keeps its
   * own window instead; without, it frees by `frame` or its window, whichever frees more.
   */
  private evictUnusedSince(frame: number, ownWindows: boolean): void {
    this.meshes.evictUnusedSince(frame);
    this.tangentMeshes.evictUnusedSince(frame);
    this.tangentMeshes1.evictUnusedSince(frame);
    this.outlines.evictUnusedSince(frame);
    this.textures.evictUnusedSince(frame);
    this.deformations.evictUnusedSince(frame);
    this.posedVertices.evictUnusedSince(frame);
    for (const { cache, keepFrames } of this.moduleCaches.values())
      cache.evictUnusedSince(
        ownWindows ? this.clock.frame - keepFrames : Math.max(frame, this.clock.frame - keepFrames),
      );
  }

  /** Counts one draw call of `triangles` triangles. */
  countDraw(triangles: number): void {
    this.counters.drawCalls++;
    this.counters.triangles += triangles;
  }

  /** Frees every cached GPU object. */
  dispose(): void {
    this.programs.dispose();
    this.meshes.dispose();
    this.tangentMeshes.dispose();
    this.tangentMeshes1.dispose();
    this.outlines.dispose();
    this.textures.dispose();
    this.deformations.dispose();
    this.posedVertices.dispose();
    for (const { cache } of this.moduleCaches.values()) cache.dispose();
  }
}
