/**
 * Order-independent transparency by depth peeling (Everitt's "interactive
 * order-independent transparency"): the transparent shapes are drawn once per depth
 * layer into an offscreen colour + depth pair. Layer k keeps, per pixel, the nearest
 * fragment that lies behind layer k−1 (a second depth test against the previous
 * layer's depth texture, done in the fragment shader) and in front of the opaque
 * scene (the layer's depth buffer starts as a copy of the frame's opaque depth). The
 * layers are composited front to back by under-blending into an accumulation target
 * as they are peeled, and the accumulated colour is blended over the opaque frame
 * once at the end: memory stays two layers and one accumulator whatever the layer
 * count, and peeling can stop at the first empty layer (adaptive mode).
 *
 * Reflected views (stencil and texture mirrors, cube faces) are not peeled: the
 * technique joins their passes and draws the glass Mirrored there sorted back to front
 * for that view, as sorted transparency does, when each pass ends.
 */
import type { RenderTarget } from '../../gl/framebuffer.js';
import type { GpuTexture, TextureFormat } from '../../gl/texture.js';
import type { Material } from '../../scene/material.js';
import type { Scene } from '../../scene/scene.js';
import type { Shape } from '../../scene/shape.js';
import type { TransparencySettings } from '../../scene/transparency-settings.js';
import { composePresentProgram, presentProgramKey } from '../../shaders/present-program.js';
import type { DrawItem } from '../core/draw-item.js';
import type { Engine } from '../core/engine.js';
import type { FrameServices } from '../core/frame-services.js';
import { color, depth, texture, type PassDeclaration } from '../core/pass-declaration.js';
import { PassPlanningError } from '../core/pass-planner.js';
import type { ColorOutput, PassView } from '../core/pass-view.js';
import type { RenderResources } from '../resources/render-resources.js';
import { Technique, type ActivePass, type TechniqueFrame } from '../core/technique.js';
import { drawSorted } from './sorted-technique.js';

const PREFIX = 'depth-peeling:';
const ACCUMULATION = `${PREFIX}accumulation`;
const COMPOSITE = `${PREFIX}composite`;
const layerName = (k: number) => `${PREFIX}layer-${k}`;

/** What browsers learn about a scene's layers from occlusion queries that answer frames later. */
interface LaggedLayers {
  readonly epoch: number;
  /** One query per layer of the frame that issued them; null once read. */
  queries: WebGLQuery[] | null;
  /** Non-empty leading layers the last answered frame had; undefined before any answer. */
  known?: number;
}

// Per renderer (its resources) and scene, so two renderers or scenes never share answers.
const lagged = new WeakMap<RenderResources, WeakMap<Scene, LaggedLayers>>();

function laggedLayers(resources: RenderResources, scene: Scene): LaggedLayers {
  let byScene = lagged.get(resources);
  if (!byScene) lagged.set(resources, (byScene = new WeakMap()));
  let entry = byScene.get(scene);
  if (!entry || entry.epoch !== resources.device.epoch)
    byScene.set(scene, (entry = { epoch: resources.device.epoch, queries: null }));
  return entry;
}

/**
 * Transparent geometry that is not drawn as itself — transparent CSG — peeled
 * along with the transparent shapes: per layer its depth first, then its shading.
 */
export interface PeeledSolids {
  /** Partial products to peel this frame (known once the passes before the layers ran). */
  readonly peeledProducts: number;
  /**
   * Writes layer `k`'s depth into the bound layer target where it is nearer than what
   * is there: the nearest surfaces for k = 1, else those behind `previous` (the
   * layer k − 1 depth texture). `alone`: nothing else is peeled in this frame.
   */
  peelDepth(k: number, previous: WebGLTexture | undefined, alone: boolean): void;
  /** Shades, with depth EQUAL, what {@link peelDepth} wrote and nothing nearer covered. */
  peelShade(pass: ActivePass): void;
  /** Whether `shape` at the engine's place is part of these solids, not a shape to peel as itself. */
  claims(shape: Shape, engine: Engine): boolean;
  /** This frame's peeled shapes, each with the clip-from-object matrix its layers' depth is rasterised with. */
  readonly peeledShapes: readonly PeeledShape[];
}

