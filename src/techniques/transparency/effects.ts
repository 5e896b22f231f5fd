/**
 * The transparency module: shapes whose material alpha is below 1 are drawn
 * after the opaque image, sorted or by depth peeling as the scene's transparency
 * settings ask, and shapes under an `Alternative` are shown transparently where they
 * hide each other. Give it to a `CoreRenderer` — `Renderer` has it already.
 */
import { Alternative } from '../../scene/alternative.js';
import type { Material } from '../../scene/material.js';
import type { Shape } from '../../scene/shape.js';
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
import { AlternativeDeclarations, type AlternativeGroup, AlternativeTechnique } from './alternative-technique.js';
import { DepthPeelingTechnique } from './depth-peeling-technique.js';
import { TransparencyTechnique } from './sorted-technique.js';

/** Sorted transparency, depth peeling and alternatives. */
export const transparencyEffects: EffectModule = {
  name: 'transparencyEffects',
  install(): void {},
  inspect: (facts) => new TransparencyDeclarations(facts),
};

/** The transparent shapes and alternatives one pre-inspection found. */
class TransparencyDeclarations implements EffectDeclarations {
  private readonly collected = new AlternativeDeclarations();
  /** The Alternatives by id, in the order met. */
  private alternatives: AlternativeGroup[] = [];
  readonly peelsTransparency = false;
  readonly depthConvention = undefined;
  readonly lightPasses = false;

  constructor(private readonly facts: SceneDeclarations) {}

  shape(_shape: Shape, engine: Engine, claimed: boolean): boolean {
    const alternative = engine.mono('alternative')?.attribute;
    const material = engine.mono('material')?.attribute as Material | undefined;
    if (alternative instanceof Alternative) this.collected.collect(alternative);
    else if (material && material.alpha < 1 && !claimed) this.facts.transparentShapes++;
    return false;
  }

  finish(): void {
    this.alternatives = this.collected.list;
  }

  private get peels(): boolean {
    return this.facts.transparency === 'depth-peeling' || this.facts.peeledByModule;
  }

  get blends(): boolean {
    return this.facts.transparentShapes > 0 || this.alternatives.length > 0;
  }

  /** Depth peeling and alternatives copy the frame's depth into textures. */
  get copiesDepth(): boolean {
    return (
      this.alternatives.length > 0 || (this.facts.transparentShapes > 0 && this.facts.transparency === 'depth-peeling')
    );
  }

  evaluate({ stencilBits, scene }: EvaluationContext): EffectEvaluation | null {
    const { transparentShapes, peeledByModule } = this.facts;
    if (transparentShapes === 0 && !peeledByModule && this.alternatives.length === 0) return null;
    return {
      infiniteFar: false,
      techniques: (services: FrameServices, slots: TechniqueSlots) => {
        if (this.alternatives.length > 0)
          slots.transparent.push(new AlternativeTechnique(services, this.alternatives, stencilBits));
        if (slots.peeled) {
          // Transparent CSG exists per pixel only, so the whole frame's transparency is peeled with it (§7.5).
          slots.transparent.push(
            new DepthPeelingTechnique(
              services,
              transparentShapes,
              scene.transparency,
              scene,
              slots.peeled,
              slots.peeledOverlays,
            ),
          );
        } else if (transparentShapes > 0) {
          slots.transparent.push(
            scene.transparency.technique === 'depth-peeling'
              ? new DepthPeelingTechnique(services, transparentShapes, scene.transparency, scene)
              : new TransparencyTechnique(services, transparentShapes),
          );
        }
      },
      singleLightShading: () => undefined,
    };
  }

  explain(): EffectExplanation {
    const { transparentShapes, peeledByModule, mirrors, reflectors } = this.facts;
    const omissions: OmissionNote[] = [];
    if (transparentShapes === 0 && !peeledByModule)
      omissions.push({
        what: this.peels ? 'DepthPeelingTechnique' : 'TransparencyTechnique',
        why: 'no shape has material alpha < 1',
      });
    if (this.alternatives.length === 0)
      omissions.push({ what: 'AlternativeTechnique', why: 'no shape is under an Alternative' });
    const notes: string[] = [];
    const reflected = mirrors.length > 0 || reflectors.length > 0;
    if (reflected && this.peels && transparentShapes > 0)
      notes.push(
        "note: glass is peeled in the camera's view only; reflected views draw their glass sorted back to front",
      );
    if (reflected && this.alternatives.length > 0)
      notes.push(
        "note: alternatives find their front layer in the camera's view only; reflected views blend every face they see with the alternative's alpha",
      );
    return { header: [], notes, omissions };
  }
}
