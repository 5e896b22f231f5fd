/**
 * Transparent display of alternatives: of each alternative only the front-
 * most layer is blended over the opaque scene, with the alternative's alpha. After
 * the opaque scene (the main pass, which leaves alternatives out):
 * 1. the opaque depth is saved into a depth texture (a blit), to be written back later;
 * 2. one pass marks, for every alternative in its own stencil bit, where any of its
 *    fragments lies in front of the opaque depth (no colour or depth writes);
 * 3. per alternative, one pass: clear depth inside its marked area, draw the
 *    alternative there depth-only to find its front layer, draw it again with depth
 *    EQUAL blending its colour by alpha, and write the saved opaque depth back inside
 *    the area, so later passes (other alternatives, transparency, highlighting) test
 *    against the opaque scene again.
 * Step 3 is one declared pass because, seen from the frame, it leaves depth as it found it.
 * Alternatives are blended in the order they are first met in the scene; a nearer one
 * drawn before a farther one blends in the wrong order where they overlap, which is
 * hardly visible.
 *
 * In a reflected view (a planar mirror's reflection, a cube face) the technique joins the
 * view's pass and, at its end, blends each alternative over it with its alpha, farthest
 * first, without the front-layer passes: every face the view sees is blended, which is
 * the front layer exactly for a convex single-sided alternative (as sorted glass is).
 *
 * A CSG solid in an alternative has no faces of its own: its front layer is the solid's
 * depth, laid down by the CSG module (through `CasterSolids`) where the alternative's
 * shapes are drawn depth-only, and its primitives are shaded with depth EQUAL on it. The
 * mark is found the same way, on the opaque depth, which is written back at once.
 */
import { mat4, type ReadonlyMat4 } from 'gl-matrix';
import type { RenderTarget } from '../../gl/framebuffer.js';
import type { Alternative } from '../../scene/alternative.js';
import type { Shape } from '../../scene/shape.js';
import { composeDepthRestoreProgram, depthRestoreProgramKey } from '../../shaders/depth-restore-program.js';
import { composeRegionClearProgram, regionClearProgramKey } from '../../shaders/region-clear-program.js';
import type { DrawItem } from '../core/draw-item.js';
import type { Engine } from '../core/engine.js';
import type { FrameServices } from '../core/frame-services.js';
import { color, depth, stencil, texture } from '../core/pass-declaration.js';
import { PassPlanningError, StencilBudgetError } from '../core/pass-planner.js';
import { Technique, type ActivePass, type TechniqueFrame } from '../core/technique.js';
import type { CasterSolids } from '../shadows/caster-solids.js';

const PREFIX = 'alternative:';
// Plural: no alternative's id can make a pass of its own collide with these.
const SAVE = 'alternatives:save-depth';
const MARK = 'alternatives:mark';
const SAVED_DEPTH = 'alternatives:opaque-depth';
const bitName = (id: string) => `${PREFIX}${id}`;

/** One alternative of the frame: its id, alpha, and how many shape instances it has. */
export interface AlternativeGroup {
  readonly id: string;
  readonly alpha: number;
  readonly shapes: number;
  /** The attribute first met for the id, for messages. */
  readonly attribute: Alternative;
}

/**
 * Groups the Alternative attributes met by the pre-inspection by id, in the order met.
 * Two attributes of one id with different alphas contradict each other and are refused.
 */
export class AlternativeDeclarations {
  private readonly groups = new Map<string, { id: string; alpha: number; shapes: number; attribute: Alternative }>();

  /** Counts one shape instance under `attribute`. */
  collect(attribute: Alternative): void {
    const group = this.groups.get(attribute.alternativeId);
    if (!group) {
      this.groups.set(attribute.alternativeId, {
        id: attribute.alternativeId,
        alpha: attribute.alpha,
        shapes: 1,
        attribute,
      });
      return;
    }
    if (group.alpha !== attribute.alpha) {
      throw new PassPlanningError(
        `${group.attribute.label()} and ${attribute.label()} both name alternative "${attribute.alternativeId}" but give alpha ${group.alpha} and ${attribute.alpha}; one alternative has one alpha`,
      );
    }
    group.shapes++;
  }

  /** The alternatives in the order first met. */
  get list(): AlternativeGroup[] {
    return [...this.groups.values()];
  }
}

/**
 * The CSG solids of one alternative: collected once per frame, each use (mark, front
 * layer, colour) draws and forgets a collection of its own; the draw items of their
 * shapes, by shape and placement, shade the primitives.
 */
interface AlternativeSolids {
  readonly mark: CasterSolids;
  readonly depth: CasterSolids;
  readonly colour: CasterSolids;
  readonly items: Map<string, DrawItem>;
}