/** A shape of peeled solids in one view. */
export interface PeeledShape {
  /** The shape as collected for the view it is peeled in. */
  readonly item: DrawItem;
  /** The matrix its depth is rasterised with, which a depth-EQUAL pass must use too. */
  readonly clipFromObject: Float32Array;
}

/**
 * Drawn onto each peeled layer before it is composited: the edge lines of the layer's
 * own surfaces. Called by the camera's layers and by those of transparent CSG peeled
 * in reflected views.
 */
export interface PeeledLayerOverlay {
  /** Draws onto `layer`, which is bound and whose depth holds layer `k`'s surfaces of `shapes`, seen in `view`. */
  drawOnLayer(k: number, layer: RenderTarget, view: PassView, shapes: readonly PeeledShape[]): void;
}

/** Draws the transparent shapes of a frame by depth peeling. */
export class DepthPeelingTechnique extends Technique {
  private readonly items: DrawItem[] = [];
  /** Transparent shapes met in each reflected view's pass, drawn sorted when that pass ends. */
  private readonly reflected = new Map<string, DrawItem[]>();
  private readonly view: PassView;
  private readonly colorFormat: TextureFormat;
  private layers: RenderTarget[] = [];
  private accumulation: RenderTarget | null = null;
  /** Layers peeled so far this frame, and those that had fragments. */
  private peeled = 0;
  private nonEmpty = 0;
  private stopReason = '';
  private readonly adaptive: 'off' | 'synchronous' | 'lagged';
  private readonly planned: number;
  private readonly queries: WebGLQuery[] = [];
  private readonly history: LaggedLayers | null;
  /** Lagged mode: whether this frame issues queries (only when none are in flight, so none is deleted unanswered). */
  private readonly recording: boolean = false;

  constructor(
    private readonly services: FrameServices,
    private readonly transparentShapes: number,
    private readonly settings: TransparencySettings,
    scene: Scene,
    /** Transparent CSG peeled with the shapes, or null. */
    private readonly solids: PeeledSolids | null = null,
    /** What draws onto each layer before it is composited (lines of its surfaces). */
    private readonly overlays: readonly PeeledLayerOverlay[] = [],
  ) {
    super();
    const { capabilities } = services.resources.device;
    // Layers are shaded in linear light whatever the frame's encoding; the composite encodes.
    this.view = services.view.output === 'linear' ? services.view : { ...services.view, output: 'linear' };
    this.colorFormat = capabilities.floatRenderTargets ? 'rgba16f' : 'srgba8';
    if (settings.layers !== 'adaptive') {
      this.adaptive = 'off';
      this.planned = settings.layers;
      this.history = null;
    } else if (capabilities.synchronousOcclusionQueries) {
      this.adaptive = 'synchronous';
      this.planned = settings.maxLayers;
      this.history = null;
    } else {
      // Browsers answer queries frames later: peel one layer more than the last answer
      // showed, so growing depth complexity is noticed, and all of them before any answer.
      this.adaptive = 'lagged';
      this.history = laggedLayers(services.resources, scene);
      this.readLaggedAnswers();
      this.recording = this.history.queries === null;
      const known = this.history.known;
      this.planned = known === undefined ? settings.maxLayers : Math.min(settings.maxLayers, known + 1);
    }
  }

  /** @inheritdoc */
  get label(): string {
    return 'DepthPeelingTechnique for Material alpha < 1';
  }

  /** @inheritdoc */
  override start(frame: TechniqueFrame): void {
    frame.joinPass('main');
    for (const name of this.services.reflectionPasses) {
      frame.joinPass(name);
      this.reflected.set(name, []);
    }
    frame.filterEveryPass();
    const requested = this.adaptive === 'synchronous' ? 1 : this.planned;
    for (let k = 1; k <= requested; k++) frame.requestPass(this.layerPass(k));
    const technique = this;
    const composite: PassDeclaration = {
      name: COMPOSITE,
      type: 'non-shading',
      reads: [texture(ACCUMULATION)],
      writes: [color('over')],
      // Read when the frame is explained, after peeling: the count is the one used.
      get reason() {
        return technique.compositeReason();
      },
    };
    frame.requestPass(composite);
  }

