/**
 * How a shading pass draws a shape by default: with its local technique, told which
 * lights the pass adds, which merged shadow lookups and which reflection apply to it.
 * Techniques that draw otherwise do so in their own `render`. A replayed pass drawn
 * plainly keeps what its draws sent, as a draw list (below).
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
import type { GLDevice } from '../../gl/device.js';
import type { GpuProgram, UniformSlot, UniformValue } from '../../gl/program.js';
import type { RenderStateChange } from '../../gl/render-state.js';
import type { GpuTexture } from '../../gl/texture.js';
import type { Texture } from '../../scene/texture.js';
import type { RecordedMeshDraw } from '../resources/mesh-buffers.js';
import type { RenderResources } from '../resources/render-resources.js';
import type { PassCuller } from '../culling/pass-culling.js';
import type { PassView } from './pass-view.js';
import { frontToBackOrder } from '../culling/draw-order.js';
import type { RenderState } from '../../gl/render-state.js';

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

/*
 * Recorded draw lists: a replayed pass (see `TraversalRecorder`) still resolves every
 * instance per frame — draw item, shading options, shader, program, uniforms, culling,
 * vertex array — although nothing of that changes while the scene, the pass's view and
 * the frame's effects stand. Where the standard program draws every instance of such a
 * pass plainly (no shadow lookup, reflection, bump, skin or peeling), the pass records,
 * once, what each draw sent, and later frames run the list: per draw only the uniforms
 * that differ from the draw before it (compared when the list was recorded, sent as
 * float32 arrays), the face culling where it changes, the vertex array and the call.
 */
/** What one plain draw of the standard program sent, as the shader hands it to a recording list. */
export interface PlainDraw {
  /** The program drawn with. */
  readonly program: GpuProgram;
  /** The light set's uniforms (`GpuProgram.setGroup`'s record). */
  readonly lights: Record<string, UniformValue>;
  /** Uniforms set from arrays never written (`GpuProgram.setUnchangingAt`), with their values. */
  readonly arraySlots: readonly UniformSlot[];
  /** Their values, in the order of `arraySlots`. */
  readonly arrays: readonly ArrayLike<number>[];
  /** Float uniforms set from numbers. */
  readonly numberSlots: readonly UniformSlot[];
  /** Their values. */
  readonly numbers: readonly number[];
  /** The diffuse map bound, with the scene texture it was made from; null for none. */
  readonly texture: { readonly uniform: string; readonly source: Texture; readonly gpu: GpuTexture } | null;
  /** The face culling pushed for the draw (a frozen change). */
  readonly cull: RenderStateChange;
  /** The mesh draw. */
  readonly mesh: RecordedMeshDraw;
  /** Triangles drawn, for the frame's counters. */
  readonly triangles: number;
}

/** Where a shader hands what it drew while a list records (`StandardShader.recordInto`). */
export interface DrawRecorder {
  /** One plain draw of the instance being drawn. */
  add(draw: PlainDraw): void;
  /** The instance is drawn in a way a list does not replay: the pass records no list. */
  refuse(): void;
}

/** A recorded draw, with what it sends after the draw before it in the list. */
interface ListedDraw extends PlainDraw {
  /** Position of its instance in the recorded traversal. */
  readonly index: number;
  /** Whether the draw before it in the list has its program and light set, so that `changes` suffice. */
  readonly follows: boolean;
  /** The uniforms whose values differ from the draw before's. */
  readonly changedSlots: readonly UniformSlot[];
  /** Their values as float32, ready to send. */
  readonly changedValues: readonly Float32Array[];
  /** Whether its diffuse map differs from the draw before's. */
  readonly textureChanges: boolean;
}

/** What a list depends on besides the recorded traversal: the view, the colour write, the context. */
class PassKey {
  private readonly numbers = new Float64Array(36);
  private output = '';
  private fragmentDepth = '';
  private orthographic = false;
  private opaque = false;
  private epoch = -1;

  /** Whether the key was taken of this view, write and context. */
  matches(view: PassView, opaque: boolean, epoch: number): boolean {
    if (
      this.epoch !== epoch ||
      this.opaque !== opaque ||
      this.output !== view.output ||
      this.fragmentDepth !== view.fragmentDepth ||
      this.orthographic !== view.camera.orthographic
    )
      return false;
    const n = this.numbers;
    for (let i = 0; i < 16; i++) if (n[i] !== view.view[i] || n[16 + i] !== view.projection[i]) return false;
    return (
      n[32] === view.fragmentDepthCoefficients[0] &&
      n[33] === view.fragmentDepthCoefficients[1] &&
      n[34] === view.width &&
      n[35] === view.height
    );
  }

