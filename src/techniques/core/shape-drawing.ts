/**
 * How a shading pass draws a shape by default: with its local technique, told which
 * lights the pass adds, which merged shadow lookups and which reflection apply to it.
 * Techniques that draw otherwise do so in their own `render`.
 */
import type { Light } from '../../scene/light.js';
import type { Shape } from '../../scene/shape.js';
import type { ReflectionLookup } from '../mirrors/reflection-lookup.js';
import type { ShadingOptions } from '../shading/options.js';
import type { ShadowMapLookup } from '../shadows/lookup.js';
import { type DrawItem, isPlacedAt } from './draw-item.js';
import type { EffectEvaluation } from './effect-module.js';
import type { Engine } from './engine.js';
import type { FrameServices } from './frame-services.js';
import { colorModeOrder } from './pass-declaration.js';
import type { OpaqueSorter } from './state-sorting.js';
import type { ActivePass } from './technique.js';

/** Draws `shape` at `engine`'s place in `pass`; `sorter` takes the main pass's opaque shapes when state sorting is on. */
export function drawShape(
  services: FrameServices,
  evaluations: readonly EffectEvaluation[],
  shape: Shape,
  engine: Engine,
  pass: ActivePass,
  sorter?: OpaqueSorter,
): void {
  const passView = pass.declaration.view;
  const item = (passView ? services.itemsFor(passView) : services.items).collect(shape, engine);
  const colorWrite = (pass.declaration.writes ?? []).find((w) => w.kind === 'color');
  const opaque = colorWrite?.kind !== 'color' || colorModeOrder[colorWrite.mode] <= colorModeOrder.add;
  const reflection = services.reflections.size > 0 ? reflectionOf(item, services, passView !== undefined) : undefined;
  if (pass.type === 'full-shading') {
    const merged = services.mergedShadows.size > 0 ? mergedShadowsOf(item, services) : undefined;
    // Light passes add claimed lights in the camera's view only: a pass with a view of its own (a reflection) keeps them.
    const excludedLights = passView ? undefined : services.claimedLights;
    const shading = {
      opaque,
      ...(excludedLights ? { excludedLights } : {}),
      ...(merged ? { shadowedLights: merged } : {}),
      ...(reflection ? { reflection } : {}),
    };
    if (sorter?.accepts(item, pass, shading)) sorter.add(item, pass, shading);
    else services.shade(item, pass, shading);
  } else if (pass.type === 'single-light' && pass.declaration.light) {
    const light = pass.declaration.light;
    const shadow = item.shadowedBy.includes(light) ? services.shadowLookups.get(light) : undefined;
    let extra: Partial<ShadingOptions> = {};
    for (const evaluation of evaluations)
      extra = { ...extra, ...evaluation.singleLightShading(item, shape, engine, pass, passView ?? services.view) };
    services.shade(item, pass, {
      opaque,
      singleLight: light,
      ...(shadow ? { shadow } : {}),
      ...(reflection ? { reflection } : {}),
      ...extra,
    });
  } else {
    throw new TypeError(
      `${pass.owner.label}: pass "${pass.name}" is ${pass.type}, which the StandardShader does not draw; the technique must draw it in render()`,
    );
  }
}

/**
 * The reflection texture of `item` when it is a mirror drawn that way. A texture
 * mirror's image is aligned with the camera's screen, so other views (a reflection,
 * a cube face) show it as a plain surface.
 */
function reflectionOf(item: DrawItem, services: FrameServices, otherView: boolean): ReflectionLookup | undefined {
  const candidates = services.reflections.get(item.shape);
  if (!candidates) return undefined;
  const found = candidates.find((c) =>
    isPlacedAt({ shape: item.shape, worldMatrix: c.worldMatrix }, item.shape, item.worldMatrix),
  )?.lookup;
  return found && (found.kind === 'cube' || !otherView) ? found : undefined;
}

/** The merged shadow maps of the lights whose shadow `item` receives, or undefined for none. */
export function mergedShadowsOf(item: DrawItem, services: FrameServices): Map<Light, ShadowMapLookup> | undefined {
  let result: Map<Light, ShadowMapLookup> | undefined;
  for (const light of item.shadowedBy) {
    const lookup = services.mergedShadows.get(light);
    if (lookup) (result ??= new Map()).set(light, lookup);
  }
  return result;
}
