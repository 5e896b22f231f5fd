/**
 * CSG in the scene graph: the shapes of CSG trees and partial products are
 * drawn by image-based CSG, not as themselves. One pass, planned before the main pass,
 * collects them during its traversal (an analysis pass), then
 * per product lets `renderCSG` lay down its depth and shades its primitives with depth
 * test EQUAL — with the surface shading each primitive is under, so CSG looks
 * bump-mapped or toon-shaded as its shapes declare, and with the shadows it
 * receives. Everything else in the frame then depth-tests against the CSG as against
 * any opaque geometry. Light passes draw CSG shapes with depth EQUAL too (the CSG depth
 * is in the buffer by then), and shadow-map passes and the passes that declare
 * `drawsSolids` (highlighting's marks) evaluate the solids themselves; every other pass
 * leaves CSG shapes out.
 */
import { renderCSG, shadeCSG, type CSGReport, type Primitive } from '../../csg/index.js';
import { composeDepthCompositeProgram, depthCompositeProgramKey } from '../../shaders/depth-composite-program.js';
import type { Material } from '../../scene/material.js';
import type { Shape } from '../../scene/shape.js';
import { csgMembership } from './membership.js';
import { clipFromObject, csgPrimitive, CSGSolids, peelGroups, productsMeet, type CSGPrimitiveGroup } from './solids.js';
import { unionLayerBehind } from './union-layers.js';
import { EnvironmentLight } from '../../scene/environment-light.js';
import type { Light } from '../../scene/light.js';
import type { DrawItem } from '../core/draw-item.js';
import type { Engine } from '../core/engine.js';
import type { FrameServices } from '../core/frame-services.js';
import type { PassView } from '../core/pass-view.js';
import type { ShadingOptions } from '../shading/options.js';
import { reflectionOf } from '../core/shape-drawing.js';
import { color, depth, stencil, type PassResource } from '../core/pass-declaration.js';
import { Technique, type ActivePass, type TechniqueFrame } from '../core/technique.js';
import type { PeeledLayerOverlay, PeeledSolids } from '../transparency/depth-peeling-technique.js';
import type { TransparencySettings } from '../../scene/transparency-settings.js';
import { peelInReflection } from './reflected-peeling.js';

/** What the CSG pass did, for `explain()`. */
export interface CSGFrameSummary {
  /** CSG solids in the frame. */
  readonly solids: number;
  /** Partial products they normalised into. */
  readonly products: number;
  /** Products dropped because their bounding boxes cannot meet. */
  readonly pruned: number;
  /** How often `renderCSG` ran each algorithm. */
  readonly algorithms: ReadonlyMap<CSGReport['algorithm'], number>;
  /** Opaque products shaded during renderCSG's visibility transfer instead of by a pass with depth EQUAL after it. */
  readonly shadedInTransfer: number;
}

const PASS = 'csg';

/** A product is transparent when any of its shapes' materials has alpha < 1: it is peeled, not drawn opaque. */
function transparent(product: readonly CSGPrimitiveGroup<DrawItem>[]): boolean {
  return product.some((p) => p.entries.some((e) => e.value.material.alpha < 1));
}

/**
 * Evaluates the frame's CSG solids in the camera's view: opaque products in its own
 * pass, transparent ones layer by layer in the depth-peeling passes, which
 * call it as their {@link PeeledSolids}.
 */
export class CSGTechnique extends Technique implements PeeledSolids {
  private readonly solids = new CSGSolids<DrawItem>();
  private summary: CSGFrameSummary = { solids: 0, products: 0, pruned: 0, algorithms: new Map(), shadedInTransfer: 0 };
  /** The transparent products of this frame, with the matrices they are rasterised with. */
  private peeled: PeeledProduct[] = [];
  /** The same in the groups they are peeled in: the overlapping products of a union together. */
  private groups: PeeledProduct[][] = [];
  private readonly peelAlgorithms = new Map<string, number>();

  constructor(
    private readonly services: FrameServices,
    private readonly shapes: number,
    private readonly reads: readonly PassResource[],
  ) {
    super();
  }