  /** Takes the key of this view, write and context. */
  take(view: PassView, opaque: boolean, epoch: number): void {
    const n = this.numbers;
    n.set(view.view, 0);
    n.set(view.projection, 16);
    n[32] = view.fragmentDepthCoefficients[0];
    n[33] = view.fragmentDepthCoefficients[1];
    n[34] = view.width;
    n[35] = view.height;
    this.output = view.output;
    this.fragmentDepth = view.fragmentDepth;
    this.orthographic = view.camera.orthographic;
    this.opaque = opaque;
    this.epoch = epoch;
  }
}

/** One pass's key as of its last run, and its list if it has one. */
interface PassEntry {
  readonly key: PassKey;
  /** The recorded traversal the list draws, or that the pass last drew. */
  instances: readonly RecordedShape[] | undefined;
  /** The list; null when recording one failed for these instances and key (not tried again). */
  list: DrawList | null | undefined;
}

/** How a list draws an instance it has no draw for, or after it stopped standing: as the pass would without a list. */
export type InstanceDrawer = (instance: RecordedShape) => void;

/** The recorded draw lists of one renderer's passes, by pass name. */
export class DrawLists {
  private readonly passes = new Map<string, PassEntry>();
  private listed = 0;

  /** Passes that ran from a list since {@link beginEvaluation}. */
  get ran(): number {
    return this.listed;
  }

  /** Starts an evaluation of the scene: counts its passes run from lists. */
  beginEvaluation(): void {
    this.listed = 0;
  }

  /**
   * Draws the replayed pass `name` of `instances` in `view`: from its list while the
   * list stands; otherwise by `draw` per visible instance, recording a list while
   * `recordable` and the view and instances stood since the pass's last run. `recordable`:
   * every draw of the pass is the standard shader's with nothing but the instance's own
   * state (no sorter, no claimed or merged lights, no reflections, the camera's view).
   * Returns the instances drawn.
   */
  replay(
    name: string,
    instances: readonly RecordedShape[],
    view: PassView,
    opaque: boolean,
    recordable: { readonly resources: RenderResources; readonly recorder: RecordingShader } | null,
    cull: PassCuller | null,
    draw: InstanceDrawer,
  ): number {
    const epoch = recordable?.resources.device.epoch ?? -1;
    const entry = this.entryOf(name);
    const stood = entry.key.matches(view, opaque, epoch);
    if (recordable && stood && entry.instances === instances) {
      let list = entry.list;
      // A texture replaced (an image loaded): recorded again.
      if (list && !list.stands()) entry.list = list = undefined;
      if (list) {
        const drawn = list.run(instances, cull, draw);
        if (drawn >= 0) {
          this.listed++;
          return drawn;
        }
        // A mesh was re-uploaded or evicted under the list: the rest was drawn without it.
        entry.list = null;
        return -drawn - 1;
      }
      if (list === undefined) {
        const builder = new DrawListBuilder();
        recordable.recorder.recordInto(builder);
        let drawn = 0;
        try {
          drawn = drawEach(instances, cull, draw, builder);
        } finally {
          recordable.recorder.recordInto(undefined);
        }
        const reorder = opaque && orderFree(recordable.resources.device.state.current);
        entry.list = builder.finish(recordable.resources, reorder ? { instances, view } : null);
        return drawn;
      }
    }
    if (!stood || entry.instances !== instances) {
      entry.key.take(view, opaque, epoch);
      entry.instances = instances;
      entry.list = undefined;
    }
    return drawEach(instances, cull, draw, undefined);
  }

  /**
   * Notes the view of a pass that traversed the scene, and the traversal it recorded
   * (undefined for none), so that the replay following it knows whether both stood.
   */
  noteTraversed(
    name: string,
    view: PassView,
    opaque: boolean,
    device: GLDevice,
    recorded: readonly RecordedShape[] | undefined,
  ): void {
    const entry = this.entryOf(name);
    entry.key.take(view, opaque, device.epoch);
    entry.instances = recorded;
    entry.list = undefined;
  }

  private entryOf(name: string): PassEntry {
    let entry = this.passes.get(name);
    if (!entry) {
      // Pass names are few and stable; a renderer drawing ever new ones starts afresh.
      if (this.passes.size >= MAX_PASSES) this.passes.clear();
      entry = { key: new PassKey(), instances: undefined, list: undefined };
      this.passes.set(name, entry);
    }
    return entry;
  }

  /** Forgets every list (the renderer is disposed). */
  clear(): void {
    this.passes.clear();
  }
}

