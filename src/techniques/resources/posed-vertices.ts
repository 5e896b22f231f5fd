/**
 * Skinning once a frame instead of once per pass: a deforming shape of many vertices
 * drawn by more than one draw in its last frame (the main pass and a shadow map, mirrors, light passes,
 * outlines and highlight marks, edge-enhancement geometry) is posed by transform feedback into a vertex
 * buffer of its own — positions, and the normals and tangents where its buffers hold them, and for a
 * shape outlined the welded normals its outlines are pushed out along, interleaved — and every draw of
 * the frame reads those with the plain programs. A shape drawn once a frame keeps deforming in its one
 * program: posing it first would add a draw and buffers for nothing; so does a mesh of
 * few vertices, whose vertex stage is cheap (`POSE_ONCE_VERTICES`). The choice is
 * made at a shape's first draw of a frame and holds for all of that frame's draws, so
 * every pass puts its vertices at the same place. Nothing exists for shapes that do not deform.
 */
import { GpuBuffer } from '../../gl/buffer.js';
import type { GLDevice } from '../../gl/device.js';
import { GpuProgram } from '../../gl/program.js';
import { captureVertices } from '../../gl/transform-feedback.js';
import type { Mesh } from '../../scene/mesh.js';
import type { Shape } from '../../scene/shape.js';
import type { Skeleton } from '../../scene/skeleton.js';
import type { DeformFeatures } from '../../shaders/chunks/deform-vertex.js';
import {
  composePosedVertexProgram,
  POSED_VARYING,
  type PosedStreams,
  posedOutlineNormalOffset,
  posedStride,
  posedVertexProgramKey,
} from '../../shaders/posed-vertex-program.js';
import { type DeformationCache, deformFeaturesOf } from './deformation-cache.js';
import { type MeshBufferCache, type MeshBuffers, meshVertexArray, VertexStreams } from './mesh-buffers.js';
import type { OutlineGeometryCache } from './outline-geometry.js';

/**
 * Fewest vertices of a mesh posed once a frame. Measured (docs/benchmarks.md): bars of
 * 272 vertices drawn twice a frame were no faster posed once (1.00–1.05× in Chromium,
 * 0.90–1.15× in headless-gl), balls of 33 151 vertices 0.89–0.91×; below this a skin
 * costs the vertex stage too little to repay the posing draw.
 */
const POSE_ONCE_VERTICES = 4096;

/**
 * Frames a posed copy keeps its outline normals after the last outline drew it: two, so a
 * shape outlined in every other frame (two scenes rendered in turn) is posed once a frame.
 */
const OUTLINE_KEPT_FRAMES = 2;

/** One shape's posed copy of the buffers of one mesh cache. */
interface PosedEntry {
  /** The mesh posed: a shape given another mesh poses anew at its next draw, not before the frame. */
  readonly mesh: Mesh;
  /** The mesh's buffers it was posed from; new ones (an edited or re-uploaded mesh) pose anew. */
  readonly source: MeshBuffers;
  /**
   * For a shape outlined: the outline cache's buffers whose welded normals are posed
   * too, the source with them at the posing program's outline location, and the posed
   * buffers as outlines draw them (the outline normals in the normals' place).
   */
  readonly outline:
    | {
        readonly welded: MeshBuffers;
        readonly source: MeshBuffers;
        readonly buffers: MeshBuffers;
      }
    | undefined;
  /** The source's buffers with positions, normals and tangents replaced by the posed ones, and no skin. */
  readonly buffers: MeshBuffers;
  /** The posed vertices, interleaved. */
  readonly output: GpuBuffer;
  /** The streams posed beside the positions. */
  readonly streams: PosedStreams;
  /** The pose they hold: skeleton and its version, and the morph weights array. */
  skeleton: Skeleton | undefined;
  skeletonVersion: number;
  weights: Float32Array | undefined;
  lastUsed: number;
}

/** How one shape was drawn: its draws in the current and the last frame, and this frame's choice. */
interface Usage {
  frame: number;
  draws: number;
  lastDraws: number;
  posed: boolean;
  /** The last frame an outline drew the shape: its posed buffer carries outline normals while outlines draw it. */
  outlineFrame: number;
}