  /** @inheritdoc */
  get label(): string {
    return 'CSGTechnique for CSG nodes and CSGPartialProduct';
  }

  /** What the last CSG pass drew. */
  get lastSummary(): CSGFrameSummary {
    return this.summary;
  }

  /** @inheritdoc */
  override start(frame: TechniqueFrame): void {
    frame.filterEveryPass();
    frame.requestPass({
      name: PASS,
      type: 'full-shading',
      reads: [...this.reads],
      writes: [color('replace'), depth(), stencil(PASS, 8)],
      reason: `${this.shapes} shape instance${this.shapes === 1 ? ' is' : 's are'} part of CSG solids: normalised into partial products, each rendered into depth by renderCSG and shaded during its visibility transfer where its shapes' shading allows, else with depth EQUAL after it`,
    });
  }

  /**
   * CSG shapes are collected in the CSG pass; light passes and shadow-map passes draw
   * them in their own way; every other pass leaves them out (they are not themselves).
   */
  override prepareEval(pass: ActivePass, shape: Shape, engine: Engine): boolean {
    const membership = csgMembership(shape, engine);
    if (pass.name !== PASS) {
      if (membership === undefined || pass.type === 'geometry-only' || pass.declaration.drawsSolids) return true;
      // Light passes draw CSG with depth EQUAL on the opaque depth, where transparent solids are not.
      const material = engine.mono('material')?.attribute as Material | undefined;
      return pass.type === 'single-light' && !(material && material.alpha < 1);
    }
    if (!membership) return false;
    // A solid under an Alternative is the alternative technique's (which filters it out of this pass).
    if (engine.mono('alternative')) return true;
    this.solids.add(membership, {
      shape,
      worldMatrix: engine.worldMatrix,
      value: this.services.items.collect(shape, engine),
    });
    return false;
  }

  /** @inheritdoc */
  override preparePass(pass: ActivePass): boolean {
    return pass.name === PASS;
  }

  /** After the traversal: every solid's products, rendered and shaded. */
  override finishPass(pass: ActivePass): void {
    if (pass.name !== PASS) return;
    const algorithms = new Map<CSGReport['algorithm'], number>();
    const { solids, products, solidOf, dropped } = this.solids.take();
    const opaque = products.filter((p) => !transparent(p));
    const peeled = products.flatMap((product, i) => (transparent(product) ? [{ product, solid: solidOf[i]! }] : []));
    this.peeled = peeled.map(({ product }) => ({ product, clip: clipMatrices(this.services.view, product) }));
    this.groups = peelGroups(
      this.peeled,
      peeled.map((p) => p.solid),
      (a, b) => productsMeet(a.product, b.product),
    );
    // As the main pass: lights that light passes add are left out here.
    const shadedInTransfer = drawProducts(
      this.services,
      pass,
      this.services.view,
      opaque,
      algorithms,
      this.services.claimedLights,
    );
    this.summary = { solids, products: products.length, pruned: dropped, algorithms, shadedInTransfer };
  }

  /** @inheritdoc */
  get peeledProducts(): number {
    return this.peeled.length;
  }

  /** @inheritdoc */
  get peeledShapes(): readonly { readonly item: DrawItem; readonly clipFromObject: Float32Array }[] {
    return this.peeled.flatMap(({ clip }) => [...clip].map(([item, clipFromObject]) => ({ item, clipFromObject })));
  }

  /** How the inner layers were found, for `explain()`: the variant and surfaces per call. */
  get peelSummary(): ReadonlyMap<string, number> {
    return this.peelAlgorithms;
  }

