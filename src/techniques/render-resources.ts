/**
 * GPU objects shared by the shaders and techniques of one renderer, and the frame's
 * counters. Everything here is recreated from scene data after a context restore.
 */
import type { GLDevice } from '../gl/device.js';
import { ProgramCache } from '../shaders/program-cache.js';
import { EdgeGeometryCache } from './edge-geometry.js';
import { EnvironmentMapCache } from './environment-map-cache.js';
import { MeshBufferCache } from './mesh-buffers.js';
import { OutlineGeometryCache } from './outline-geometry.js';
import { ShadowMapCache } from './shadow-map-cache.js';
import { ShadowVolumeCache } from './shadow-volume-cache.js';
import { tangentStreams } from './tangent-streams.js';
import { TextureCache } from './texture-cache.js';

/** Counters of one frame. */
export interface FrameCounters {
  drawCalls: number;
  triangles: number;
}

/** Frames a mesh, texture or shadow map may go unused before its GPU copy is freed (about 2 s at 60 Hz). */
const EVICT_AFTER_FRAMES = 120;

/** The caches and counters of one renderer. */
export class RenderResources {
  readonly programs: ProgramCache;
  readonly meshes: MeshBufferCache;
  /** Bump-mapped meshes that came without tangents, uploaded with generated ones. */
  readonly tangentMeshes: MeshBufferCache;
  readonly outlines: OutlineGeometryCache;
  /** Edge instance buffers for TextureEdges and Halo; empty until a shape declares one. */
  readonly edges: EdgeGeometryCache;
  readonly textures: TextureCache;
  readonly shadowMaps: ShadowMapCache;
  readonly shadowVolumes: ShadowVolumeCache;
  readonly environmentMaps: EnvironmentMapCache;
  readonly counters: FrameCounters = { drawCalls: 0, triangles: 0 };
  /** Frames rendered so far; caches stamp what each frame uses. */
  readonly clock = { frame: 0 };

  constructor(readonly device: GLDevice) {
    this.programs = new ProgramCache(device);
    this.meshes = new MeshBufferCache(device, this.clock);
    this.tangentMeshes = new MeshBufferCache(device, this.clock, tangentStreams, ' with tangents');
    this.outlines = new OutlineGeometryCache(device, this.clock);
    this.edges = new EdgeGeometryCache(device, this.clock);
    this.textures = new TextureCache(device, this.clock);
    this.shadowMaps = new ShadowMapCache(device, this.clock);
    this.shadowVolumes = new ShadowVolumeCache(device, this.clock);
    this.environmentMaps = new EnvironmentMapCache(device, this.clock);
  }

  /** Ends a frame: frees meshes and textures that no frame used for a while. */
  endFrame(): void {
    const since = this.clock.frame - EVICT_AFTER_FRAMES;
    this.meshes.evictUnusedSince(since);
    this.tangentMeshes.evictUnusedSince(since);
    this.outlines.evictUnusedSince(since);
    this.edges.evictUnusedSince(since);
    this.textures.evictUnusedSince(since);
    this.shadowMaps.evictUnusedSince(since);
    this.environmentMaps.evictUnusedSince(since);
    // A volume is for one light position: one that a frame did not use is stale.
    this.shadowVolumes.evictUnusedSince(this.clock.frame - 1);
    this.clock.frame++;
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
    this.outlines.dispose();
    this.edges.dispose();
    this.textures.dispose();
    this.shadowMaps.dispose();
    this.shadowVolumes.dispose();
    this.environmentMaps.dispose();
  }
}
