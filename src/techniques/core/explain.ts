/**
 * `explain()`: the frame's pass plan in words — each pass, its technique, why it
 * runs, what it reads and writes, how many shapes it drew, and which effects were
 * left out and why — so a user can see how a declared scene was evaluated.
 */
import { describeResource } from './pass-declaration.js';
import type { FrameReport } from './technique-processor.js';

/** A line about something the frame did not do, and why. */
export interface OmissionNote {
  /** What was left out (a technique, a shadow, a mirror). */
  readonly what: string;
  /** Why. */
  readonly why: string;
}

/** Renders a frame report (and notes on what was left out) as numbered lines. */
export function explainFrame(
  report: FrameReport,
  omissions: readonly OmissionNote[] = [],
  header: readonly string[] = [],
): string {
  const lines: string[] = [...header];
  report.passes.forEach((p, i) => {
    const reads = (p.reads ?? []).map(describeResource).join(', ') || 'nothing';
    const writes = (p.writes ?? []).map(describeResource).join(', ') || 'nothing';
    const joined = p.joined.length > 0 ? ` with ${p.joined.join(', ')}` : '';
    const shapes = `${p.shapesDrawn} shape${p.shapesDrawn === 1 ? '' : 's'}`;
    const met = p.shapesDrawn + p.shapesFiltered + p.shapesCulled;
    const culled = p.shapesCulled > 0 ? `, culled ${p.shapesCulled} outside ${p.culling ?? 'its view'}` : '';
    const drew = p.traversed
      ? p.shapesCulled > 0
        ? `drew ${p.shapesDrawn} of ${met} shapes${culled}${p.shapesFiltered > 0 ? `, filtered ${p.shapesFiltered}` : ''}`
        : `drew ${shapes}${p.shapesFiltered > 0 ? `, filtered ${p.shapesFiltered}` : ''}${p.culling?.startsWith('none: ') ? `; culls nothing (${p.culling.slice(6)})` : ''}`
      : p.shapesDrawn > 0
        ? `drew ${shapes} from its own list (no traversal)`
        : p.skipped
          ? `skipped: ${p.skipped}`
          : 'no traversal';
    lines.push(`${i + 1}. ${p.name} [${p.type}] by ${p.technique}${joined}${p.reason ? `: ${p.reason}` : ''}`);
    lines.push(`   reads ${reads}; writes ${writes}; ${drew}`);
  });
  if (report.stencil.size > 0) {
    const layout = [...report.stencil.values()].map(
      (s) => `"${s.name}" bits 0x${s.mask.toString(16).padStart(2, '0')}`,
    );
    lines.push(`stencil: ${layout.join(', ')}`);
  }
  for (const o of omissions) lines.push(`left out: ${o.what} (${o.why})`);
  return lines.join('\n');
}

/** What a rendered frame explains besides its passes. */
export interface RenderedFrame {
  /** The passes of the last scene evaluation. */
  readonly report: FrameReport;
  /** The global effects' full-screen passes. */
  readonly globalPasses: readonly { name: string; effect: string; reads: string; writes: string }[];
  /** The depth convention in words. */
  readonly depth: string;
  /** Where the frame was drawn. */
  readonly output: string;
  /** Whether the scene declares global effects. */
  readonly globalEffects: boolean;
  /** The effect modules' lines, in module order. */
  readonly modules: readonly {
    readonly header: readonly string[];
    readonly notes: readonly string[];
    readonly omissions: readonly OmissionNote[];
  }[];
  /** The names of the renderer's effect modules. */
  readonly installed: readonly string[];
}

/** The whole `explain()` text of a rendered frame: depth, output, the modules' lines, the passes, the global passes. */
export function explainRendered(frame: RenderedFrame): string {
  const { modules } = frame;
  const omissions: OmissionNote[] = [];
  if (!frame.globalEffects) omissions.push({ what: 'global effects', why: 'the scene declares none' });
  for (const m of modules) omissions.push(...m.omissions);
  const header = [
    `depth: ${frame.depth}`,
    `frame: ${frame.output}`,
    `effect modules: ${frame.installed.join(', ') || 'none (standard shading and global effects only)'}`,
    ...modules.flatMap((m) => m.header),
    ...modules.flatMap((m) => m.notes),
  ];
  const global = frame.globalPasses.map(
    (g, i) => `G${i + 1}. ${g.name} by ${g.effect}: reads ${g.reads}; writes ${g.writes}`,
  );
  return [explainFrame(frame.report, omissions, header), ...global].join('\n');
}