/** A shader that can hand its draws to a recording list. */
export interface RecordingShader {
  /** Hands every draw to `recorder` until called with undefined. */
  recordInto(recorder: DrawRecorder | undefined): void;
}

const MAX_PASSES = 64;

/**
 * Whether opaque draws under `state` give the same image in any order but where two
 * surfaces tie in depth: a depth test that writes, no blending and no stencil.
 */
function orderFree(state: RenderState): boolean {
  const { depth } = state;
  return (
    depth.test &&
    depth.write &&
    (depth.func === 'less' || depth.func === 'lequal' || depth.func === 'greater' || depth.func === 'gequal') &&
    !state.blend.enabled &&
    !state.stencil.test
  );
}

/** Draws the visible instances of `instances` by `draw`, telling `builder` which instance each draw is of. */
function drawEach(
  instances: readonly RecordedShape[],
  cull: PassCuller | null,
  draw: InstanceDrawer,
  builder: DrawListBuilder | undefined,
): number {
  let drawn = 0;
  for (let i = 0; i < instances.length; i++) {
    const instance = instances[i]!;
    if (cull && !cull.instance(i, instance.shape)) continue;
    builder?.begin(i);
    draw(instance);
    builder?.end();
    drawn++;
  }
  return drawn;
}

/** Collects a pass's draws, one per visible instance, while it is drawn the usual way. */
class DrawListBuilder implements DrawRecorder {
  private readonly draws: (PlainDraw & { readonly index: number })[] = [];
  private index = -1;
  private count = 0;
  private refused = false;

  begin(index: number): void {
    this.index = index;
    this.count = 0;
  }

  end(): void {
    // Drawn by another shader, or in several draws: not what a list replays.
    if (this.count !== 1) this.refused = true;
  }

  add(draw: PlainDraw): void {
    this.count++;
    this.draws.push({ ...draw, index: this.index });
  }

  refuse(): void {
    this.refused = true;
  }

  /**
   * The list of the draws collected, or null when some instance was not drawn plainly;
   * with `order`, its draws front to back where that cannot change the image (./draw-order.ts).
   */
  finish(
    resources: RenderResources,
    order: { readonly instances: readonly RecordedShape[]; readonly view: PassView } | null,
  ): DrawList | null {
    if (this.refused || this.draws.length === 0) return null;
    let draws = this.draws;
    if (order) {
      const { instances, view } = order;
      const { camera } = view;
      const permutation = frontToBackOrder(
        draws.map((d) => ({ bounds: instances[d.index]!.shape.bounds, worldMatrix: instances[d.index]!.worldMatrix })),
        {
          view: view.view,
          projection: view.projection,
          orthographic: camera.orthographic,
          near: camera.near,
          far: view.infiniteFar ? Infinity : camera.far,
        },
      );
      if (permutation) draws = permutation.map((k) => this.draws[k]!);
    }
    const listed: ListedDraw[] = [];
    let before: PlainDraw | undefined;
    for (const draw of draws) {
      const follows = before !== undefined && before.program === draw.program && before.lights === draw.lights;
      const changedSlots: UniformSlot[] = [];
      const changedValues: Float32Array[] = [];
      if (follows) {
        draw.arraySlots.forEach((slot, i) => {
          const j = before!.arraySlots.indexOf(slot);
          if (j < 0 || !sameValues(before!.arrays[j]!, draw.arrays[i]!)) {
            changedSlots.push(slot);
            changedValues.push(new Float32Array(draw.arrays[i]!));
          }
        });
        draw.numberSlots.forEach((slot, i) => {
          const j = before!.numberSlots.indexOf(slot);
          if (j < 0 || Math.fround(before!.numbers[j]!) !== Math.fround(draw.numbers[i]!)) {
            changedSlots.push(slot);
            changedValues.push(new Float32Array([draw.numbers[i]!]));
          }
        });
      }
      const textureChanges = draw.texture !== null && (!follows || before!.texture?.gpu !== draw.texture.gpu);
      listed.push({ ...draw, follows, changedSlots, changedValues, textureChanges });
      before = draw;
    }
    return new DrawList(listed, resources, draws !== this.draws);
  }
}

function sameValues(a: ArrayLike<number>, b: ArrayLike<number>): boolean {
  if (a.length !== b.length) return false;
  for (let i = 0; i < a.length; i++) if (Math.fround(a[i]!) !== Math.fround(b[i]!)) return false;
  return true;
}

/** A pass's recorded draws, run while what they were recorded from stands. */
class DrawList {
  private readonly programs: readonly GpuProgram[];
  private readonly textures: readonly (readonly [Texture, GpuTexture])[];
  /** In a reordered list, which traversal positions have a draw in it. */
  private readonly listedAt: Uint8Array | null;