  /** Adaptive peeling on a synchronous context: the next layer only while the last one had fragments. */
  override nextPass(pass: ActivePass, frame: TechniqueFrame): void {
    if (this.adaptive !== 'synchronous' || pass.name !== layerName(this.peeled)) return;
    if (this.nonEmpty < this.peeled) this.stopReason = `layer ${this.peeled} came out empty`;
    else if (this.peeled >= this.planned) this.stopReason = `maxLayers ${this.planned} reached`;
    else frame.requestPass(this.layerPass(this.peeled + 1));
  }

  /**
   * Keeps transparent shapes out of every other shading pass and remembers them from
   * the main pass, as sorted transparency does: non-shading and geometry-only passes
   * keep them (highlighted and casting shadows as if opaque). Alternatives are left
   * to their own technique.
   */
  override prepareEval(pass: ActivePass, shape: Shape, engine: Engine): boolean {
    if (pass.name.startsWith(PREFIX) || (pass.type !== 'full-shading' && pass.type !== 'single-light')) return true;
    if (engine.mono('alternative')) return true;
    const material = engine.mono('material')?.attribute as Material | undefined;
    // The solids' own technique decides where their shapes are drawn.
    if (material && material.alpha < 1 && this.solids?.claims(shape, engine)) return true;
    if (!material || material.alpha >= 1) return true;
    if (pass.name === 'main') this.items.push(this.services.items.collect(shape, engine));
    const reflected = this.reflected.get(pass.name);
    if (reflected && pass.declaration.view)
      reflected.push(this.services.itemsFor(pass.declaration.view).collect(shape, engine));
    return false;
  }

  /** At the end of a reflected view's pass, its target, stencil region and depth still in place, its glass goes over it. */
  override finishPass(pass: ActivePass): void {
    const reflected = this.reflected.get(pass.name);
    if (!reflected || reflected.length === 0) return;
    drawSorted(this.services, reflected, pass);
    reflected.length = 0;
  }

  /** The layer and composite passes draw the remembered shapes and images themselves. */
  override preparePass(pass: ActivePass): boolean {
    if (pass.name === COMPOSITE) this.composite();
    else if (pass.name.startsWith(`${PREFIX}layer-`))
      this.peel(Number(pass.name.slice(`${PREFIX}layer-`.length)), pass);
    return false;
  }

  /** @inheritdoc */
  override stop(): void {
    for (const t of this.layers) this.services.targets.release(t);
    if (this.accumulation) this.services.targets.release(this.accumulation);
    this.layers = [];
    this.accumulation = null;
  }

  private layerPass(k: number): PassDeclaration {
    const limit =
      this.adaptive === 'off' ? `${this.planned} fixed layers` : `adaptive, at most ${this.settings.maxLayers}`;
    return {
      name: layerName(k),
      type: 'full-shading',
      view: this.view,
      reads: [depth(), ...(k > 1 ? [texture(layerName(k - 1))] : [])],
      writes: [texture(layerName(k)), texture(ACCUMULATION)],
      reason:
        k === 1
          ? `${this.transparentShapes} shape instance${this.transparentShapes === 1 ? ' has' : 's have'} material alpha < 1${this.solids ? ' (with transparent CSG, evaluated per layer by Goldfeather behind the previous layer)' : ''}; peels the nearest layer in front of the opaque depth (${limit})`
          : `peels depth layer ${k}: fragments behind layer ${k - 1} and in front of the opaque depth (${limit})`,
    };
  }

