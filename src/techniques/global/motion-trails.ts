/**
 * The two-pass motion blur : the scene is drawn once at
 * t = 0, then every shape whose pose at the end of the shutter differs is drawn again as
 * translucent geometry stretched by a vertex program along its motion — vertices facing
 * the motion move to the end pose, the others stay — carrying the colour the shape has in
 * the image at t = 0 and fading towards the leading edge. One scene evaluation instead
 * of one per time sample, at the price of an approximation: the shape itself stays
 * opaque at t = 0, and only its leading side smears.
 */
import { mat3, mat4 } from 'gl-matrix';
import type { RenderTarget } from '../../gl/framebuffer.js';
import type { Camera } from '../../scene/camera.js';
import { composeMotionTrailProgram, motionTrailProgramKey } from '../../shaders/global-effect-programs.js';
import type { DepthConvention } from '../core/depth-convention.js';
import { drawEffectPass } from './pass.js';
import type { ShapeInstance } from '../core/inspection.js';
import type { RenderResources } from '../resources/render-resources.js';

/** Opacity of a trail where it leaves the shape. */
const TRAIL_OPACITY = 0.6;

function sameMatrix(a: ArrayLike<number>, b: ArrayLike<number>): boolean {
  for (let i = 0; i < 16; i++) if (a[i] !== b[i]) return false;
  return true;
}

/** What the trails are drawn from. */
export interface MotionTrailInput {
  /** The scene at t = 0 with its depth as a texture. */
  readonly image: RenderTarget;
  readonly camera: Camera;
  readonly convention: DepthConvention;
  /** Shape instances at t = 0 and at the end of the shutter, in traversal order. */
  readonly start: readonly ShapeInstance[];
  readonly end: readonly ShapeInstance[];
}

/**
 * Copies the scene image into `into` and draws the trails of the moving shapes over it;
 * returns how many shapes moved. Instances are matched by traversal order, so a pose
 * that adds or removes shapes gets no trails.
 */
export function drawMotionTrails(resources: RenderResources, input: MotionTrailInput, into: RenderTarget): number {
  const { image, camera, convention, start, end } = input;
  drawEffectPass(resources, 'copy', into, { uOffset: [0, 0] }, { uSource: image.colorTextures[0]! });
  if (start.length !== end.length || !image.depthTexture) return 0;
  const moving = start
    .map((s, i) => ({ s, e: end[i]! }))
    // A deforming shape's trail would be swept from its stored mesh, not its pose: it gets none.
    .filter(({ s, e }) => s.shape === e.shape && !s.shape.deforms && !sameMatrix(s.worldMatrix, e.worldMatrix));
  if (moving.length === 0) return 0;
  const { device } = resources;
  const { gl } = device;
  const program = resources.programs.get(motionTrailProgramKey, () => composeMotionTrailProgram());
  const view = camera.viewMatrix();
  const projection = Float32Array.from(convention.projection(camera, into.width / into.height));
  gl.bindFramebuffer(gl.FRAMEBUFFER, into.handle);
  device.state.push({
    depth: { test: false, write: false },
    stencil: { test: false },
    cull: { enabled: true },
    blend: { enabled: true, func: ['one', 'one-minus-src-alpha', 'one', 'one-minus-src-alpha'] },
    colorMask: [true, true, true, true],
    scissor: { enabled: false },
    viewport: [0, 0, into.width, into.height],
  });
  try {
    program.use();
    program.setTexture('uImage', image.colorTextures[0]!.handle);
    program.setTexture('uDepth', image.depthTexture.handle);
    program.set({
      uProjection: projection,
      uOpacity: TRAIL_OPACITY,
      uClip: [camera.near, camera.far],
      uOrthographic: camera.orthographic,
      uReversed: convention.clearDepth === 0,
    });
    for (const { s, e } of moving) {
      // View × world in float64, rounded once: camera-relative like every other pass.
      const modelView0 = mat4.multiply(new Float64Array(16), view, s.worldMatrix);
      const modelView1 = mat4.multiply(new Float64Array(16), view, e.worldMatrix);
      program.set({
        uModelView0: Float32Array.from(modelView0),
        uModelView1: Float32Array.from(modelView1),
        uNormalMatrix0: Float32Array.from(mat3.normalFromMat4(new Float64Array(9), modelView0) ?? mat3.create()),
      });
      // Normals averaged over shared positions: a box's faces then stretch at their edges instead of only moving.
      resources.outlines.draw(s.shape.geometry);
      resources.countDraw(s.shape.geometry.triangleCount);
    }
  } finally {
    device.state.pop();
  }
  return moving.length;
}
