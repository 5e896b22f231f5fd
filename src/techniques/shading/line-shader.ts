/**
 * Draws meshes of line segments and points (glTF LINES, LINE_STRIP, LINE_LOOP, POINTS)
 * unlit: a line or a point has no normal to light, so it shows its base colour —
 * material diffuse × texture × vertex colour, with the material's alpha — once, in the
 * full-shading pass of every view (camera, reflections, cube faces). Light passes add
 * nothing to it. The StandardShader hands it every such shape, whatever surface shading
 * is in effect, since Bumpmap, PBR and the NPR shaders shade surfaces; of a `PBRShading`
 * only the alpha cutoff applies (glTF MASK).
 */
import type { Material } from '../../scene/material.js';
import { PBRShading } from '../../scene/pbr-shading.js';
import { composeUnlitLineProgram, unlitLineFeatureKey } from '../../shaders/unlit-line-program.js';
import type { DrawItem } from '../core/draw-item.js';
import type { PassView } from '../core/pass-view.js';
import { deformFeaturesOf } from '../resources/deformation-cache.js';
import { VertexStreams } from '../resources/mesh-buffers.js';
import type { RenderResources } from '../resources/render-resources.js';
import type { ShadingOptions } from './options.js';
import { Shader } from './shader.js';

/** Evaluates line and point meshes with the unlit program. */
export class LineShader extends Shader {
  private readonly modelView = new Float32Array(16);
  private readonly diffuse = new Float32Array(3);
  private readonly spriteUvs = new Float32Array([1, 0, 0, 0, 1, 0, 0, 0, 1]);

  /** `linearDiffuse`: a material's diffuse colour in linear light, from the standard shader's cache of them. */
  constructor(
    private readonly resources: RenderResources,
    private readonly linearDiffuse: (material: Material) => ArrayLike<number>,
  ) {
    super();
  }

  /** @inheritdoc */
  get label(): string {
    return 'LineShader';
  }

  /** @inheritdoc */
  eval(item: DrawItem, view: PassView, options: ShadingOptions): void {
    // Unlit: all of its colour is drawn in the full-shading pass. Sorted transparency draws
    // a double-sided shape's back, then its front; a line has one side, drawn with the front.
    if (options.singleLight || options.faces === 'back') return;
    const { shape, material } = item;
    const geometry = shape.geometry;
    const points = geometry.primitive === 'points';
    // Points without uvs show the texture across each point (three.js's PointsMaterial).
    const spriteUvs = points && !geometry.uvs;
    const texture = item.texture && (geometry.uvs || spriteUvs) ? this.resources.textures.get(item.texture) : null;
    const deform = deformFeaturesOf(shape);
    const cutoff = alphaCutoffOf(item);
    const features = {
      points,
      diffuseMap: texture !== null,
      spriteUvs: spriteUvs && texture !== null,
      vertexColors: geometry.colors !== undefined,
      output: view.output,
      fragmentDepth: view.fragmentDepth,
      opaque: options.opaque,
      alphaCutoff: cutoff !== undefined,
      depthPeel: options.peel !== undefined,
      ...(deform ? { deform } : {}),
    };
    const program = this.resources.programs.get(unlitLineFeatureKey(features), () => composeUnlitLineProgram(features));
    program.use();
    this.modelView.set(item.float32?.modelView ?? item.modelView);
    this.diffuse.set(this.linearDiffuse(material));
    program.set({
      uModelView: this.modelView,
      uProjection: view.projection,
      uDiffuse: this.diffuse,
      uAlpha: material.alpha,
    });
    if (view.fragmentDepth !== 'none') program.set({ uFragmentDepth: view.fragmentDepthCoefficients });
    if (features.points) program.set({ uPointSize: geometry.pointSize });
    if (cutoff !== undefined) program.set({ uAlphaCutoff: cutoff });
    if (texture) program.setTexture('uDiffuseMap', texture.handle);
    if (texture && spriteUvs) {
      // [a, b, c, d, e, f] as the columns of a 3 × 3 matrix.
      const t = geometry.spriteUvTransform;
      const m = this.spriteUvs;
      m[0] = t[0]!;
      m[1] = t[1]!;
      m[3] = t[2]!;
      m[4] = t[3]!;
      m[6] = t[4]!;
      m[7] = t[5]!;
      program.set({ uSpriteUvTransform: m });
    }
    if (options.peel) {
      program.set({ uPeelFarther: options.peel.farther, uPeelEpsilon: options.peel.epsilon });
      program.setTexture('uPeelDepth', options.peel.depth);
    }
    const skin = this.resources.deformations.bind(program, shape, deform);
    const streams =
      (texture && !spriteUvs ? VertexStreams.uvs : 0) | (geometry.colors ? VertexStreams.colors : 0) | skin;
    this.resources.meshes.draw(geometry, streams);
    this.resources.countDraw(0);
  }
}

/**
 * The alpha cutoff of the surface shading in effect (a `PBRShading` with `alphaCutoff`, as
 * a glTF MASK material imports): a line has no surface to light, but its texels and
 * vertex colours are cut as the surface's would be.
 */
function alphaCutoffOf(item: DrawItem): number | undefined {
  const shading = item.shading[item.shading.length - 1];
  return shading instanceof PBRShading ? shading.alphaCutoff : undefined;
}
