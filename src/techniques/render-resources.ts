/**
 * GPU objects shared by the shaders and techniques of one renderer, and the frame's
 * counters. Everything here is recreated from scene data after a context restore.
 */
import type { GLDevice } from '../gl/device.js';
import { ProgramCache } from '../shaders/program-cache.js';
import { MeshBufferCache } from './mesh-buffers.js';
import { TextureCache } from './texture-cache.js';

/** Counters of one frame. */
export interface FrameCounters {
  drawCalls: number;
  triangles: number;
}

/** The caches and counters of one renderer. */
export class RenderResources {
  readonly programs: ProgramCache;
  readonly meshes: MeshBufferCache;
  readonly textures: TextureCache;
  readonly counters: FrameCounters = { drawCalls: 0, triangles: 0 };

  constructor(readonly device: GLDevice) {
    this.programs = new ProgramCache(device);
    this.meshes = new MeshBufferCache(device);
    this.textures = new TextureCache(device);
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
    this.textures.dispose();
  }
}