/** A shape instance's key: the shape and its placement. */
const instanceKey = (shape: Shape, worldMatrix: ReadonlyMat4) => `${shape.id}@${Array.from(worldMatrix).join(',')}`;

/** Draws each alternative's front layer blended over the opaque scene. */
export class AlternativeTechnique extends Technique {
  private readonly items = new Map<string, DrawItem[]>();
  /** Per alternative id, its CSG solids, made when the first is met. */
  private readonly solids = new Map<string, AlternativeSolids>();
  /** An empty collection that told a shape apart from CSG shapes, kept for the next such question. */
  private probe: CasterSolids | null = null;
  /** Alternatives' shapes met in each reflected view's pass, blended when that pass ends. */
  private readonly reflected = new Map<string, { item: DrawItem; alpha: number }[]>();
  private saved: RenderTarget | null = null;

  constructor(
    private readonly services: FrameServices,
    private readonly alternatives: readonly AlternativeGroup[],
    stencilBits: number,
  ) {
    super();
    if (alternatives.length > stencilBits) {
      throw new StencilBudgetError(
        `${alternatives.length} Alternatives (${alternatives.map((a) => `"${a.id}"`).join(', ')}) need one stencil bit each to mark where they are visible, but the frame target has ${stencilBits} stencil bits; show at most ${stencilBits} alternatives at once (a Switch can hide the others)`,
      );
    }
    for (const a of alternatives) this.items.set(a.id, []);
  }

  /** @inheritdoc */
  get label(): string {
    return 'AlternativeTechnique for Alternative';
  }

  /** @inheritdoc */
  override start(frame: TechniqueFrame): void {
    frame.joinPass('main');
    for (const name of this.services.reflectionPasses) {
      frame.joinPass(name);
      this.reflected.set(name, []);
    }
    frame.filterEveryPass();
    const ids = this.alternatives.map((a) => `"${a.id}"`).join(', ');
    frame.requestPass({
      name: SAVE,
      type: 'non-shading',
      reads: [depth()],
      writes: [texture(SAVED_DEPTH)],
      reason: `keeps the opaque depth to write it back where alternatives replace it`,
    });
    frame.requestPass({
      name: MARK,
      type: 'non-shading',
      reads: [depth()],
      writes: this.alternatives.map((a) => stencil(bitName(a.id))),
      reason: `marks where each of ${this.alternatives.length} alternative${this.alternatives.length === 1 ? '' : 's'} (${ids}) lies in front of the opaque depth, one stencil bit each`,
    });
    for (const a of this.alternatives) {
      frame.requestPass({
        name: bitName(a.id),
        type: 'full-shading',
        reads: [depth(), stencil(bitName(a.id)), texture(SAVED_DEPTH)],
        writes: [color('over')],
        reason: `${a.shapes} shape instance${a.shapes === 1 ? '' : 's'} of alternative "${a.id}": finds its front layer in its marked area, blends it with alpha ${a.alpha} (depth equal), restores the opaque depth there`,
      });
    }
  }

  /**
   * Alternatives stay out of every shading pass but their own; the main pass remembers
   * them, shapes of CSG solids with their solid.
   */
  override prepareEval(pass: ActivePass, shape: Shape, engine: Engine): boolean {
    if (pass.name.startsWith('alternative') || (pass.type !== 'full-shading' && pass.type !== 'single-light'))
      return true;
    const alternative = engine.mono('alternative')?.attribute as Alternative | undefined;
    if (!alternative) return true;
    if (pass.name === 'main' && !this.addSolid(alternative.alternativeId, shape, engine))
      this.items.get(alternative.alternativeId)?.push(this.services.items.collect(shape, engine));
    const reflected = this.reflected.get(pass.name);
    if (reflected && pass.declaration.view)
      reflected.push({
        item: this.services.itemsFor(pass.declaration.view).collect(shape, engine),
        alpha: alternative.alpha,
      });
    return false;
  }

  /** At the end of a reflected view's pass, its target, stencil region and depth still in place, its alternatives go over it. */
  override finishPass(pass: ActivePass): void {
    const reflected = this.reflected.get(pass.name);
    if (!reflected || reflected.length === 0) return;
    // Farthest first: view-space depth is negative in front of the camera.
    reflected.sort((a, b) => a.item.viewDepth - b.item.viewDepth);
    const { device } = this.services.resources;
    for (const { item, alpha } of reflected) {
      if (alpha <= 0) continue;
      device.state.push({
        depth: { write: false },
        blend: {
          enabled: true,
          equation: ['add', 'add'],
          func: ['constant-alpha', 'one-minus-constant-alpha', 'zero', 'one'],
          color: [0, 0, 0, alpha],
        },
      });
      try {
        const merged = this.services.mergedShadowsOf(item);
        this.services.shade(item, pass, { opaque: true, ...(merged ? { shadowedLights: merged } : {}) });
      } finally {
        device.state.pop();
      }
    }
    pass.noteDrawn(reflected.length);
    reflected.length = 0;
  }