  /**
   * Layer 1 is each product's nearest surface, as for opaque CSG; layer k > 1 the
   * nearest behind layer k − 1. A lone product alternates between the faces where rays
   * enter and leave it, so only those are tested; with other peeled geometry
   * every face is a candidate. The overlapping products of a union find their inner
   * layers together, on the union's boundary only (./union-layers.ts).
   */
  peelDepth(k: number, previous: WebGLTexture | undefined, alone: boolean): void {
    const { device } = this.services.resources;
    const frame = this.services.frame;
    if (previous && frame?.depthFormat) {
      for (const group of this.groups.filter((g) => g.length > 1)) {
        const steps = unionLayerBehind(
          this.services,
          group.map(({ product, clip }) => primitivesOf(product, clip, this.services)),
          previous,
          { width: frame.width, height: frame.height, depthFormat: frame.depthFormat },
          device.capabilities.synchronousOcclusionQueries,
        );
        const key = `inner layers of a union of ${group.length} overlapping products, on its boundary (${steps} step${steps === 1 ? '' : 's'})`;
        this.peelAlgorithms.set(key, (this.peelAlgorithms.get(key) ?? 0) + 1);
      }
    }
    const surfaces =
      alone && this.peeled.length === 1
        ? k % 2 === 0
          ? ('leaving' as const)
          : ('entering' as const)
        : ('all' as const);
    const apart = previous ? this.groups.filter((g) => g.length === 1).flat() : this.peeled;
    for (const { product, clip } of apart) {
      const primitives = primitivesOf(product, clip, this.services);
      const report = renderCSG(device, primitives, previous ? { behind: { depth: previous, surfaces } } : {});
      const key = previous
        ? `inner layers by layered Goldfeather over ${surfaces === 'all' ? 'all faces' : 'entering or leaving faces (one product alone)'}`
        : `layer 1 by ${report.algorithm}`;
      this.peelAlgorithms.set(key, (this.peelAlgorithms.get(key) ?? 0) + 1);
    }
  }

  /** @inheritdoc */
  claims(shape: Shape, engine: Engine): boolean {
    return csgMembership(shape, engine) !== undefined;
  }

  /** Shades the surfaces {@link peelDepth} laid down, with depth EQUAL, as glass is shaded. */
  peelShade(pass: ActivePass): void {
    for (const { product, clip } of this.peeled) {
      shadeCSG(this.services.resources.device, () => {
        for (const p of product) {
          for (const { value: item } of p.entries) {
            const merged = this.services.mergedShadowsOf(item);
            const reflection = this.services.reflections.size > 0 ? reflectionOf(item, this.services, pass) : undefined;
            this.services.shade(item, pass, {
              opaque: false,
              csg: { clipFromObject: clip.get(item)! },
              ...(merged ? { shadowedLights: merged } : {}),
              ...(reflection ? { reflection } : {}),
            });
          }
        }
      });
      // The library restores the program bound before it, behind the program cache's back.
      this.services.resources.device.boundProgram = undefined;
      pass.noteDrawn(product.reduce((n, p) => n + p.entries.length, 0));
    }
  }
}

/** A transparent product of the frame, with the matrices it is rasterised with. */
interface PeeledProduct {
  readonly product: CSGPrimitiveGroup<DrawItem>[];
  readonly clip: Map<DrawItem, Float32Array>;
}

/** The CSG library's primitives of `product`, rasterised with `clip`. */
function primitivesOf(
  product: readonly CSGPrimitiveGroup<DrawItem>[],
  clip: ReadonlyMap<DrawItem, Float32Array>,
  services: FrameServices,
) {
  return product.map((p) => csgPrimitive(p, clip.get(p.entries[0]!.value)!, services.resources));
}

/** Each shape's clip-from-object matrix in `view`. */
function clipMatrices(view: PassView, product: readonly CSGPrimitiveGroup<DrawItem>[]): Map<DrawItem, Float32Array> {
  const clip = new Map<DrawItem, Float32Array>();
  for (const p of product) for (const { value } of p.entries) clip.set(value, clipFromObject(view, value));
  return clip;
}

/**
 * CSG in reflected views: joins every pass that renders a reflection (stencil
 * and texture mirrors, cube faces) and draws the Mirrored CSG solids there at the
 * pass's end. The CSG library counts in the stencil, where stencil mirrors keep their
 * regions so the solids are drawn
 * apart, into an offscreen target of their own, and copied in with their depth under
 * the pass's own stencil and depth tests.
 */
