import { CSGError } from './errors.js';
import type { Primitive } from './primitive.js';

export { csgVisibilityGLSL } from '../shaders/chunks/csg-visibility.js';

/**
 * The texture units the visibility test samples from while `shade` runs (the ID
 * texture and the layer depth), for a bare WebGLProgram: the last two every WebGL2
 * context has, so a caller's own textures keep the low units. A program object with
 * `setTexture` (an effectgraph GpuProgram) binds them to the units it gave its
 * samplers instead.
 */
export const csgVisibilityUnits: readonly [number, number] = [14, 15];

/**
 * What `shade` gets to make its program test visibility: {@link use} sets the
 * `csg*` uniforms of {@link csgVisibilityGLSL} in the program bound now and binds
 * the textures they sample.
 */
export interface CSGVisibility {
  /**
   * Sets the visibility test of the primitive being shaded in `program`, which must
   * be the program in use (after `gl.useProgram`) and call `csgHidden()`; the active
   * texture unit is left as it was. Throws a {@link CSGError} naming the missing
   * uniform when it does not.
   */
  use(program: WebGLProgram | VisibilityProgram): void;
}

/**
 * A program object that wraps a WebGLProgram (an effectgraph GpuProgram): with
 * `setTexture`, the visibility test's textures go to the units it gave the `csgIds` and
 * `csgLayerDepth` samplers, not to {@link csgVisibilityUnits}.
 */
export interface VisibilityProgram {
  /** The linked program the wrapper binds. */
  readonly handle: WebGLProgram;
  /** Binds `texture` to the unit the program gave its sampler `name`. */
  setTexture?(name: string, texture: WebGLTexture): void;
}

/**
 * Draws one primitive of the product during renderCSG's visibility transfer, with the
 * caller's own program: bind it, call `visibility.use(program)`, set the uniforms
 * (the transform), draw the primitive as its `draw` does. The depth test (less, with
 * writes), face culling (front faces of intersected, back faces of subtracted
 * primitives: light those with the normal flipped), the scissor box, blending and the
 * stencil test (off) are set by renderCSG; the colour mask is the caller's. Change no
 * render state in it, only programs, uniforms, textures and vertex arrays.
 */
export type CSGShade<P extends Primitive = Primitive> = (
  gl: WebGL2RenderingContext,
  primitive: P,
  visibility: CSGVisibility,
) => void;

/** What one transfer draw's visibility test compares against. */
export interface VisibilityInputs {
  readonly ids: WebGLTexture;
  readonly layerDepth: WebGLTexture;
  readonly origin: readonly [number, number];
  readonly mask: readonly number[];
  readonly match: readonly number[];
  readonly testLayer: boolean;
  readonly depthRange: readonly [number, number];
  readonly depthTolerance: number;
}

interface Locations {
  readonly ids: WebGLUniformLocation;
  readonly layerDepth: WebGLUniformLocation | null;
  readonly origin: WebGLUniformLocation | null;
  readonly mask: WebGLUniformLocation | null;
  readonly match: WebGLUniformLocation | null;
  readonly testLayer: WebGLUniformLocation | null;
  readonly depthRange: WebGLUniformLocation | null;
  readonly depthTolerance: WebGLUniformLocation | null;
}

/** Uniform locations by program, looked up once per renderCSG call (a program relinked between calls has new ones). */
export type VisibilityLocations = Map<WebGLProgram, Locations>;

function locationsOf(gl: WebGL2RenderingContext, program: WebGLProgram, cache: VisibilityLocations): Locations {
  let found = cache.get(program);
  if (found) return found;
  const at = (name: string) => gl.getUniformLocation(program, name);
  const ids = at('csgIds');
  const match = at('csgMatch');
  if (!ids || !match) {
    throw new CSGError(
      `renderCSG shade: the program given to visibility.use() has no active uniform ${ids ? 'csgMatch' : 'csgIds'}; ` +
        'include csgVisibilityGLSL in its fragment shader and begin main() with "if (csgHidden()) discard;"',
    );
  }
  found = {
    ids,
    layerDepth: at('csgLayerDepth'),
    origin: at('csgOrigin'),
    mask: at('csgMask'),
    match,
    testLayer: at('csgTestLayer'),
    depthRange: at('csgDepthRange'),
    depthTolerance: at('csgDepthTolerance'),
  };
  cache.set(program, found);
  return found;
}

/** The {@link CSGVisibility} of one transfer draw. */
export function visibilityOf(
  gl: WebGL2RenderingContext,
  inputs: VisibilityInputs,
  locations: VisibilityLocations,
): CSGVisibility {
  return {
    use(program) {
      const wrapped = 'handle' in program ? program : undefined;
      const at = locationsOf(gl, wrapped ? wrapped.handle : (program as WebGLProgram), locations);
      const active = gl.getParameter(gl.ACTIVE_TEXTURE) as number;
      if (wrapped?.setTexture) {
        wrapped.setTexture('csgIds', inputs.ids);
        wrapped.setTexture('csgLayerDepth', inputs.layerDepth);
      } else {
        const [idsUnit, layerUnit] = csgVisibilityUnits;
        gl.activeTexture(gl.TEXTURE0 + idsUnit);
        gl.bindTexture(gl.TEXTURE_2D, inputs.ids);
        gl.uniform1i(at.ids, idsUnit);
        gl.activeTexture(gl.TEXTURE0 + layerUnit);
        gl.bindTexture(gl.TEXTURE_2D, inputs.layerDepth);
        gl.uniform1i(at.layerDepth, layerUnit);
      }
      gl.activeTexture(active);
      gl.uniform2f(at.origin, inputs.origin[0], inputs.origin[1]);
      gl.uniform4f(at.mask, inputs.mask[0]!, inputs.mask[1]!, inputs.mask[2]!, inputs.mask[3]!);
      gl.uniform4f(at.match, inputs.match[0]!, inputs.match[1]!, inputs.match[2]!, inputs.match[3]!);
      gl.uniform1i(at.testLayer, inputs.testLayer ? 1 : 0);
      gl.uniform2f(at.depthRange, inputs.depthRange[0], inputs.depthRange[1]);
      gl.uniform1f(at.depthTolerance, inputs.depthTolerance);
    },
  };
}
