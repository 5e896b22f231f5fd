/**
 * The mirror module: facet shapes under a `PlanarMirror` reflect
 * through the stencil buffer or a texture, shapes under an `EnvironmentMirror` through
 * a dynamic cube map; the main pass mixes the reflections into their surfaces. Give it
 * to a `CoreRenderer` — `Renderer` has it already.
 */
import type { mat4 } from 'gl-matrix';
import { Facet } from '../../scene/facet.js';
import { EnvironmentMirror, PlanarMirror } from '../../scene/mirror.js';
import type { Scene } from '../../scene/scene.js';
import type { Shape } from '../../scene/shape.js';
import { Bumpmap } from '../../scene/surface-shading.js';
import type {
  EffectDeclarations,
  EffectEvaluation,
  EffectExplanation,
  EffectModule,
  EvaluationContext,
  SceneDeclarations,
  TechniqueSlots,
} from '../core/effect-module.js';
import type { Engine } from '../core/engine.js';
import type { OmissionNote } from '../core/explain.js';
import type { FrameServices } from '../core/frame-services.js';
import { PassPlanningError } from '../core/pass-planner.js';
import type { RenderResources } from '../resources/render-resources.js';
import { EnvironmentMapCache } from './environment-map-cache.js';
import { EnvironmentMirrorTechnique, environmentTextures } from './environment-technique.js';
import { type MirrorInstance, StencilMirrorTechnique, mirrorStencil, mirrorStencilBits } from './stencil-technique.js';
import { TextureMirrorTechnique, mirrorTexture } from './texture-technique.js';

/** Planar and environment mirrors. */
export const mirrorEffects: EffectModule = {
  name: 'mirrorEffects',
  install(resources: RenderResources): void {
    resources.addCache('environmentMaps', new EnvironmentMapCache(resources.device, resources.clock));
  },
  inspect: (facts, scene) => new MirrorDeclarations(facts, scene),
};

/**
 * Which planar mirrors the stencil draws and which a texture: as each mirror
 * asks, `auto` taking the stencil where the target has the bits for all of them.
 * Throws when a mirror asks for the stencil and the target has none.
 */
function splitMirrors(
  mirrors: readonly MirrorInstance[],
  stencilBits: number,
): { stencilMirrors: MirrorInstance[]; textureMirrors: MirrorInstance[]; why: string } {
  const bumpedStencil = mirrors.find((m) => m.bumpmap && m.attribute.technique === 'stencil');
  if (bumpedStencil) {
    throw new PassPlanningError(
      `${bumpedStencil.attribute.label()} asks for the stencil technique, but ${bumpedStencil.shape.label()} is under ${bumpedStencil.bumpmap!.label()}: a stencil reflection cannot follow bumped normals; use technique "texture" or "auto"`,
    );
  }
  // A bumped mirror reflects through a texture, which the bumped normals can displace.
  const wantsStencil = mirrors.filter((m) => m.attribute.technique !== 'texture' && !m.bumpmap);
  const fits = mirrorStencilBits(wantsStencil.length) <= stencilBits;
  const forced = mirrors.find((m) => m.attribute.technique === 'stencil');
  if (forced && !fits) {
    throw new PassPlanningError(
      `${forced.attribute.label()} asks for the stencil technique, but the target has ${stencilBits} stencil bits and ${wantsStencil.length} stencil mirror(s) need ${mirrorStencilBits(wantsStencil.length)}; use technique "texture" or "auto"`,
    );
  }
  const stencilMirrors = fits ? wantsStencil : [];
  const textureMirrors = mirrors.filter((m) => !stencilMirrors.includes(m));
  const reasons = new Set(
    textureMirrors.map((m) =>
      m.attribute.technique === 'texture'
        ? 'texture requested by the mirror'
        : m.bumpmap
          ? `auto: ${m.shape.label()} is bump-mapped, and only a texture reflection follows bumped normals`
          : `auto: the target has ${stencilBits} stencil bits`,
    ),
  );
  return { stencilMirrors, textureMirrors, why: [...reasons].join('; ') };
}

