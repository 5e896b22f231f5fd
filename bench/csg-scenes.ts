/**
 * The CSG benchmark's scenes, settings and frame, shared by the Node side
 * (bench/csg-bench.ts) and the Chromium page (bench/csg-page.ts), so both backends
 * time the same code on the same triangles.
 */
import type { CSGOptions, CSGReport, Primitive } from '../src/csg/index.js';
import { renderCSG, shadeCSG, shadeNearCaps } from '../src/csg/index.js';
import type { GLDevice } from '../src/gl/device.js';
import { GpuProgram } from '../src/gl/program.js';
import {
  basicScene, camera, concaveScene, cubeLatticeScene, depthEncodingShaders, grid2DScene, pipeProducts, widgetScene,
  type Camera, type ScenePrimitive,
} from '../test/csg-fixtures.js';

/** One setting of renderCSG, as the tables name it. */
export interface CsgSetting { readonly label: string; readonly options: CSGOptions }

const setting = (algorithm: 'goldfeather' | 'scs', depthComplexity: 'none' | 'stencil' | 'occlusion-query'): CsgSetting => ({
  label: `${algorithm === 'goldfeather' ? 'GF' : 'SCS'}${depthComplexity === 'none' ? '' : depthComplexity === 'stencil' ? '+stencil' : '+OQ'}`,
  options: { algorithm, depthComplexity },
});

/** Every setting, in table column order. */
export const csgSettings: readonly CsgSetting[] = [
  setting('goldfeather', 'none'), setting('goldfeather', 'stencil'), setting('goldfeather', 'occlusion-query'),
  setting('scs', 'none'), setting('scs', 'stencil'), setting('scs', 'occlusion-query'),
];

/** A benchmark scene: partial products, camera, and the settings left out with the reason. */
export interface CsgScene {
  readonly name: string;
  readonly products: ScenePrimitive[][];
  readonly camera: Camera;
  readonly skip?: (s: CsgSetting) => string | null;
}

const overview = camera([2.2, 1.8, 3.6], 1);
const concave = (s: CsgSetting) => (s.options.algorithm === 'scs' ? 'SCS cannot render concave primitives' : null);

/** Every benchmark scene, in table row order. */
export const csgScenes: readonly CsgScene[] = [
  { name: 'basic', products: [basicScene()], camera: overview },
  { name: 'widget', products: [widgetScene()], camera: overview },
  { name: 'grid2d (slab − 25 spheres)', products: [grid2DScene()], camera: camera([1.2, 1.6, 3.8], 1) },
  { name: 'grid3d (cube − 27 spheres)', products: [cubeLatticeScene(3)], camera: overview },
  { name: 'pipe (3 products)', products: pipeProducts(), camera: overview },
  { name: 'concave (torus ∩ slab − sphere)', products: [concaveScene()], camera: camera([0.5, 2.6, 3.4], 1), skip: concave },
  { name: 'near cut (widget; clamp emulated on node, native in Chromium)', products: [widgetScene()], camera: camera([0.4, 0.3, 3.2], 1, 2.3, 10) },
  {
    name: 'cuberack (cube − 343 spheres)', products: [cubeLatticeScene(7)], camera: overview,
    // Without k, SCS runs 343·342 + 1 subtractions and per-primitive GF 344² parity draws; layered GF tests every layer against all 344.
    skip: (s) => (s.label === 'SCS+stencil' || s.label === 'SCS+OQ' ? null : 'O(n²) draws, or every layer against all 344 primitives'),
  },
];

/** What one frame function reports after its frames. */
export interface CsgFrameFigures { k?: number; layers?: number; passes: number; draws: number }

/**
 * Prepares `device` for timing: returns a function that binds a set of partial
 * products and a setting to a timed frame and the figures of its last run.
 */
export function csgFrame(device: GLDevice) {
  const shading = new GpuProgram(device, depthEncodingShaders.vertex, depthEncodingShaders.fragment, 'bench depth encoding');
  const { gl } = device;
  const pixel = new Uint8Array(4);
  return (products: readonly (readonly Primitive[])[], options: CSGOptions) => {
    let reports: CSGReport[] = [];
    const frame = () => {
      gl.clearColor(0, 0, 0, 0);
      device.state.push({ depth: { write: true }, colorMask: [true, true, true, true] });
      gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
      device.state.pop();
      reports = products.map((p) => renderCSG(device, p, options));
      shadeCSG(device, () => {
        shading.use();
        for (const p of products.flat()) { shading.set({ uTransform: p.transform }); p.draw(gl); }
      });
      // The caps at the near plane, which no EQUAL pass reaches; (0, 0, 0, 1) is the depth encoding of depth 0.
      if (reports.some((r) => r.depthClamp !== 'off')) shadeNearCaps(device, [0, 0, 0, 1]);
      gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel);
    };
    const figures = (): CsgFrameFigures => ({
      ...(reports[0]!.measuredDepthComplexity !== undefined ? { k: reports[0]!.measuredDepthComplexity } : {}),
      ...(reports[0]!.layers !== undefined ? { layers: reports[0]!.layers } : {}),
      passes: reports.reduce((a, x) => a + x.passes, 0), draws: reports.reduce((a, x) => a + x.draws, 0),
    });
    return { frame, figures };
  };
}

