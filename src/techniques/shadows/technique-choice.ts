/**
 * Which technique draws a light's shadow: the
 * light's `shadow.technique` when it names one, otherwise shadow volumes where they
 * are exact and affordable — every caster closed, a perspective camera (the volumes
 * need an infinite far plane), stencil bits to count in beside the ids of stencil
 * mirrors, no environment mirror (its cube faces draw no volumes), no glass among the receivers
 * (glass is shaded after the light passes), no masked caster (an alpha cutoff drops
 * fragments only in a map), no caster deforming under `auto` (skins and
 * morph targets are posed on the GPU; a volume needs the posed silhouette, so it poses
 * every vertex on the CPU each time the caster moves, where a shadow map follows the
 * pose for free; technique "shadow-volume" asks for that), and few enough caster
 * triangles that the volumes' fill stays cheap — and shadow maps everywhere else.
 * The reason is part of `explain()`. Asking for shadow volumes where they cannot work
 * is refused with an error naming the light and the shape or camera at fault.
 */
import type { Attribute } from '../../scene/attribute.js';
import type { Camera } from '../../scene/camera.js';
import { PointLight, SpotLight } from '../../scene/light.js';
import { PassPlanningError } from '../core/pass-planner.js';
import type { ShadowedLight } from './declarations.js';
import type { Shape } from '../../scene/shape.js';
import { SHADOW_VOLUME_COUNT_BITS } from './volume-technique.js';

/** The techniques a light's shadow can be drawn with. */
export type ShadowTechniqueKind = 'shadow-map' | 'shadow-volume' | 'soft-shadow-map';

/** A light's technique and why. */
export interface ShadowChoice {
  readonly technique: ShadowTechniqueKind;
  readonly why: string;
}

/** A light asks for a shadow technique that cannot draw its shadow here. */
export class ShadowTechniqueError extends PassPlanningError {}

/** Above this many caster triangles `auto` prefers shadow maps: volume fill grows with silhouette complexity. */
export const AUTO_VOLUME_TRIANGLE_LIMIT = 20000;

/** A mirror of the frame as the choice sees it. */
export interface MirrorOfFrame {
  readonly shape: Shape;
  readonly attribute: Attribute;
}

/** A planar mirror of the frame: whether it may be drawn with the stencil (not asked for as a texture, not bumped). */
export interface PlanarMirrorOfFrame extends MirrorOfFrame {
  readonly attribute: Attribute & { readonly technique: string };
  readonly bumpmap?: unknown;
}

/**
 * Chooses the technique for `shadow` seen by `camera` in a frame whose target has
 * `stencilBits` bits, with planar `mirrors` (volumes are drawn in their reflected views
 * too; stencil mirrors' ids need bits beside the counter) and environment `reflectors`
 * (cube faces, which shadow maps serve and shadow volumes do not).
 */