  /** Every pass of this technique draws its remembered shapes itself. */
  override preparePass(pass: ActivePass): boolean {
    if (pass.name === SAVE) this.saveDepth();
    else if (pass.name === MARK) this.mark(pass);
    else {
      const a = this.alternatives.find((x) => bitName(x.id) === pass.name);
      if (a) this.drawAlternative(a, pass);
    }
    return false;
  }

  /** @inheritdoc */
  override stop(): void {
    if (this.saved) this.services.targets.release(this.saved);
    this.saved = null;
    this.solids.clear();
  }

  /** Collects `shape` with its draw item when it is part of a CSG solid, and says whether it was. */
  private addSolid(id: string, shape: Shape, engine: Engine): boolean {
    const { resources } = this.services;
    // Without the CSG module no shape is part of a solid.
    if (!resources.drawsCasterSolids) return false;
    let solids = this.solids.get(id);
    if (solids) {
      if (!solids.mark.add(shape, engine)) return false;
    } else {
      const mark = (this.probe ??= resources.makeCasterSolids());
      if (!mark.add(shape, engine)) return false;
      this.probe = null;
      solids = { mark, depth: resources.makeCasterSolids(), colour: resources.makeCasterSolids(), items: new Map() };
      this.solids.set(id, solids);
    }
    solids.depth.add(shape, engine);
    solids.colour.add(shape, engine);
    solids.items.set(instanceKey(shape, engine.worldMatrix), this.services.items.collect(shape, engine));
    return true;
  }

  /**
   * Draws the CSG solids of collection `use` of alternative `a` into the bound target: each
   * product's depth where nearer (renderCSG), then, unless only the depth is asked for,
   * its primitives with depth EQUAL, shaded as the alternative's other shapes are.
   */
  private drawSolids(a: AlternativeGroup, use: 'mark' | 'depth' | 'colour', pass: ActivePass): number {
    const solids = this.solids.get(a.id);
    if (!solids || solids[use].empty) return 0;
    const { view, resources } = this.services;
    const clipFromWorld = mat4.multiply(
      new Float64Array(16) as unknown as mat4,
      Float64Array.from(view.projection) as unknown as mat4,
      view.view as mat4,
    );
    const clip = (worldMatrix: ReadonlyMat4) =>
      Float32Array.from(mat4.multiply(new Float64Array(16) as unknown as mat4, clipFromWorld, worldMatrix));
    let drawn = 0;
    // The CSG library sets depth and cull behind the state cache's back: the cache must hold what is bound.
    resources.device.state.flush();
    solids[use].draw(
      clip,
      use === 'depth'
        ? undefined
        : (worldMatrix, shapes) => {
            for (const shape of shapes) {
              const item = solids.items.get(instanceKey(shape, worldMatrix));
              if (!item) continue;
              const merged = this.services.mergedShadowsOf(item);
              this.services.shade(item, pass, {
                opaque: true,
                csg: { clipFromObject: clip(worldMatrix) },
                ...(merged ? { shadowedLights: merged } : {}),
              });
              drawn++;
            }
          },
    );
    return drawn;
  }

  /** Writes the saved opaque depth back under the bound stencil test. */
  private restoreDepth(): void {
    const { resources } = this.services;
    const { device } = resources;
    device.state.push({
      colorMask: [false, false, false, false],
      depth: { test: true, func: 'always', write: true },
      cull: { enabled: false },
      blend: { enabled: false },
    });
    try {
      const restore = resources.programs.get(depthRestoreProgramKey, composeDepthRestoreProgram);
      restore.use();
      restore.setTexture('uSavedDepth', this.saved!.depthTexture!.handle);
      device.state.flush();
      device.gl.bindVertexArray(null);
      device.gl.drawArrays(device.gl.TRIANGLES, 0, 3);
      resources.countDraw(1);
    } finally {
      device.state.pop();
    }
  }

  private saveDepth(): void {
    const { gl } = this.services.resources.device;
    const frame = this.services.frame;
    if (!frame?.depthFormat) {
      throw new PassPlanningError(
        `${this.label}: alternatives write the opaque depth back after each one, so the frame target ${frame ? `"${frame.label}" needs a depth buffer` : 'cannot be the canvas'}`,
      );
    }
    const { width, height } = frame;
    this.saved = this.services.targets.acquire(width, height, frame.depthFormat, { color: [], sampledDepth: true });
    this.services.resources.device.state.push({ scissor: { enabled: false } });
    try {
      gl.bindFramebuffer(gl.READ_FRAMEBUFFER, frame.handle);
      gl.bindFramebuffer(gl.DRAW_FRAMEBUFFER, this.saved.handle);
      gl.blitFramebuffer(0, 0, width, height, 0, 0, width, height, gl.DEPTH_BUFFER_BIT, gl.NEAREST);
    } finally {
      gl.bindFramebuffer(gl.FRAMEBUFFER, frame.handle);
      this.services.resources.device.state.pop();
    }
  }