/** The mirrors one pre-inspection found; the instances themselves go into the shared facts. */
class MirrorDeclarations implements EffectDeclarations {
  /** Shapes under a PlanarMirror that cannot mirror (not a Facet). */
  private readonly ignored: Shape[] = [];
  readonly peelsTransparency = false;
  readonly depthConvention = undefined;
  readonly lightPasses = false;
  readonly copiesDepth = false;

  constructor(
    private readonly facts: SceneDeclarations,
    private readonly scene: Scene,
  ) {}

  /**
   * Mirrors that may take the stencil (`stencil`, or `auto` without a Bumpmap): their
   * surface mixes in their reflection, copied from the frame, in the shader; a texture
   * mirror's is mixed by the main pass.
   */
  private get stencilMirrors(): MirrorInstance[] {
    return this.facts.mirrors.filter((m) => m.attribute.technique !== 'texture' && !m.bumpmap);
  }

  /**
   * A stencil mirror's reflection copied from the canvas holds sRGB values times alpha,
   * which the shader can decode only where alpha is 1: behind a background that is not
   * opaque the surface is blended over the reflection in linear light instead.
   */
  get blends(): boolean {
    return this.stencilMirrors.some((m) => (m.attribute.background ?? this.scene.background)[3] < 1);
  }

  /** Stencil mirrors copy their reflection from the frame. */
  get copiesColor(): boolean {
    return this.stencilMirrors.length > 0;
  }

  shape(shape: Shape, engine: Engine): boolean {
    const mirror = engine.mono('mirror')?.attribute;
    if (!mirror) return false;
    if (!shape.geometry.isSurface)
      throw new PassPlanningError(
        `${mirror.label()} is on ${shape.label()}, which draws ${shape.geometry.primitive}: a mirror reflects on a surface of triangles (a PlanarMirror on a Facet); keep the mirror attribute off the ${shape.geometry.primitive}`,
      );
    const worldMatrix = Float64Array.from(engine.worldMatrix) as unknown as mat4;
    if (mirror instanceof EnvironmentMirror) this.facts.reflectors.push({ attribute: mirror, shape, worldMatrix });
    else if (mirror instanceof PlanarMirror) {
      const shading = engine.mono('surface-shader')?.attribute;
      const bumpmap = shading instanceof Bumpmap ? shading : undefined;
      if (shape.geometry instanceof Facet)
        this.facts.mirrors.push({ attribute: mirror, shape, worldMatrix, ...(bumpmap ? { bumpmap } : {}) });
      else this.ignored.push(shape);
    }
    return false;
  }

  finish(): void {}

  evaluate({ stencilBits, scene, inspection }: EvaluationContext): EffectEvaluation | null {
    const { mirrors, reflectors } = this.facts;
    if (mirrors.length === 0 && reflectors.length === 0) return null;
    const { stencilMirrors, textureMirrors, why } = splitMirrors(mirrors, stencilBits);
    return {
      infiniteFar: false,
      techniques: (services: FrameServices, slots: TechniqueSlots) => {
        const background = scene.background;
        if (stencilMirrors.length > 0) slots.mainWrites.push(mirrorStencil(stencilMirrors.length));
        slots.mainReads.push(...environmentTextures(reflectors));
        for (const [i, m] of textureMirrors.entries()) slots.mainReads.push(mirrorTexture(m, i));
        if (stencilMirrors.length > 0)
          slots.afterMain.push(new StencilMirrorTechnique(services, stencilMirrors, background));
        if (textureMirrors.length > 0)
          slots.afterMain.push(new TextureMirrorTechnique(services, textureMirrors, background, why));
        if (reflectors.length > 0)
          slots.afterMain.push(new EnvironmentMirrorTechnique(services, reflectors, scene, inspection, background));
      },
      singleLightShading: () => undefined,
    };
  }

  explain(): EffectExplanation {
    const omissions: OmissionNote[] = [];
    if (this.facts.mirrors.length === 0)
      omissions.push({ what: 'StencilMirrorTechnique', why: 'no facet shape is under a PlanarMirror' });
    for (const shape of this.ignored)
      omissions.push({
        what: `the mirror ${shape.label()}`,
        why: 'a PlanarMirror reflects only on Facet geometry (one plane); this shape is drawn as a surface',
      });
    return { header: [], notes: [], omissions };
  }
}
