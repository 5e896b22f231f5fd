/**
 * A deforming shape's pose computed on the CPU, for the techniques that need the posed
 * triangles themselves rather than a vertex stage that poses them: the edge quads of
 * halos and texture edges (both faces' normals per edge) and shadow volumes (the
 * silhouette towards the light). Kept per shape until its pose changes, so techniques
 * sharing a frame pose it once.
 */
import { type PosedVertices, poseVertices } from '../../scene/deformation.js';
import type { Shape } from '../../scene/shape.js';

const poses = new WeakMap<Shape, { key: string; vertices: PosedVertices }>();

/** What identifies `shape`'s pose: its deep version (mesh, morph weights) and its skeleton's. */
export function poseKey(shape: Shape): string {
  return `${shape.deepVersion()}:${shape.skeleton?.version ?? -1}`;
}

/** `shape`'s vertices as posed now (morph targets, then skin); computed once per pose. */
export function cpuPose(shape: Shape): PosedVertices {
  const key = poseKey(shape);
  const cached = poses.get(shape);
  if (cached?.key === key) return cached.vertices;
  const vertices = poseVertices(shape.geometry, shape.skeleton, shape.currentMorphWeights);
  poses.set(shape, { key, vertices });
  return vertices;
}