export class CSGReflectionTechnique extends Technique {
  private readonly solids = new Map<string, CSGSolids<DrawItem>>();

  constructor(
    private readonly services: FrameServices,
    /** The scene's depth-peeling layers, with which transparent solids are peeled in each reflected view too. */
    private readonly transparency: TransparencySettings,
    /** What draws onto each of those layers, as onto the camera's (EdgeEnhancement's lines). */
    private readonly overlays: readonly PeeledLayerOverlay[] = [],
  ) {
    super();
  }

  /** @inheritdoc */
  get label(): string {
    return 'CSGTechnique for CSG in reflections';
  }

  /** @inheritdoc */
  override start(frame: TechniqueFrame): void {
    for (const name of this.services.reflectionPasses) {
      frame.joinPass(name);
      this.solids.set(name, new CSGSolids());
    }
  }

  /**
   * CSG shapes Mirrored in a reflected view are collected there (the owner's filter has
   * let them through) and let on to the techniques after this one, so a highlight of the
   * solid sees them too; the camera's CSG filter keeps them from being drawn as themselves.
   */
  override prepareEval(pass: ActivePass, shape: Shape, engine: Engine): boolean {
    const solids = this.solids.get(pass.name);
    const membership = solids && pass.declaration.view ? csgMembership(shape, engine) : undefined;
    if (!membership) return true;
    solids!.add(membership, {
      shape,
      worldMatrix: engine.worldMatrix,
      value: this.services.itemsFor(pass.declaration.view!).collect(shape, engine),
    });
    return true;
  }

  /** A collected CSG shape is drawn with its solid at the pass's end, never as itself. */
  override render(pass: ActivePass, shape: Shape, engine: Engine): boolean {
    return this.solids.has(pass.name) && csgMembership(shape, engine) !== undefined;
  }

  /** A pass that did not traverse (a reused cube face) met no solids and draws none. */
  override finishPass(pass: ActivePass): void {
    const solids = this.solids.get(pass.name);
    const view = pass.declaration.view;
    if (!solids || solids.empty || !view) return;
    const { products, solidOf } = solids.take();
    const opaque = products.filter((p) => !transparent(p));
    if (opaque.length > 0) this.drawApart(pass, view, opaque);
    // Transparent solids exist per pixel: peeled in this view, as the camera's layers peel them.
    const peeled = products.flatMap((product, i) => (transparent(product) ? [{ product, solid: solidOf[i]! }] : []));
    if (peeled.length === 0) return;
    const groups = peelGroups(
      peeled,
      peeled.map((p) => p.solid),
      (a, b) => productsMeet(a.product, b.product),
    ).map((g) => g.map((p) => p.product));
    peelInReflection(this.services, pass, view, groups, this.transparency, this.overlays);
  }

  /** Opaque products into a target of their own, copied in with their depth under the pass's stencil and depth tests. */
  private drawApart(pass: ActivePass, view: PassView, products: readonly CSGPrimitiveGroup<DrawItem>[][]): void {
    const { resources, targets } = this.services;
    const { device } = resources;
    const { gl } = device;
    const restore = gl.getParameter(gl.FRAMEBUFFER_BINDING) as WebGLFramebuffer | null;
    const apart = targets.acquire(view.width, view.height, view.convention.depthFormat, { sampledDepth: true });
    try {
      gl.bindFramebuffer(gl.FRAMEBUFFER, apart.handle);
      device.state.push({
        viewport: [0, 0, view.width, view.height],
        scissor: { enabled: false },
        stencil: { test: false },
        depth: { test: true, write: true, func: view.convention.depthFunc },
        blend: { enabled: false },
        colorMask: [true, true, true, true],
      });
      try {
        // Typed arrays: headless-gl crashes on plain ones.
        gl.clearBufferfv(gl.COLOR, 0, new Float32Array([0, 0, 0, 0]));
        gl.clearBufferfi(gl.DEPTH_STENCIL, 0, view.convention.clearDepth, 0);
        drawProducts(this.services, pass, view, products, new Map());
      } finally {
        device.state.pop();
      }
      gl.bindFramebuffer(gl.FRAMEBUFFER, restore);
      const program = resources.programs.get(depthCompositeProgramKey, composeDepthCompositeProgram);
      device.state.push({
        depth: { test: true, write: true, func: view.convention.depthFunc },
        blend: { enabled: false },
        cull: { enabled: false },
      });
      try {
        program.use();
        program.set({ uClearDepth: view.convention.clearDepth });
        program.setTexture('uColor', apart.colorTextures[0]!.handle);
        program.setTexture('uDepth', apart.depthTexture!.handle);
        gl.bindVertexArray(null);
        gl.drawArrays(gl.TRIANGLES, 0, 3);
        resources.countDraw(1);
      } finally {
        device.state.pop();
      }
    } finally {
      gl.bindFramebuffer(gl.FRAMEBUFFER, restore);
      targets.release(apart);
    }
  }
}