  private compositeReason(): string {
    if (this.adaptive === 'off') {
      return `blends the accumulated layers (front to back, under-blended in ${this.colorFormat}) over the opaque frame: ${this.peeled} depth layer${this.peeled === 1 ? '' : 's'} peeled (fixed; layers "adaptive" stops at the first empty one)`;
    }
    const layers = (n: number) => `${n} depth layer${n === 1 ? '' : 's'}`;
    const used =
      this.adaptive === 'synchronous'
        ? `${layers(this.nonEmpty)} used of ${this.peeled} peeled`
        : `${layers(this.peeled)} peeled`;
    const how =
      this.adaptive === 'synchronous'
        ? `adaptive, synchronous occlusion queries: ${this.stopReason}`
        : `adaptive, frame-lagged occlusion queries: ${this.history?.known === undefined ? 'no answer yet, peeled maxLayers' : `the last answer had ${layers(this.history.known)} with fragments, one more is peeled to notice growth`}`;
    return `blends the accumulated layers (front to back, under-blended in ${this.colorFormat}) over the opaque frame: ${used} (${how})`;
  }

  private peel(k: number, pass: ActivePass): void {
    const { resources, targets } = this.services;
    const { device } = resources;
    const { gl } = device;
    const frame = this.services.frame;
    if (!frame?.depthFormat) {
      throw new PassPlanningError(
        `${this.label}: depth peeling starts each layer from the frame's opaque depth, but the frame target ${frame ? `"${frame.label}" has no depth buffer` : 'is the canvas'}; render into a target with depth`,
      );
    }
    const { width, height, depthFormat } = frame;
    if (this.layers.length === 0) {
      for (let i = 0; i < 2; i++)
        this.layers.push(
          targets.acquire(width, height, depthFormat, { color: [this.colorFormat], sampledDepth: true }),
        );
      this.accumulation = targets.acquire(width, height, null, { color: [this.colorFormat] });
    }
    const layer = this.layers[(k - 1) % 2]!;
    const previous = this.layers[k % 2]!;
    const accumulation = this.accumulation!;
    device.state.push({
      scissor: { enabled: false },
      colorMask: [true, true, true, true],
      viewport: [0, 0, width, height],
    });
    try {
      // The layer's depth starts as the opaque scene's: hidden fragments fail the ordinary depth test.
      gl.bindFramebuffer(gl.READ_FRAMEBUFFER, frame.handle);
      gl.bindFramebuffer(gl.DRAW_FRAMEBUFFER, layer.handle);
      gl.blitFramebuffer(0, 0, width, height, 0, 0, width, height, gl.DEPTH_BUFFER_BIT, gl.NEAREST);
      gl.bindFramebuffer(gl.FRAMEBUFFER, layer.handle);
      gl.clearBufferfv(gl.COLOR, 0, new Float32Array(4));
      const convention = this.view.convention;
      const peel =
        k > 1
          ? {
              depth: previous.depthTexture!.handle,
              farther: convention.depthFunc === 'less' ? (1 as const) : (-1 as const),
              epsilon: depthFormat.startsWith('depth24') ? 2 ** -23 : 0,
            }
          : undefined;
      device.state.push({
        depth: { test: true, write: true, func: convention.depthFunc },
        blend: { enabled: false },
        stencil: { test: false },
      });
      // The solids' depth first, outside the layer's query (the CSG library runs queries of its own):
      // the shapes then depth-test against it, and where they are nearer they overwrite the solids' colour.
      const solids = this.solids && this.solids.peeledProducts > 0 ? this.solids : null;
      let query: WebGLQuery | null = null;
      try {
        solids?.peelDepth(k, peel?.depth, this.items.length === 0);
        query = this.adaptive === 'synchronous' || this.recording ? gl.createQuery() : null;
        if (query) gl.beginQuery(gl.ANY_SAMPLES_PASSED, query);
        solids?.peelShade(pass);
        for (const item of this.items) {
          // Glass receives the merged shadow maps, as sorted transparency does.
          const merged = this.services.mergedShadowsOf(item);
          this.services.shade(item, pass, {
            opaque: false,
            faces: 'both',
            ...(peel ? { peel } : {}),
            ...(merged ? { shadowedLights: merged } : {}),
          });
        }
      } finally {
        device.state.pop();
        if (query) gl.endQuery(gl.ANY_SAMPLES_PASSED);
      }
      pass.noteDrawn(this.items.length);
      for (const overlay of this.overlays) overlay.drawOnLayer(k, layer, this.view, solids?.peeledShapes ?? []);
      this.peeled = k;
      const hasFragments = query ? this.answer(query) : true;
      if (hasFragments) this.nonEmpty = k;
      if (hasFragments || k === 1) {
        gl.bindFramebuffer(gl.FRAMEBUFFER, accumulation.handle);
        if (k === 1) gl.clearBufferfv(gl.COLOR, 0, new Float32Array(4));
        // Under-blending: what is already accumulated lies in front of this layer.
        drawImage(resources, layer.colorTextures[0]!, 'linear', [
          'one-minus-dst-alpha',
          'one',
          'one-minus-dst-alpha',
          'one',
        ]);
      }
    } finally {
      gl.bindFramebuffer(gl.FRAMEBUFFER, frame.handle);
      device.state.pop();
    }
  }

