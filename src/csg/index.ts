/**
 * The image-based CSG library (published as effectgraph/csg, see src/csg-entry.ts), standalone
 * like OpenCSG — it depends on the WebGL2 layer only, not on the scene graph. Three
 * nouns: {@link Primitive}, {@link renderCSG} and its options, {@link shadeCSG}.
 */
export {
  renderCSG,
  chooseAlgorithm,
  type CSGAlgorithm,
  type CSGLayerBehind,
  type CSGOptions,
  type CSGReport,
  type DepthComplexityStrategy,
} from './render-csg.js';
export type { LayerSurfaces } from './layer-surfaces.js';
export { shadeCSG, shadeCSGPrimitives, shadeNearCaps } from './shading-pass.js';
export {
  csgVisibilityGLSL,
  csgVisibilityUnits,
  type CSGShade,
  type CSGVisibility,
  type VisibilityProgram,
} from './visibility.js';
export { validatePrimitives, type BoundingBox, type CSGOperation, type Primitive } from './primitive.js';
export type { CSGTarget } from './csg-context.js';
export type { DepthClampMode } from './csg-frame.js';
export { CSGError } from './errors.js';