  private mark(pass: ActivePass): void {
    const { device } = this.services.resources;
    let drawn = 0;
    for (const a of this.alternatives) {
      const { mask } = pass.stencil(bitName(a.id));
      device.state.push({
        colorMask: [false, false, false, false],
        depth: { test: true, write: false, func: this.services.view.convention.depthFunc },
        stencil: { test: true, func: ['always', mask, mask], op: ['keep', 'keep', 'replace'], writeMask: mask },
      });
      try {
        drawn += this.shadeAll(a, pass);
        // A solid is marked where its depth, laid over the opaque depth, is its own; that depth goes back at once.
        const solids = this.drawSolids(a, 'mark', pass);
        if (solids > 0) {
          drawn += solids;
          device.state.push({
            stencil: { test: true, func: ['equal', mask, mask], op: ['keep', 'keep', 'keep'], writeMask: 0 },
          });
          try {
            this.restoreDepth();
          } finally {
            device.state.pop();
          }
        }
      } finally {
        device.state.pop();
      }
    }
    pass.noteDrawn(drawn);
  }

  private drawAlternative(a: AlternativeGroup, pass: ActivePass): void {
    const { resources, view } = this.services;
    const { device } = resources;
    const { gl } = device;
    const { mask } = pass.stencil(bitName(a.id));
    const inArea = {
      test: true,
      func: ['equal', mask, mask] as const,
      op: ['keep', 'keep', 'keep'] as const,
      writeMask: 0,
    };
    const fullscreen = () => {
      device.state.flush();
      gl.bindVertexArray(null);
      gl.drawArrays(gl.TRIANGLES, 0, 3);
      resources.countDraw(1);
    };
    device.state.push({ stencil: inArea, cull: { enabled: false }, blend: { enabled: false } });
    try {
      // Depth only: clear the marked area to the far value, then the alternative's nearest fragments.
      device.state.push({
        colorMask: [false, false, false, false],
        depth: { test: true, func: 'always', write: true },
      });
      try {
        const clear = resources.programs.get(regionClearProgramKey, composeRegionClearProgram);
        clear.use();
        clear.set({ uColor: [0, 0, 0, 0], uDepth: view.convention.clearDepth });
        fullscreen();
        device.state.push({ depth: { func: view.convention.depthFunc } });
        try {
          this.shadeAll(a, pass);
          this.drawSolids(a, 'depth', pass);
        } finally {
          device.state.pop();
        }
      } finally {
        device.state.pop();
      }
      // Colour of the front layer only: depth equal, blended by the alternative's alpha.
      if (a.alpha > 0) {
        device.state.push({
          depth: { test: true, func: 'equal', write: false },
          blend: {
            enabled: true,
            equation: ['add', 'add'],
            func: ['constant-alpha', 'one-minus-constant-alpha', 'zero', 'one'],
            color: [0, 0, 0, a.alpha],
          },
        });
        try {
          pass.noteDrawn(this.shadeAll(a, pass) + this.drawSolids(a, 'colour', pass));
        } finally {
          device.state.pop();
        }
      }
      // The opaque depth back where the front layer replaced it.
      device.state.push({
        colorMask: [false, false, false, false],
        depth: { test: true, func: 'always', write: true },
      });
      try {
        const restore = resources.programs.get(depthRestoreProgramKey, composeDepthRestoreProgram);
        restore.use();
        restore.setTexture('uSavedDepth', this.saved!.depthTexture!.handle);
        fullscreen();
      } finally {
        device.state.pop();
      }
    } finally {
      device.state.pop();
    }
  }

  /**
   * Draws every shape of an alternative with the same program in all three uses
   * (mark, depth, colour), so depth EQUAL meets the very depths the depth pass wrote.
   * Shaded as opaque: the alternative's alpha, not the material's, weighs its colour.
   */
  private shadeAll(a: AlternativeGroup, pass: ActivePass): number {
    const items = this.items.get(a.id) ?? [];
    for (const item of items) {
      const merged = this.services.mergedShadowsOf(item);
      this.services.shade(item, pass, { opaque: true, ...(merged ? { shadowedLights: merged } : {}) });
    }
    return items.length;
  }
}