  /** Whether the layer's query saw samples: now on synchronous contexts, in a later frame in browsers (then true). */
  private answer(query: WebGLQuery): boolean {
    const { gl } = this.services.resources.device;
    if (this.adaptive === 'lagged') {
      this.queries.push(query);
      return true;
    }
    if (!gl.getQueryParameter(query, gl.QUERY_RESULT_AVAILABLE)) gl.finish();
    const ready = Boolean(gl.getQueryParameter(query, gl.QUERY_RESULT_AVAILABLE));
    const passed = ready ? Boolean(gl.getQueryParameter(query, gl.QUERY_RESULT)) : true;
    gl.deleteQuery(query);
    return passed;
  }

  private composite(): void {
    const { resources } = this.services;
    if (this.accumulation) {
      resources.device.state.push({ viewport: [0, 0, this.accumulation.width, this.accumulation.height] });
      try {
        drawImage(resources, this.accumulation.colorTextures[0]!, this.services.view.output, [
          'one',
          'one-minus-src-alpha',
          'one',
          'one-minus-src-alpha',
        ]);
      } finally {
        resources.device.state.pop();
      }
    }
    if (this.history && this.queries.length > 0) {
      const { gl } = resources.device;
      if (this.history.queries) for (const q of this.history.queries) gl.deleteQuery(q);
      this.history.queries = [...this.queries];
    }
  }

  /** Reads the queries of an earlier frame if they have answered: the leading non-empty layers. */
  private readLaggedAnswers(): void {
    const history = this.history!;
    const { gl } = this.services.resources.device;
    const queries = history.queries;
    if (!queries?.every((q) => gl.getQueryParameter(q, gl.QUERY_RESULT_AVAILABLE))) return;
    const firstEmpty = queries.findIndex((q) => !gl.getQueryParameter(q, gl.QUERY_RESULT));
    history.known = firstEmpty < 0 ? queries.length : firstEmpty;
    for (const q of queries) gl.deleteQuery(q);
    history.queries = null;
  }
}

/** A full-screen copy of `source` into the bound target with a blend function (premultiplied colour). */
function drawImage(
  resources: RenderResources,
  source: GpuTexture,
  output: ColorOutput,
  func: readonly [
    'one' | 'one-minus-dst-alpha',
    'one' | 'one-minus-src-alpha',
    'one' | 'one-minus-dst-alpha',
    'one' | 'one-minus-src-alpha',
  ],
): void {
  const { device } = resources;
  const program = resources.programs.get(presentProgramKey({ output }), () => composePresentProgram({ output }));
  device.state.push({
    depth: { test: false, write: false },
    stencil: { test: false },
    cull: { enabled: false },
    colorMask: [true, true, true, true],
    blend: { enabled: true, equation: ['add', 'add'], func },
  });
  try {
    program.use();
    program.set({ uColorMatrix: [1, 0, 0, 0, 1, 0, 0, 0, 1], uAmount: 0 });
    program.setTexture('uSource', source.handle);
    device.gl.bindVertexArray(null);
    device.gl.drawArrays(device.gl.TRIANGLES, 0, 3);
    resources.countDraw(1);
  } finally {
    device.state.pop();
  }
}
