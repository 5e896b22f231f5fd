/**
 * The physically based shading module: the local technique of `PBRShading`. It is a
 * module of its own so that bundles which never declare PBR carry none of its code, and
 * a scene without a `PBRShading` compiles no PBR program. Give it to a `CoreRenderer` —
 * `Renderer` has it already.
 */
import type { Attribute } from '../../scene/attribute.js';
import { InvalidValueError } from '../../scene/errors.js';
import { EnvironmentLight } from '../../scene/environment-light.js';
import { PBRShading } from '../../scene/pbr-shading.js';
import type { Shape } from '../../scene/shape.js';
import type {
  EffectDeclarations,
  EffectEvaluation,
  EffectExplanation,
  EffectModule,
  EvaluationContext,
} from '../core/effect-module.js';
import type { Engine } from '../core/engine.js';
import type { RenderResources } from '../resources/render-resources.js';
import { EnvironmentCaptureTechnique, environmentCaptureTexture } from './environment-capture-technique.js';
import { EnvironmentLightingCache } from './environment-lighting.js';
import { PBRShader } from './pbr-shader.js';
import type { Shader } from './shader.js';

/** Physically based shading (glTF 2.0 metallic-roughness). */
export const pbrEffects: EffectModule = {
  name: 'pbrEffects',
  install(resources: RenderResources): void {
    // Lazy: no texture or program until an environment light reaches a PBR shape.
    resources.addCache(
      'environmentLighting',
      new EnvironmentLightingCache(resources.device, resources.clock, resources.programs),
    );
  },
  inspect: () => new PBRDeclarations(),
  shader(attribute: Attribute, resources: RenderResources): Shader | null {
    return attribute instanceof PBRShading ? new PBRShader(resources, attribute) : null;
  },
};

/** The PBR shapes one pre-inspection found. */
class PBRDeclarations implements EffectDeclarations {
  private shapes = 0;
  private environments = 0;
  /** Environment lights captured from the scene that reach a PBR shape. */
  private readonly captured = new Set<EnvironmentLight>();
  readonly peelsTransparency = false;
  readonly depthConvention = undefined;
  readonly lightPasses = false;
  readonly blends = false;
  readonly copiesDepth = false;

  shape(shape: Shape, engine: Engine): boolean {
    const shadings = engine.monoStack('surface-shader');
    const shading = shadings[shadings.length - 1]?.attribute;
    // Lines and points are drawn unlit: of a PBRShading only the alpha cutoff applies to them.
    if (!(shading instanceof PBRShading) || !shape.geometry.isSurface) return false;
    if (!shape.geometry.uvs) {
      const map = (['metallicRoughnessMap', 'occlusionMap', 'emissiveMap', 'normalMap'] as const).find((m) =>
        shading.map(m),
      );
      if (map) {
        throw new InvalidValueError(
          shape.label(),
          'geometry',
          `is under ${shading.label()}, whose ${map} needs texture coordinates; give the mesh uvs or leave the map out`,
        );
      }
    }
    const environments = engine.poly('light').filter((a) => a.attribute instanceof EnvironmentLight);
    if (environments.length > 1) {
      throw new InvalidValueError(
        shape.label(),
        'lights',
        `are reached by ${environments[0]!.attribute.label()} and ${environments[1]!.attribute.label()} under ${shading.label()}; one environment light may light a shape`,
      );
    }
    if (environments.length === 1) {
      this.environments++;
      const light = environments[0]!.attribute as EnvironmentLight;
      if (light.capture) this.captured.add(light);
    }
    this.shapes++;
    return false;
  }

  finish(): void {}

  evaluate({ scene, inspection }: EvaluationContext): EffectEvaluation | null {
    if (this.captured.size === 0) return null;
    const lights = [...this.captured];
    return {
      infiniteFar: false,
      rendersReflectedViews: true,
      techniques: (services, slots) => {
        const captures = lights.map(environmentCaptureTexture);
        slots.mainReads.push(...captures);
        // Mirrors may show capture-lit shapes: their views come after the captures, also in the first frame.
        services.reflectionReads.push(...captures);
        slots.afterMain.push(new EnvironmentCaptureTechnique(services, lights, scene, inspection, scene.background));
      },
      singleLightShading: () => undefined,
    };
  }

  explain(): EffectExplanation {
    const n = this.shapes;
    const notes =
      n > 0
        ? [
            `note: PBRShader for PBRShading draws ${n} shape instance${n === 1 ? '' : 's'} with glTF's metallic-roughness BRDF in every shading pass: all lights, their shadows, reflections`,
            ...(this.environments > 0
              ? [
                  `note: ${this.environments} of them lit by an environment light: prefiltered specular cube, irradiance cube and BRDF table, made on the GPU once per environment version`,
                ]
              : []),
            ...(this.captured.size > 0
              ? [
                  `note: ${this.captured.size} environment light${this.captured.size === 1 ? ' is' : 's are'} captured from the scene into a cube (6 passes), again only when the scene changes`,
                ]
              : []),
          ]
        : [];
    return { header: [], notes, omissions: [] };
  }
}
