/** Which NPR shader evaluates a surface-shading attribute; see npr-shader.ts for what they share. */
import type { Attribute } from '../../scene/attribute.js';
import { EdgeEnhancement, GoochShading, HatchingShading } from '../../scene/npr-shading.js';
import { ToonShading } from '../../scene/surface-shading.js';
import { EdgeEnhancementShader } from './edge-enhancement-shader.js';
import { GoochShader } from './gooch-shader.js';
import { HatchingShader } from './hatching-shader.js';
import type { RenderResources } from '../resources/render-resources.js';
import type { Shader } from './shader.js';
import { ToonShader } from './toon-shader.js';

/** The class name of the NPR shader that evaluates `attribute`, or undefined when it is no NPR shading. */
export function nprShaderName(attribute: Attribute | undefined): string | undefined {
  if (attribute instanceof ToonShading) return 'ToonShader';
  if (attribute instanceof GoochShading) return 'GoochShader';
  if (attribute instanceof HatchingShading) return 'HatchingShader';
  if (attribute instanceof EdgeEnhancement) return 'EdgeEnhancementShader';
  return undefined;
}

/** The NPR shader of a surface-shading attribute, or null when it is no NPR shading. */
export function makeNprShader(attribute: Attribute, resources: RenderResources): Shader | null {
  if (attribute instanceof ToonShading) return new ToonShader(resources, attribute);
  if (attribute instanceof GoochShading) return new GoochShader(resources, attribute);
  if (attribute instanceof HatchingShading) return new HatchingShader(resources, attribute);
  if (attribute instanceof EdgeEnhancement) return new EdgeEnhancementShader(resources, attribute);
  return null;
}