export function chooseShadowTechnique(
  shadow: ShadowedLight,
  camera: Camera,
  stencilBits: number,
  mirrors: readonly PlanarMirrorOfFrame[] = [],
  reflectors: readonly MirrorOfFrame[] = [],
): ShadowChoice {
  const { light, casters } = shadow;
  const requested = light.shadow.technique;
  const csg = casters.find((c) => c.csg);
  if (requested === 'shadow-map')
    return { technique: 'shadow-map', why: 'shadow-map requested by its shadow settings' };
  if (requested === 'soft-shadow-map') {
    return light instanceof PointLight && !(light instanceof SpotLight)
      ? {
          technique: 'shadow-map',
          why: "soft-shadow-map requested, but a point light's cube map has no width map: hard PCF shadow",
        }
      : { technique: 'soft-shadow-map', why: 'soft-shadow-map requested by its shadow settings' };
  }
  const open = casters.find((c) => !c.shape.geometry.topology().closed);
  const masked = casters.find((c) => c.cutout);
  const glass = shadow.receivers.find((r) => r.glass);
  const deforming = casters.find((c) => c.shape.deforms);
  // A mirror's surface is composed over its reflection, outside the light passes that volumes shadow by.
  const mirrorReceiver = mirrors.find((m) => shadow.receivers.some((r) => r.shape === m.shape));
  const problem = csg
    ? `caster ${csg.shape.label()} is part of the CSG solid ${csg.csg}, which exists only as a depth image: shadow volumes need its geometry`
    : masked
      ? `caster ${masked.shape.label()} is masked (${masked.cutout}), and a shadow volume is extruded from its whole mesh: only a shadow map drops what the cutoff drops`
      : open
        ? `caster ${open.shape.label()} is not a closed mesh (${describeOpenness(open.shape.geometry.topology())}), so it has no inside to count`
        : camera.orthographic
          ? `${camera.label()} is orthographic, and shadow volumes need a perspective projection with an infinite far plane`
          : stencilBits < SHADOW_VOLUME_COUNT_BITS
            ? `the target has ${stencilBits} stencil bits and shadow volumes count in ${SHADOW_VOLUME_COUNT_BITS}`
            : reflectors.length > 0
              ? `${reflectors[0]!.attribute.label()} on ${reflectors[0]!.shape.label()} is drawn in the six faces of a cube, and shadow volumes are built for the camera's view and planar reflections only`
              : stencilIdBits(mirrors) + SHADOW_VOLUME_COUNT_BITS > stencilBits
                ? `${mirrors.length} planar mirrors (${mirrors[0]!.attribute.label()} on ${mirrors[0]!.shape.label()} and others) may be drawn with the stencil, whose ids need ${stencilIdBits(mirrors)} stencil bits beside the ${SHADOW_VOLUME_COUNT_BITS} of the volume counter in their reflections, more than the target's ${stencilBits} (mirrors with technique "texture" take none)`
                : mirrorReceiver
                  ? `receiver ${mirrorReceiver.shape.label()} is the surface of ${mirrorReceiver.attribute.label()}, drawn over its reflection apart from the light passes in which shadow volumes shadow: only a shadow map is looked up on a mirror's surface`
                  : glass
                    ? `receiver ${glass.shape.label()} is glass (${glass.glass}), shaded after the light pass in which shadow volumes count at the opaque surfaces' depth: only a shadow map is looked up on glass`
                    : undefined;
  if (requested === 'shadow-volume') {
    if (problem)
      throw new ShadowTechniqueError(
        `${light.label()} asks for shadow volumes, but ${problem}; use technique "shadow-map" or "auto" for this light`,
      );
    return { technique: 'shadow-volume', why: 'shadow-volume requested by its shadow settings' };
  }
  if (problem) return { technique: 'shadow-map', why: `auto: shadow map because ${problem}` };
  if (deforming)
    return {
      technique: 'shadow-map',
      why: `auto: shadow map because caster ${deforming.shape.label()} deforms (${deforming.shape.skeleton ? 'skinned' : 'morph targets'}) on the GPU, and its volume would be rebuilt from a pose computed on the CPU whenever it moves; technique "shadow-volume" asks for that`,
    };
  const triangles = casters.reduce((sum, c) => sum + c.shape.geometry.triangleCount, 0);
  if (triangles > AUTO_VOLUME_TRIANGLE_LIMIT) {
    return {
      technique: 'shadow-map',
      why: `auto: shadow map because the casters have ${triangles} triangles (> ${AUTO_VOLUME_TRIANGLE_LIMIT}), too many for cheap volumes`,
    };
  }
  // Every planar mirror draws the volumes again in its reflected view, where one map serves all views.
  if (mirrors.length > 0 && triangles * (1 + mirrors.length) > AUTO_VOLUME_TRIANGLE_LIMIT) {
    return {
      technique: 'shadow-map',
      why: `auto: shadow map because the casters' ${triangles} triangles would be drawn as volumes in ${1 + mirrors.length} views (the camera's and ${mirrors.length} planar reflection${mirrors.length === 1 ? '' : 's'}), more than ${AUTO_VOLUME_TRIANGLE_LIMIT} in all`,
    };
  }
  return {
    technique: 'shadow-volume',
    why: `auto: exact shadow volumes, the ${casters.length} caster instance${casters.length === 1 ? ' is' : 's are'} closed (${triangles} triangles)`,
  };
}

/** Stencil bits the ids of the planar mirrors that may be drawn with the stencil take (values 1…n, 0 = none). */
function stencilIdBits(mirrors: readonly PlanarMirrorOfFrame[]): number {
  const n = mirrors.filter((m) => m.attribute.technique !== 'texture' && !m.bumpmap).length;
  return n === 0 ? 0 : Math.ceil(Math.log2(n + 1));
}

function describeOpenness(t: { openEdges: number; nonManifoldEdges: number; inconsistentEdges: number }): string {
  const parts = [];
  if (t.openEdges) parts.push(`${t.openEdges} open edge${t.openEdges === 1 ? '' : 's'}`);
  if (t.nonManifoldEdges) parts.push(`${t.nonManifoldEdges} non-manifold edge${t.nonManifoldEdges === 1 ? '' : 's'}`);
  if (t.inconsistentEdges)
    parts.push(`${t.inconsistentEdges} edge${t.inconsistentEdges === 1 ? '' : 's'} with flipped winding`);
  return parts.join(', ') || 'no edges';
}

/**
 * Whether `chooseShadowTechnique` may pick shadow volumes, and so a light pass, for
 * `shadow` in some frame: its settings ask for them, or they leave it to `auto` and
 * no reason against volumes holds whatever the camera and target (a CSG or open
 * caster, a glass receiver, too many caster triangles). Shadow maps need no light
 * pass when their lookups are merged into the main pass.
 */
export function mayChooseShadowVolume(shadow: ShadowedLight): boolean {
  const requested = shadow.light.shadow.technique;
  if (requested === 'shadow-volume') return true;
  if (requested !== 'auto') return false;
  const { casters, receivers } = shadow;
  if (
    casters.some((c) => c.csg || c.shape.deforms || !c.shape.geometry.topology().closed) ||
    receivers.some((r) => r.glass)
  )
    return false;
  return casters.reduce((sum, c) => sum + c.shape.geometry.triangleCount, 0) <= AUTO_VOLUME_TRIANGLE_LIMIT;
}
