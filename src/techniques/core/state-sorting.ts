/**
 * State sorting in the main pass (no general algorithm,
 * because abstract attributes decide state per shape): the opaque shapes the
 * StandardShader draws are not drawn as the traversal meets them but at the end of the
 * pass, grouped by what changes programs and uniforms — the set of lights, the
 * texture, the material, the mesh — each with the render state that was in effect
 * where it was met (a mirror's stencil value, say), so the techniques that set state
 * per shape keep their meaning. What needs traversal order stays in it: glass (sorted
 * by its own technique), alternatives, CSG, shapes under a surface-shading attribute
 * (local techniques with a lifecycle), and every pass but the main one. Opaque
 * shapes under a depth test give the same image in any order, except for exactly
 * coplanar faces, where the first drawn wins: there sorting may pick the other one.
 */
import { mat4 } from 'gl-matrix';
import type { RenderState, RenderStateStack } from '../../gl/render-state.js';
import type { DrawItem } from './draw-item.js';
import type { ShadingOptions } from '../shading/options.js';
import type { ActivePass } from './technique.js';

interface Deferred {
  readonly item: DrawItem;
  readonly pass: ActivePass;
  readonly options: ShadingOptions;
  readonly state: RenderState;
  readonly key: readonly number[];
}

/** The main pass's deferred opaque draws of one frame. */
export class OpaqueSorter {
  private readonly deferred: Deferred[] = [];
  private readonly serials = new WeakMap<object, number>();
  private next = 1;

  /**
   * `state` answers the render state now in effect; `shade` draws an item as the pass
   * would have; `shadeInstanced`, when given, draws a run of items that differ only in
   * their placement in one instanced draw.
   */
  constructor(
    private readonly state: RenderStateStack & { readonly current: RenderState },
    private readonly shade: (item: DrawItem, pass: ActivePass, options: ShadingOptions) => void,
    private readonly shadeInstanced?: (items: readonly DrawItem[], pass: ActivePass, options: ShadingOptions) => void,
  ) {}

  /** Whether `item` may be drawn out of traversal order in `pass`. */
  accepts(item: DrawItem, pass: ActivePass, options: ShadingOptions): boolean {
    return (
      pass.name === 'main' &&
      options.opaque &&
      item.shading.length === 0 &&
      item.material.alpha >= 1 &&
      options.csg === undefined &&
      options.peel === undefined
    );
  }

  /** Keeps `item` for the end of the pass, with the state in effect now. */
  add(item: DrawItem, pass: ActivePass, options: ShadingOptions): void {
    // Handedness before traversal order: mirrored placements flip the winding, and instancing groups each kind apart.
    const key = [
      this.serial(item.lights),
      item.material.doubleSided ? 1 : 0,
      item.texture ? this.serial(item.texture) : 0,
      this.serial(item.material),
      this.serial(item.shape.geometry),
      mat4.determinant(item.modelView) < 0 ? 1 : 0,
      this.deferred.length,
    ];
    this.deferred.push({ item, pass, options, state: this.state.current, key });
  }

  /** Forgets what was kept, undrawn (the pass ended by an exception). */
  discard(): void {
    this.deferred.length = 0;
  }

  /** Draws what was kept, sorted; call when the pass has traversed, before its shaders stop. */
  flush(): void {
    if (this.deferred.length === 0) return;
    const list = this.deferred.splice(0);
    list.sort((a, b) => {
      for (let i = 0; i < a.key.length; i++) if (a.key[i] !== b.key[i]) return a.key[i]! - b.key[i]!;
      return 0;
    });
    for (let start = 0; start < list.length; ) {
      const d = list[start]!;
      let end = start + 1;
      if (this.shadeInstanced) while (end < list.length && instancesAlike(d, list[end]!)) end++;
      this.state.push(d.state);
      try {
        if (end - start > 1)
          this.shadeInstanced!(
            list.slice(start, end).map((e) => e.item),
            d.pass,
            d.options,
          );
        else this.shade(d.item, d.pass, d.options);
      } finally {
        this.state.pop();
      }
      start = end;
    }
  }

  private serial(o: object): number {
    let n = this.serials.get(o);
    if (n === undefined) this.serials.set(o, (n = this.next++));
    return n;
  }
}

/**
 * Whether two kept draws can share one instanced draw: the same light set, faces,
 * texture, material, mesh and handedness (the sort key but its last entry, the
 * traversal order), and the same render state and shading options.
 */
function instancesAlike(a: Deferred, b: Deferred): boolean {
  // Deforming shapes of one mesh differ in pose (joint textures, morph weights): drawn one by one.
  if (a.item.shape.deforms) return false;
  for (let i = 0; i < a.key.length - 1; i++) if (a.key[i] !== b.key[i]) return false;
  if (a.state !== b.state || a.pass !== b.pass || a.options.reflection || b.options.reflection) return false;
  if (
    a.options.excludedLights !== b.options.excludedLights ||
    a.options.opaque !== b.options.opaque ||
    a.options.faces !== b.options.faces
  )
    return false;
  const sa = a.options.shadowedLights,
    sb = b.options.shadowedLights;
  if ((sa?.size ?? 0) !== (sb?.size ?? 0)) return false;
  if (sa && sb) for (const [light, lookup] of sa) if (sb.get(light) !== lookup) return false;
  return true;
}
