/** What the renderer offers the techniques of one frame. */
import type { ReadonlyMat4 } from 'gl-matrix';
import type { RenderTarget } from '../../gl/framebuffer.js';
import type { Light } from '../../scene/light.js';
import type { Mirror } from '../../scene/mirror.js';
import type { PassResource } from './pass-declaration.js';
import type { Shape } from '../../scene/shape.js';
import type { ReflectionLookup } from '../mirrors/reflection-lookup.js';
import type { TargetPool } from '../global/multi-scene-renderer.js';
import type { DrawItem, DrawItemCollector } from './draw-item.js';
import type { FrameCulling } from '../culling/pass-culling.js';
import type { PassView } from './pass-view.js';
import type { RenderResources } from '../resources/render-resources.js';
import type { ShadowMapLookup } from '../shadows/lookup.js';
import type { ShadingOptions } from '../shading/options.js';
import type { ActivePass } from './technique.js';

/** A stencil mirror's reflected view, as other techniques may use it. */
export interface MirrorView {
  /** Names the mirror in pass names, e.g. `Shape "wall"#1`. */
  readonly name: string;
  /** The reflected camera's view. */
  readonly view: PassView;
  /** The mirror whose `Mirrored` shapes the view shows. */
  readonly mirror: Mirror;
  /** The stencil the mirror's region is marked in, and its value there. */
  readonly region: PassResource;
  /** The stencil name of `region`. */
  readonly regionName: string;
  /** The mirror's stencil value. */
  readonly id: number;
  /** Share of the reflection in the mirror's colour. */
  readonly brightness: number;
  /** The mirror's own shape instance, never shown in its view. */
  readonly shape: Shape;
  /** The mirror instance's object → world. */
  readonly worldMatrix: ReadonlyMat4;
  /**
   * The reflection as drawn so far: the reflection pass writes it and the mirror's
   * surface pass reads it, so passes that add to the reflection (light passes of the
   * reflected view) read and write it to run between the two.
   */
  readonly reflection: PassResource;
}

/** A texture mirror's reflected view, rendered into a target of its own before the camera's main pass samples it. */
export interface TextureMirrorView {
  /** The full-shading pass that renders the view. */
  readonly pass: string;
  /** The reflected camera's view. */
  readonly view: PassView;
  /** The mirror whose `Mirrored` shapes the view shows. */
  readonly mirror: Mirror;
  /** The mirror's own shape instance, never shown in its view. */
  readonly shape: Shape;
  /** The mirror instance's object → world. */
  readonly worldMatrix: ReadonlyMat4;
  /** The target the view is drawn into (colour, depth and stencil of its own). */
  readonly target: RenderTarget;
  /** The texture the pass writes and the main pass reads: passes that add to the view read and write it. */
  readonly texture: PassResource;
}

/** The frame's shared services: caches, shading, the camera's view. */
export interface FrameServices {
  /** The renderer's caches and counters. */
  readonly resources: RenderResources;
  /** Draws an item in a pass with the local technique responsible for it, in the pass's view. */
  shade(item: DrawItem, pass: ActivePass, options: ShadingOptions): void;
  /**
   * Whether {@link shade} draws `item` in `pass` in one draw of the standard program (or
   * a shader built on it), which can then shade a CSG product during its visibility
   * transfer.
   */
  shadesWithStandardProgram(item: DrawItem, pass: ActivePass): boolean;
  /** The camera's view of the frame target. */
  readonly view: PassView;
  /** What the frame's views see: techniques skip passes whose effect lies outside them. */
  readonly culling: FrameCulling;
  /** Draw items for the camera's view. */
  readonly items: DrawItemCollector;
  /** Draw items for another view of the frame (a reflected camera), one collector per view. */
  itemsFor(view: PassView): DrawItemCollector;
  /**
   * Lights that techniques add in single-light passes of their own (shadowed
   * lights); the main pass leaves them out.
   */
  readonly claimedLights: Set<Light>;
  /**
   * Lights that techniques add in light passes of their own inside a reflected view,
   * by the name of the full-shading pass that draws the view; that pass leaves them out.
   */
  readonly claimedLightsIn: Map<string, Set<Light>>;
  /**
   * Passes of the camera's view that draw surfaces composed apart from the light passes
   * (a stencil mirror's surface over its reflection): they shade the claimed lights
   * themselves, with those lights' shadow maps.
   */
  readonly passesShadingClaimedLights: Set<string>;
  /** Shadow maps of this frame by light, applied in the light's single-light pass to the shapes it shadows. */
  readonly shadowLookups: Map<Light, ShadowMapLookup>;
  /** Shadow maps whose lookup the full-shading passes apply themselves: these lights are not claimed. */
  readonly mergedShadows: Map<Light, ShadowMapLookup>;
  /**
   * Reflections rendered into textures this frame (environment cubes, texture mirrors),
   * by mirror shape and instance (world matrix).
   */
  readonly reflections: Map<
    Shape,
    {
      /** The mirror instance's object → world. */
      readonly worldMatrix: ReadonlyMat4;
      /** Its reflection texture. */
      readonly lookup: ReflectionLookup;
      /** Passes that show the mirror as a plain surface instead (the cube faces of environment mirrors: one bounce). */
      readonly plainIn?: ReadonlySet<string>;
    }[]
  >;
  /**
   * The stencil mirrors' reflected views of this frame, so highlighting can draw in
   * them too: each with its pass view, stencil region and mirror.
   */
  readonly mirrorViews: MirrorView[];
  /** The texture mirrors' reflected views of this frame, so shadow volumes can be drawn in them too. */
  readonly textureMirrorViews: TextureMirrorView[];
  /**
   * Full-shading passes of this frame that render a reflected view (stencil and texture
   * mirrors, cube faces), named by the mirror techniques in `start`: techniques that
   * draw after the traversal (sorted transparency) join them to be reflected too.
   */
  readonly reflectionPasses: string[];
  /**
   * What every reflected view that renders before the main pass reads (texture and
   * environment mirrors): the captured environments, filled when the techniques are
   * made, so that a capture-lit shape in a mirror is drawn after its capture.
   */
  readonly reflectionReads: PassResource[];
  /** Passes in which every mirror is a plain surface (environment captures: one bounce, whatever a mirror rendered before). */
  readonly plainMirrorPasses: Set<string>;
  /**
   * The shadow maps a full-shading draw of `item` applies itself, for the lights whose
   * shadow it receives: the merged ones, and, unless the draw leaves the claimed
   * lights out (`claimedLightsExcluded`: the camera's main pass, whose light passes add
   * them), the maps of claimed lights too. Light passes draw the camera's opaque view
   * only, so reflections, cube faces and glass shade those lights themselves.
   */
  mergedShadowsOf(item: DrawItem, claimedLightsExcluded?: boolean): ReadonlyMap<Light, ShadowMapLookup> | undefined;
  /** The target the frame is drawn into; null for the canvas. Techniques that copy the frame's depth read it here. */
  readonly frame: RenderTarget | null;
  /** Device-sized colour (sRGB unless asked otherwise) + depth targets for the frame's offscreen passes (released in `stop()`). */
  readonly targets: TargetPool;
}
