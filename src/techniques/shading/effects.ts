/**
 * The surface-shading module: the local techniques of `Bumpmap`,
 * `ToonShading`, `GoochShading`, `HatchingShading` and `EdgeEnhancement`, and the
 * image-based edge enhancement that draws the latter's lines. One surface shading
 * applies per shape: the innermost. Give it to a `CoreRenderer` — `Renderer` has it
 * already.
 */
import type { Attribute } from '../../scene/attribute.js';
import { InvalidValueError } from '../../scene/errors.js';
import type { Material } from '../../scene/material.js';
import { EdgeEnhancement } from '../../scene/npr-shading.js';
import type { Shape } from '../../scene/shape.js';
import { Bumpmap } from '../../scene/surface-shading.js';
import type {
  EffectDeclarations,
  EffectEvaluation,
  EffectExplanation,
  EffectModule,
  SceneDeclarations,
  TechniqueSlots,
} from '../core/effect-module.js';
import type { Engine } from '../core/engine.js';
import type { OmissionNote } from '../core/explain.js';
import type { FrameServices } from '../core/frame-services.js';
import type { RenderResources } from '../resources/render-resources.js';
import { BumpShader, combinedBumpmaps, MAX_COMBINED_BUMPMAPS } from './bump-shader.js';
import { PassPlanningError } from '../core/pass-planner.js';
import { EdgeEnhancementTechnique } from './edge-enhancement-technique.js';
import { makeNprShader, nprShaderName } from './npr-shaders.js';
import type { Shader } from './shader.js';

/** Bump mapping, the NPR shadings and edge enhancement. */
export const shadingEffects: EffectModule = {
  name: 'shadingEffects',
  install(): void {},
  inspect: (facts) => new ShadingDeclarations(facts),
  shader(attribute: Attribute, resources: RenderResources): Shader | null {
    if (attribute instanceof Bumpmap) return new BumpShader(resources, attribute);
    return makeNprShader(attribute, resources);
  },
};

const plural = (n: number, one: string, many: string) => `${n} ${n === 1 ? one : many}`;

/** The surface shadings one pre-inspection found. */
class ShadingDeclarations implements EffectDeclarations {
  /** Shape instances by the NPR shader that draws them (NPR shaders ignore shadows). */
  private readonly nprShapes = new Map<string, number>();
  private edgeEnhancedShapes = 0;
  /** Of those, the transparent ones, which get no lines: the lines belong to the opaque image. */
  private edgeEnhancedGlass = 0;
  /** The last evaluation's edge technique, which knows the transparent CSG shapes it drew lines on. */
  private technique: EdgeEnhancementTechnique | null = null;
  private bumpedShapes = 0;
  /** Shape instances under more than one surface shading: the innermost draws them. */
  private overridden = 0;
  private overriddenExample: { shape: Shape; inner: Attribute; outer: Attribute } | undefined;
  readonly peelsTransparency = false;
  readonly depthConvention = undefined;
  readonly lightPasses = false;
  readonly blends = false;
  readonly copiesDepth = false;

  constructor(private readonly facts: SceneDeclarations) {}

