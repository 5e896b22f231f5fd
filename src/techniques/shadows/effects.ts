/**
 * The shadow module: `ShadowCasting`/`Shadowed` found by the
 * pre-inspection, a technique chosen per light (shadow map, shadow volume, soft shadow
 * map), merged lookups in the main pass, and the shadow lines of `explain()`.
 * Give it to a `CoreRenderer` — `Renderer` has it already.
 */
import type { Camera } from '../../scene/camera.js';
import type { Shape } from '../../scene/shape.js';
import type {
  EffectDeclarations,
  EffectEvaluation,
  EffectExplanation,
  EffectModule,
  EvaluationContext,
  TechniqueSlots,
} from '../core/effect-module.js';
import type { Engine } from '../core/engine.js';
import type { OmissionNote } from '../core/explain.js';
import type { FrameServices } from '../core/frame-services.js';
import type { Inspection } from '../core/inspection.js';
import type { RenderResources } from '../resources/render-resources.js';
import { ShadowDeclarations, type ShadowedLight, type SkippedShadow } from './declarations.js';
import { ShadowMapCache } from './map-cache.js';
import { ShadowMapTechnique } from './map-technique.js';
import { ReflectedShadowVolumeTechnique } from './reflected-volume-technique.js';
import { chooseShadowTechnique, mayChooseShadowVolume, type ShadowChoice } from './technique-choice.js';
import { ShadowVolumeCache } from './volume-cache.js';
import { ShadowVolumeTechnique } from './volume-technique.js';

/** Options of the shadow module. */
export interface ShadowEffectsOptions {
  /**
   * Apply shadow maps in the main pass's shading instead of a light pass per shadowed
   * light; default true. Up to four lights per frame are merged; shadow volumes
   * always need their own light pass. Off only to measure the difference.
   */
  readonly mergeShadowLookups?: boolean;
}

/** Most shadow maps merged into one shading program: each takes up to three texture units. */
const MAX_MERGED_SHADOWS = 4;

const techniqueClassNames: Record<ShadowChoice['technique'], string> = {
  'shadow-map': 'ShadowMapTechnique',
  'shadow-volume': 'ShadowVolumeTechnique',
  'soft-shadow-map': 'SoftShadowMapTechnique',
};

/** The shadow module with these options. */
export function shadowEffectsWith(options: ShadowEffectsOptions): EffectModule {
  const merge = options.mergeShadowLookups ?? true;
  return {
    name: 'shadowEffects',
    install(resources: RenderResources): void {
      resources.addCache('shadowMaps', new ShadowMapCache(resources.device, resources.clock));
      // A volume is for one light position: one that a frame did not use is stale.
      resources.addCache('shadowVolumes', new ShadowVolumeCache(resources.device, resources.clock), 1);
    },
    inspect: () => new ShadowEffectDeclarations(merge),
  };
}

/** Shadows by shadow maps, shadow volumes and soft shadow maps, chosen per light; lookups merged into the main pass. */
export const shadowEffects: EffectModule = /* @__PURE__ */ shadowEffectsWith({});

/** The shadows one pre-inspection found. */
class ShadowEffectDeclarations implements EffectDeclarations {
  private readonly collected = new ShadowDeclarations();
  private shadows: { lights: ShadowedLight[]; skipped: SkippedShadow[] } = { lights: [], skipped: [] };
  /** The last evaluation's choices, for explain(). */
  private choices: readonly { shadow: ShadowedLight; choice: ShadowChoice }[] = [];
  readonly depthConvention = undefined;

  constructor(private readonly merge: boolean) {}

  readonly peelsTransparency = false;

  shape(shape: Shape, engine: Engine): boolean {
    this.collected.collect(shape, engine);
    return false;
  }

  finish(inspection: Inspection): void {
    if (!this.collected.empty) this.shadows = this.collected.resolve(inspection);
  }

  readonly blends = false;
  readonly copiesDepth = false;

  get lightPasses(): boolean {
    const { lights } = this.shadows;
    if (lights.length === 0) return false;
    // Merged map lookups shade in the main pass; unmerged maps and shadow volumes add light passes.
    if (!this.merge || lights.length > MAX_MERGED_SHADOWS) return true;
    return lights.some(mayChooseShadowVolume);
  }

  evaluate({ camera, stencilBits, facts }: EvaluationContext): EffectEvaluation | null {
    const choices = this.shadows.lights.map((shadow) => ({
      shadow,
      choice: chooseShadowTechnique(shadow, camera, stencilBits, facts.mirrors, facts.reflectors),
    }));
    this.choices = choices;
    if (choices.length === 0) return null;
    const merge = this.merge;
    return {
      infiniteFar: choices.some((c) => c.choice.technique === 'shadow-volume'),
      techniques(services: FrameServices, slots: TechniqueSlots): void {
        let mergedCount = 0;
        for (const { shadow, choice } of choices) {
          if (choice.technique === 'shadow-volume') {
            slots.afterMain.push(new ShadowVolumeTechnique(services, shadow, choice.why));
            // After the mirror techniques, which name their reflected views when they start.
            if (slots.reflected) slots.overOpaque.push(new ReflectedShadowVolumeTechnique(services, shadow));
            continue;
          }
          const soft = choice.technique === 'soft-shadow-map';
          const merged = merge && mergedCount < MAX_MERGED_SHADOWS;
          if (merged) {
            mergedCount++;
            slots.mainReads.push(...ShadowMapTechnique.textures(shadow.light, soft));
          }
          slots.afterMain.push(new ShadowMapTechnique(services, shadow, choice.why, { soft, merged }));
        }
      },
      singleLightShading: () => undefined,
    };
  }

  explain(camera: Camera): EffectExplanation {
    const header =
      this.choices.some((c) => c.choice.technique === 'shadow-volume') && !camera.orthographic
        ? ['projection: no far plane (shadow volumes reach infinity)']
        : [];
    header.push(
      ...this.choices.map(
        ({ shadow, choice }) =>
          `shadow: ${shadow.light.label()} by ${techniqueClassNames[choice.technique]} (${choice.why})`,
      ),
    );
    const omissions: OmissionNote[] = [];
    if (this.shadows.lights.length === 0 && this.shadows.skipped.length === 0) {
      omissions.push({ what: 'shadow techniques', why: 'no ShadowCasting or Shadowed in the scene' });
    }
    for (const { light, why } of this.shadows.skipped) omissions.push({ what: `the shadow of ${light.label()}`, why });
    return { header, notes: [], omissions };
  }
}