/** Posed vertex buffers of the deforming shapes of one renderer. */
export class PosedVertexCache {
  private readonly entries = new Map<MeshBufferCache, Map<Shape, PosedEntry>>();
  private readonly usage = new Map<Shape, Usage>();
  private readonly programs = new Map<string, GpuProgram>();
  /** The outline geometry outlines drew with, whose welded normals outlined shapes pose too, and the mesh cache posed with them. */
  private outlineCache: { outlines: OutlineGeometryCache; meshes: MeshBufferCache } | undefined;
  /** The last frame whose first posed draw posed the shapes that moved (`poseMoved`). */
  private sweptFrame = -1;
  /** Shapes posed once and shapes deforming per draw in the current frame, for `explain()`. */
  private frameCounts = { frame: -1, posed: 0, perDraw: 0, posings: 0, vertices: 0, outlined: new Set<Shape>() };
  /** Deforming shapes whose edge quads (Halo, TextureEdges) the current frame drew from their CPU pose, for `explain()`. */
  private edgeQuads = { frame: -1, shapes: new Set<Shape>() };

  constructor(
    private readonly device: GLDevice,
    private readonly clock: { readonly frame: number },
    private readonly deformations: DeformationCache,
  ) {}

  /**
   * The buffers to draw `shape` with from `meshes`: its posed copy (then its programs
   * take no deformation: `deformFeaturesOf` is not asked), or undefined where it does not
   * deform or deforms in each program this frame. Counts the draw; poses when the pose changed.
   */
  buffersOf(shape: Shape, meshes: MeshBufferCache): MeshBuffers | undefined {
    if (!shape.deforms || !this.use(shape).posed) return undefined;
    this.beginFrame();
    return this.posed(shape, meshes, undefined).buffers;
  }

  /**
   * `buffersOf` for an outline pushed out along the welded normals of `outlines`: the
   * posed copy of `meshes`' buffers, which then carries those normals deformed too, read
   * in the normals' place. An outline draw counts as a draw of the shape.
   */
  outlineBuffersOf(shape: Shape, meshes: MeshBufferCache, outlines: OutlineGeometryCache): MeshBuffers | undefined {
    if (!shape.deforms) return undefined;
    const use = this.use(shape);
    use.outlineFrame = use.frame;
    this.outlineCache = { outlines, meshes };
    if (!use.posed) return undefined;
    this.beginFrame();
    return this.posed(shape, meshes, outlines).outline!.buffers;
  }

  /** Counts a draw of `shape`; at its first draw of a frame, decides whether the frame poses it once. */
  private use(shape: Shape): Usage {
    const frame = this.clock.frame;
    let use = this.usage.get(shape);
    if (!use) {
      use = { frame: -1, draws: 0, lastDraws: 0, posed: false, outlineFrame: -2 };
      this.usage.set(shape, use);
    }
    if (use.frame !== frame) {
      use.lastDraws = use.frame === frame - 1 ? use.draws : 0;
      use.frame = frame;
      use.draws = 0;
      use.posed = use.lastDraws > 1 && shape.geometry.vertexCount >= POSE_ONCE_VERTICES;
      this.count(use.posed);
    }
    use.draws++;
    return use;
  }

  /**
   * Poses, before the frame's first pass, every shape posed last frame that is posed
   * again in this one and moved, one posing program after another: posed one by one at
   * their draws, each would switch programs twice, and posing inside a pass makes a
   * Vulkan-backed WebGL end the pass there (its draws must wait for the posed buffer).
   */
  beginFrame(): void {
    const frame = this.clock.frame;
    if (this.sweptFrame === frame) return;
    this.sweptFrame = frame;
    this.poseMoved(frame);
  }

  /** `beginFrame`'s posing; a frame's first posed draw runs it where no `beginFrame` came. */
  private poseMoved(frame: number): void {
    const moved: { shape: Shape; entry: PosedEntry; key: string }[] = [];
    for (const byShape of this.entries.values())
      for (const [shape, entry] of byShape) {
        const use = this.usage.get(shape);
        if (!use || entry.lastUsed !== frame - 1 || !entry.output.alive) continue;
        const lastDraws = use.frame === frame ? use.lastDraws : use.frame === frame - 1 ? use.draws : 0;
        // Versions of two meshes say nothing of each other: a shape given another mesh is not current.
        const current =
          entry.mesh === shape.geometry &&
          entry.source.version === shape.geometry.version &&
          entry.source.positions.alive &&
          (entry.outline === undefined || entry.outline.welded.normals!.alive);
        // A copy whose outline normals its first draw drops is made anew there: posing it here would be wasted.
        const dropsOutline = entry.outline !== undefined && use.outlineFrame < frame - OUTLINE_KEPT_FRAMES;
        if (lastDraws > 1 && current && !dropsOutline && !posedAsItStands(shape, entry))
          moved.push({ shape, entry, key: posedVertexProgramKey(deformFeaturesOf(shape)!, entry.streams) });
      }
    moved.sort((a, b) => (a.key < b.key ? -1 : a.key > b.key ? 1 : 0));
    for (const { shape, entry } of moved) this.pose(shape, entry);
  }

