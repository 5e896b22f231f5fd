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
import { type DrawItem, type RecordedShape, isPlacedAt } from './draw-item.js';
import type { EffectEvaluation } from './effect-module.js';
import type { Engine } from './engine.js';
import type { FrameServices } from './frame-services.js';
import { colorModeOrder, type PassDeclaration } from './pass-declaration.js';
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
  drawItem(services, evaluations, item, engine, pass, sorter);
}

/** Draws a shape instance recorded by an earlier traversal in a full-shading `pass`, as `drawShape` would. */
export function drawRecordedShape(
  services: FrameServices,
  instance: RecordedShape,
  pass: ActivePass,
  sorter?: OpaqueSorter,
): void {
  const passView = pass.declaration.view;
  const item = (passView ? services.itemsFor(passView) : services.items).collectInstance(instance);
  drawItem(services, [], item, undefined, pass, sorter);
}

/** Draws `item`; `engine` (the traversal's state) is needed by single-light passes only. */
function drawItem(
  services: FrameServices,
  evaluations: readonly EffectEvaluation[],
  item: DrawItem,
  engine: Engine | undefined,
  pass: ActivePass,
  sorter: OpaqueSorter | undefined,
): void {
  const passView = pass.declaration.view;
  const { shape } = item;
  const opaque = writesOpaque(pass.declaration);
  const reflection = services.reflections.size > 0 ? reflectionOf(item, services, pass) : undefined;
  if (pass.type === 'full-shading') {
    // A pass with a view of its own (a reflection) keeps the camera's claimed lights, with their shadows, but those its own light passes add.
    const ownLights = passView !== undefined || services.passesShadingClaimedLights.has(pass.name);
    const claimed = ownLights ? services.claimedLightsIn.get(pass.name) : services.claimedLights;
    // No light claimed is none to exclude: the draw then takes one of the frozen options.
    const excludedLights = claimed && claimed.size > 0 ? claimed : undefined;
    const merged = services.mergedShadowsOf(item, !ownLights);
    const shading =
      excludedLights || merged || reflection
        ? {
            opaque,
            ...(excludedLights ? { excludedLights } : {}),
            ...(merged ? { shadowedLights: merged } : {}),
            ...(reflection ? { reflection } : {}),
          }
        : opaque
          ? opaqueShading
          : blendedShading;
    if (sorter?.accepts(item, pass, shading)) sorter.add(item, pass, shading);
    else services.shade(item, pass, shading);
  } else if (pass.type === 'single-light' && pass.declaration.light && engine) {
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

// Most full-shading draws need no options beyond this: one frozen object each instead of one per draw.
const opaqueShading: ShadingOptions = Object.freeze({ opaque: true });
const blendedShading: ShadingOptions = Object.freeze({ opaque: false });
const opaqueWrites = new WeakMap<PassDeclaration, boolean>();

/** Whether `declaration`'s colour write replaces or adds (the shaders' `opaque`), found once per declaration. */
export function writesOpaque(declaration: PassDeclaration): boolean {
  let opaque = opaqueWrites.get(declaration);
  if (opaque === undefined) {
    const colorWrite = (declaration.writes ?? []).find((w) => w.kind === 'color');
    opaque = colorWrite?.kind !== 'color' || colorModeOrder[colorWrite.mode] <= colorModeOrder.add;
    opaqueWrites.set(declaration, opaque);
  }
  return opaque;
}

/**
 * The reflection texture of `item` when it is a mirror drawn that way in `pass`. A
 * texture mirror's image is aligned with the camera's screen, so other views (a
 * reflection, a cube face) show it as a plain surface; an environment mirror is plain in
 * cube faces and environment captures, whose cube it would show may not be rendered yet.
 */
export function reflectionOf(item: DrawItem, services: FrameServices, pass: ActivePass): ReflectionLookup | undefined {
  const candidates = services.reflections.get(item.shape);
  if (!candidates) return undefined;
  const found = candidates.find((c) =>
    isPlacedAt({ shape: item.shape, worldMatrix: c.worldMatrix }, item.shape, item.worldMatrix),
  );
  if (!found || found.plainIn?.has(pass.name) || services.plainMirrorPasses.has(pass.name)) return undefined;
  return found.lookup.kind === 'cube' || pass.declaration.view === undefined ? found.lookup : undefined;
}

/** Texture units the shadow lookups of one draw may take: four soft maps, the most the shadow module merges. */
export const SHADOW_TEXTURE_UNITS = 12;

/** Texture units one lookup samples: its depth map, and a soft shadow's two more. */
function shadowTextureUnits(lookup: ShadowMapLookup): number {
  return lookup.soft ? 3 : 1;
}

/**
 * The shadow maps a full-shading draw of `item` applies (see `FrameServices.mergedShadowsOf`),
 * or undefined for none. Claimed lights' maps are added while their texture units fit
 * beside the merged ones; a light past that is drawn unshadowed there, and put in `unfit`.
 */
export function mergedShadowsOf(
  item: DrawItem,
  services: FrameServices,
  claimedLightsExcluded: boolean,
  unfit?: Set<Light>,
): Map<Light, ShadowMapLookup> | undefined {
  if (item.shadowedBy.length === 0) return undefined;
  let result: Map<Light, ShadowMapLookup> | undefined;
  let units = 0;
  for (const light of item.shadowedBy) {
    const lookup = services.mergedShadows.get(light);
    if (!lookup) continue;
    (result ??= new Map()).set(light, lookup);
    units += shadowTextureUnits(lookup);
  }
  if (claimedLightsExcluded || services.shadowLookups.size === 0) return result;
  for (const light of item.shadowedBy) {
    const lookup = services.shadowLookups.get(light);
    if (!lookup) continue;
    if (units + shadowTextureUnits(lookup) > SHADOW_TEXTURE_UNITS) {
      unfit?.add(light);
      continue;
    }
    (result ??= new Map()).set(light, lookup);
    units += shadowTextureUnits(lookup);
  }
  return result;
}