  shape(shape: Shape, engine: Engine): boolean {
    const shadings = engine.monoStack('surface-shader');
    const shading = shadings[shadings.length - 1]?.attribute;
    if (!shading) return false;
    const npr = nprShaderName(shading);
    if (npr) this.nprShapes.set(npr, (this.nprShapes.get(npr) ?? 0) + 1);
    if (shading instanceof EdgeEnhancement) {
      this.edgeEnhancedShapes++;
      const material = engine.mono('material')?.attribute as Material | undefined;
      if (material && material.alpha < 1 && !engine.mono('alternative')) this.edgeEnhancedGlass++;
      if (!this.facts.edgeEnhancements.includes(shading)) this.facts.edgeEnhancements.push(shading);
    }
    // Bumpmaps naming their lights combine with those directly around them.
    const combined = combinedBumpmaps(shadings.map((s) => s.attribute));
    if (combined.length > MAX_COMBINED_BUMPMAPS) {
      throw new PassPlanningError(
        `${shape.label()} is under ${combined
          .slice()
          .reverse()
          .map((b) => b.label())
          .join(
            ', ',
          )}, nested Bumpmaps naming their lights: one shape combines at most ${MAX_COMBINED_BUMPMAPS}; give the lights of one to another`,
      );
    }
    const applying = Math.max(1, combined.length);
    if (shadings.length > applying) {
      this.overridden++;
      this.overriddenExample ??= {
        shape,
        inner: shadings[shadings.length - 1]!.attribute,
        outer: shadings[shadings.length - 1 - applying]!.attribute,
      };
    }
    if (shading instanceof Bumpmap) {
      if (!shape.geometry.uvs) {
        throw new InvalidValueError(
          shape.label(),
          'geometry',
          `is under ${shading.label()}, which needs texture coordinates to place its normal map; give the mesh uvs`,
        );
      }
      this.bumpedShapes++;
    }
    return false;
  }

  finish(): void {}

  evaluate(): EffectEvaluation | null {
    if (this.edgeEnhancedShapes === 0) return null;
    return {
      infiniteFar: false,
      techniques: (services: FrameServices, slots: TechniqueSlots) => {
        // Before alternatives and transparency: the lines belong to the opaque image, which they blend over.
        const technique = new EdgeEnhancementTechnique(services, this.facts.edgeEnhancements, this.edgeEnhancedShapes);
        slots.overOpaque.push(technique);
        // Transparent CSG is peeled: its lines are drawn on each layer, with the layer.
        if (this.edgeEnhancedGlass > 0 && slots.peeled) slots.peeledOverlays.push(technique);
        this.technique = technique;
      },
      singleLightShading: () => undefined,
    };
  }

  explain(): EffectExplanation {
    const omissions: OmissionNote[] = [];
    if (this.edgeEnhancedShapes === 0)
      omissions.push({ what: 'EdgeEnhancementTechnique', why: 'no shape is under an EdgeEnhancement' });
    const header: string[] = [];
    if (this.nprShapes.size > 0) {
      const drawn = [...this.nprShapes].map(
        ([shader, n]) => `${shader} draws ${plural(n, 'shape instance', 'shape instances')}`,
      );
      header.push(
        `note: ${drawn.join(', ')}; NPR shading ignores shadows: lit by every light in the main pass, no part in light passes`,
      );
    }
    const notes: string[] = [];
    // Transparent CSG solids get lines on each peeled layer; other glass gets none.
    const layered = Math.min(this.edgeEnhancedGlass, this.technique?.layeredShapeCount ?? 0);
    if (layered > 0) {
      notes.push(
        `note: EdgeEnhancement draws the lines of every peeled depth layer of transparent CSG solids (${plural(layered, 'shape instance', 'shape instances')}): each layer's surfaces get their own normal-and-depth image, and the lines are composited with the layer, in the camera's view and in every reflected view that peels them (stencil and texture mirrors, cube faces)`,
      );
    }
    if (this.edgeEnhancedGlass > layered) {
      notes.push(
        `note: EdgeEnhancement draws no lines on ${plural(this.edgeEnhancedGlass - layered, 'transparent shape instance', 'transparent shape instances')}: its lines belong to the opaque image, which transparency blends over`,
      );
    }
    const example = this.overriddenExample;
    if (example) {
      const n = this.overridden;
      notes.push(
        `note: one surface shading per shape: ${n} shape instance${n === 1 ? ' is' : 's are'} under several, and the innermost draws ${n === 1 ? 'it' : 'them'} (${example.shape.label()}: ${example.inner.label()}; ${example.outer.label()} further out does not apply)`,
      );
    }
    if (this.bumpedShapes > 0) {
      notes.push(
        `note: BumpShader for Bumpmap draws ${plural(this.bumpedShapes, 'shape instance', 'shape instances')} with bumped normals in every shading pass: all lights, their shadows, reflections`,
      );
    }
    return { header, notes, omissions };
  }
}
