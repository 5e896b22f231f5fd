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
import type { EffectDeclarations, EffectExplanation, EffectModule } from '../core/effect-module.js';
import type { Engine } from '../core/engine.js';
import type { RenderResources } from '../resources/render-resources.js';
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
  readonly peelsTransparency = false;
  readonly depthConvention = undefined;
  readonly lightPasses = false;
  readonly blends = false;
  readonly copiesDepth = false;

  shape(shape: Shape, engine: Engine): boolean {
    const shadings = engine.monoStack('surface-shader');
    const shading = shadings[shadings.length - 1]?.attribute;
    if (!(shading instanceof PBRShading)) return false;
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
    if (environments.length === 1) this.environments++;
    this.shapes++;
    return false;
  }

  finish(): void {}

  evaluate(): null {
    return null;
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
          ]
        : [];
    return { header: [], notes, omissions: [] };
  }
}