  /**
   * Records that `shape`'s edge quads were drawn this frame from its pose computed on the
   * CPU: a quad needs both faces of its edge, which no posed vertex stream gives, so
   * `explain()` says they took that path.
   */
  noteEdgeQuads(shape: Shape): void {
    if (this.edgeQuads.frame !== this.clock.frame) this.edgeQuads = { frame: this.clock.frame, shapes: new Set() };
    this.edgeQuads.shapes.add(shape);
  }

  /** The current frame's counts for `note()`. */
  private counts(): typeof this.frameCounts {
    if (this.frameCounts.frame !== this.clock.frame)
      this.frameCounts = {
        frame: this.clock.frame,
        posed: 0,
        perDraw: 0,
        posings: 0,
        vertices: 0,
        outlined: new Set<Shape>(),
      };
    return this.frameCounts;
  }

  private count(posed: boolean): void {
    if (posed) this.counts().posed++;
    else this.counts().perDraw++;
  }

  /**
   * The shape's posed copy of `meshes`' buffers, made anew where the mesh's buffers
   * changed, where an outline (`outlines`) asks for outline normals the copy lacks, and
   * where the copy carries outline normals that no outline drew in the last `OUTLINE_KEPT_FRAMES` frames or this one.
   */
  private posed(shape: Shape, meshes: MeshBufferCache, outlines: OutlineGeometryCache | undefined): PosedEntry {
    let byShape = this.entries.get(meshes);
    if (!byShape) {
      byShape = new Map();
      this.entries.set(meshes, byShape);
    }
    const source = meshes.get(shape.geometry);
    const use = this.usage.get(shape)!;
    let entry = byShape.get(shape);
    // Outlined last frame: posed with its outline normals from the frame's first draw, so posed once.
    const outlineCache =
      outlines ??
      (use.outlineFrame >= this.clock.frame - OUTLINE_KEPT_FRAMES && this.outlineCache?.meshes === meshes
        ? this.outlineCache.outlines
        : undefined);
    const welded = outlineCache?.get(shape.geometry);
    if (entry && (entry.source !== source || !entry.output.alive || entry.outline?.welded !== welded)) {
      release(entry);
      entry = undefined;
    }
    if (!entry) {
      entry = this.create(shape, source, welded);
      byShape.set(shape, entry);
    }
    entry.lastUsed = this.clock.frame;
    if (!posedAsItStands(shape, entry)) this.pose(shape, entry);
    return entry;
  }

  private create(shape: Shape, source: MeshBuffers, welded: MeshBuffers | undefined): PosedEntry {
    const streams = {
      normals: source.normals !== undefined,
      tangents: source.tangents !== undefined,
      outlineNormals: welded !== undefined,
    };
    const stride = posedStride(streams);
    const output = new GpuBuffer(
      this.device,
      'vertex',
      new Float32Array((stride / 4) * shape.geometry.vertexCount),
      `${source.label} posed`,
    );
    const buffers: MeshBuffers = {
      ...source,
      positions: output,
      normals: streams.normals ? output : undefined,
      tangents: streams.tangents ? output : undefined,
      posedStride: stride,
      skin: undefined,
      vaos: new Map(),
      label: `${source.label} posed`,
    };
    return {
      mesh: shape.geometry,
      source,
      outline: welded && {
        welded,
        source: { ...source, outlineNormals: welded.normals, vaos: new Map() },
        buffers: {
          ...buffers,
          normals: output,
          tangents: undefined,
          posedNormalOffset: posedOutlineNormalOffset(streams),
          vaos: new Map(),
          label: `${source.label} posed outline`,
        },
      },
      buffers,
      output,
      streams,
      skeleton: undefined,
      skeletonVersion: -2,
      weights: undefined,
      lastUsed: 0,
    };
  }