/**
 * Per product: renderCSG lays down its depth and its primitives are shaded in `view` —
 * during the library's visibility transfer where every shape of the product is drawn
 * by the standard program in one draw (a pass less), else with depth EQUAL after it.
 * Returns how many products were shaded during the transfer.
 */
function drawProducts(
  services: FrameServices,
  pass: ActivePass,
  view: PassView,
  products: readonly CSGPrimitiveGroup<DrawItem>[][],
  algorithms: Map<CSGReport['algorithm'], number>,
  excludedLights?: ReadonlySet<Light>,
): number {
  const { device } = services.resources;
  let inTransfer = 0;
  // A shape whose program could run out of texture units with the visibility test's two samplers (16 in many
  // browsers) is shaded after the transfer: merged shadow lookups take up to three each, an environment light several.
  const inTransferShadable = (item: DrawItem, shading: ShadingOptions) =>
    services.shadesWithStandardProgram(item, pass) &&
    (shading.shadowedLights?.size ?? 0) <= 1 &&
    !item.lights.some((l) => l.light instanceof EnvironmentLight);
  for (const product of products) {
    const clip = clipMatrices(view, product);
    const shadings = new Map<DrawItem, ShadingOptions>();
    for (const p of product) {
      for (const { value: item } of p.entries) {
        const merged = services.mergedShadowsOf(item, excludedLights !== undefined);
        // A solid that is an environment mirror looks its cube up along its primitives' normals, where they are visible.
        const reflection = services.reflections.size > 0 ? reflectionOf(item, services, pass) : undefined;
        shadings.set(item, {
          opaque: true,
          csg: { clipFromObject: clip.get(item)! },
          ...(excludedLights ? { excludedLights } : {}),
          ...(merged ? { shadowedLights: merged } : {}),
          ...(reflection ? { reflection } : {}),
        });
      }
    }
    // The library refuses `shade` under a stencil test, which could not mask the transfer.
    const shadeInTransfer =
      !device.state.current.stencil.test &&
      product.every((p) => p.entries.every((e) => inTransferShadable(e.value, shadings.get(e.value)!)));
    const groups = new Map<Primitive, CSGPrimitiveGroup<DrawItem>>();
    const primitives = product.map((p) => {
      const primitive = csgPrimitive(p, clip.get(p.entries[0]!.value)!, services.resources);
      groups.set(primitive, p);
      return primitive;
    });
    const report = renderCSG(
      device,
      primitives,
      shadeInTransfer
        ? {
            shade: (_, primitive, visibility) => {
              for (const { value: item } of groups.get(primitive)!.entries) {
                const shading = shadings.get(item)!;
                services.shade(item, pass, { ...shading, csg: { ...shading.csg!, visibility } });
              }
            },
          }
        : {},
    );
    algorithms.set(report.algorithm, (algorithms.get(report.algorithm) ?? 0) + 1);
    if (shadeInTransfer) inTransfer++;
    else
      shadeCSG(device, () => {
        for (const [item, shading] of shadings) services.shade(item, pass, shading);
      });
    device.boundProgram = undefined;
    pass.noteDrawn(product.reduce((n, p) => n + p.entries.length, 0));
  }
  return inTransfer;
}