  /** `reordered`: the draws are not in traversal order (front to back). */
  constructor(
    private readonly draws: readonly ListedDraw[],
    private readonly resources: RenderResources,
    reordered: boolean,
  ) {
    this.programs = [...new Set(draws.map((d) => d.program))];
    const textures = new Map<Texture, GpuTexture>();
    for (const d of draws) if (d.texture) textures.set(d.texture.source, d.texture.gpu);
    this.textures = [...textures];
    this.listedAt = reordered ? new Uint8Array(draws.reduce((n, d) => Math.max(n, d.index + 1), 0)) : null;
    if (this.listedAt) for (const d of draws) this.listedAt[d.index] = 1;
  }

  /** Whether its programs live and its textures are the ones the cache holds: once per frame, not per draw. */
  stands(): boolean {
    const { resources } = this;
    for (const program of this.programs) if (!program.alive) return false;
    for (const [source, gpu] of this.textures) if (resources.textures.get(source) !== gpu) return false;
    return true;
  }

  /**
   * Draws the visible instances; those without a draw in the list (culled when it was
   * recorded) by `fallback`, in traversal order or, in a reordered list, after the
   * list's. Returns the instances drawn, or, when a mesh stopped standing under it
   * (and the rest was drawn by `fallback`), −1 − that number.
   */
  run(instances: readonly RecordedShape[], cull: PassCuller | null, fallback: InstanceDrawer): number {
    const { draws, listedAt } = this;
    const { device, meshes } = this.resources;
    const state = device.state;
    let drawn = 0;
    // The draw before was this list's, so only what the next one changes need be sent.
    let chained = false;
    let pushed: RenderStateChange | undefined;
    let broken = false;
    const drawFallback = (instance: RecordedShape) => {
      if (pushed) {
        state.popKeepingCull();
        pushed = undefined;
      }
      fallback(instance);
      chained = false;
    };
    const drawListed = (listed: ListedDraw, instance: RecordedShape) => {
      if (listed.cull !== pushed) {
        if (pushed) state.popKeepingCull();
        state.push(listed.cull);
        pushed = listed.cull;
      }
      const { program } = listed;
      if (chained && listed.follows) {
        const slots = listed.changedSlots;
        const values = listed.changedValues;
        for (let s = 0; s < slots.length; s++) program.sendAt(slots[s]!, values[s]!);
        if (listed.textureChanges) program.setTexture(listed.texture!.uniform, listed.texture!.gpu.handle);
      } else sendAll(listed);
      if (!meshes.drawRecorded(listed.mesh)) {
        broken = true;
        drawFallback(instance);
        return;
      }
      this.resources.countDraw(listed.triangles);
      chained = true;
    };
    try {
      if (listedAt) {
        for (let d = 0; d < draws.length; d++) {
          const listed = draws[d]!;
          const instance = instances[listed.index]!;
          if (cull && !cull.instance(listed.index, instance.shape)) {
            chained = false;
            continue;
          }
          drawn++;
          if (broken) drawFallback(instance);
          else drawListed(listed, instance);
        }
        for (let i = 0; i < instances.length; i++) {
          if (listedAt[i] === 1) continue;
          const instance = instances[i]!;
          if (cull && !cull.instance(i, instance.shape)) continue;
          drawn++;
          drawFallback(instance);
        }
      } else {
        let next = 0;
        for (let i = 0; i < instances.length; i++) {
          const listed = draws[next];
          const own = listed !== undefined && listed.index === i;
          if (own) next++;
          const instance = instances[i]!;
          if (cull && !cull.instance(i, instance.shape)) {
            chained = false;
            continue;
          }
          drawn++;
          if (!own || broken) drawFallback(instance);
          else drawListed(listed, instance);
        }
      }
    } finally {
      if (pushed) state.popKeepingCull();
    }
    return broken ? -drawn - 1 : drawn;
  }
}

/** Sends a draw's whole state as the shader did, each uniform compared with what its program holds. */
function sendAll(draw: ListedDraw): void {
  const { program } = draw;
  program.use();
  program.setGroup(draw.lights);
  const { arraySlots, arrays, numberSlots, numbers } = draw;
  for (let i = 0; i < arraySlots.length; i++) program.setUnchangingAt(arraySlots[i], arrays[i]!);
  for (let i = 0; i < numberSlots.length; i++) program.setAt(numberSlots[i], numbers[i]!);
  if (draw.texture) program.setTexture(draw.texture.uniform, draw.texture.gpu.handle);
}