  /** Runs the posing program over the shape's vertices into the entry's buffer. */
  private pose(shape: Shape, entry: PosedEntry): void {
    const features = deformFeaturesOf(shape)!;
    const { streams } = entry;
    const program = this.program(features, streams);
    program.use();
    const skin = this.deformations.bind(program, shape, features);
    const read =
      (streams.normals ? VertexStreams.normals : 0) |
      (streams.tangents ? VertexStreams.tangents : 0) |
      (streams.outlineNormals ? VertexStreams.outlineNormals : 0) |
      skin;
    const vertices = shape.geometry.vertexCount;
    const source = entry.outline?.source ?? entry.source;
    captureVertices(this.device.gl, meshVertexArray(this.device, source, read), vertices, entry.output);
    entry.skeleton = shape.skeleton;
    entry.skeletonVersion = shape.skeleton?.version ?? -1;
    entry.weights = shape.currentMorphWeights;
    const counts = this.counts();
    counts.posings++;
    counts.vertices += vertices;
    if (streams.outlineNormals) counts.outlined.add(shape);
  }

  private program(features: DeformFeatures, streams: PosedStreams): GpuProgram {
    const key = posedVertexProgramKey(features, streams);
    let program = this.programs.get(key);
    if (!program?.alive) {
      const composed = composePosedVertexProgram(features, streams);
      program = new GpuProgram(this.device, composed.vertex, composed.fragment, key, true, [POSED_VARYING]);
      this.programs.set(key, program);
    }
    return program;
  }

  /**
   * The current frame's line for `explain()`: how many deforming shapes were posed once
   * for all their draws and how many deformed in each draw's program; none without such shapes.
   */
  note(): string | undefined {
    const c = this.frameCounts;
    if (c.frame !== this.clock.frame || c.posed + c.perDraw === 0) return undefined;
    const shapes = (k: number) => `${k} deforming shape instance${k === 1 ? '' : 's'}`;
    const parts: string[] = [];
    if (c.posed > 0) {
      const posings =
        c.posings === 0
          ? 'no posing draw: the pose did not change'
          : `${c.posings} posing draw${c.posings === 1 ? '' : 's'}, ${c.vertices} vertices`;
      const outlined = c.outlined.size > 0 ? `, outline normals posed too for the ${c.outlined.size} outlined` : '';
      parts.push(
        `${shapes(c.posed)} posed once this frame by transform feedback (${posings}${outlined}) into posed vertex buffers that every pass draws with its plain program (lit, shadow-map, outline, highlight-mark and edge-enhancement draws), as they were drawn more than once last frame`,
      );
    }
    if (c.perDraw > 0)
      parts.push(
        `${shapes(c.perDraw)} deformed in each draw's program (drawn once last frame, first drawn this frame, or of fewer than ${POSE_ONCE_VERTICES} vertices)`,
      );
    const quads = this.edgeQuads.frame === this.clock.frame ? this.edgeQuads.shapes.size : 0;
    if (quads > 0)
      parts.push(
        `the edge quads (Halo, TextureEdges) of ${shapes(quads)} drawn from the pose computed on the CPU, as each quad needs both faces of its edge, which a posed vertex buffer does not give`,
      );
    return `note: ${parts.join('; ')}`;
  }

  /** Frees the posed buffers of shapes no frame drew posed since `frame`, and forgets shapes not drawn since. */
  evictUnusedSince(frame: number): void {
    for (const byShape of this.entries.values())
      for (const [shape, entry] of byShape)
        if (entry.lastUsed < frame) {
          release(entry);
          byShape.delete(shape);
        }
    for (const [shape, use] of this.usage) if (use.frame < frame) this.usage.delete(shape);
  }

  /** Frees every posed buffer and posing program. */
  dispose(): void {
    for (const byShape of this.entries.values()) for (const entry of byShape.values()) release(entry);
    this.entries.clear();
    this.usage.clear();
    this.edgeQuads = { frame: -1, shapes: new Set() };
    for (const program of this.programs.values()) program.dispose();
    this.programs.clear();
  }
}

/** Whether `entry` holds `shape`'s current pose: the same skeleton at the same version, the same morph weights. */
function posedAsItStands(shape: Shape, entry: PosedEntry): boolean {
  const skeleton = shape.skeleton;
  return (
    entry.skeleton === skeleton &&
    entry.skeletonVersion === (skeleton?.version ?? -1) &&
    entry.weights === shape.currentMorphWeights
  );
}

function release(entry: PosedEntry): void {
  for (const vao of entry.buffers.vaos.values()) vao.dispose();
  for (const vao of entry.outline?.source.vaos.values() ?? []) vao.dispose();
  for (const vao of entry.outline?.buffers.vaos.values() ?? []) vao.dispose();
  entry.output.dispose();
}
