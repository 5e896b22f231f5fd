/**
 * The CSG benchmark's scenes, settings and frame, shared by the Node side
 * (bench/csg-bench.ts) and the Chromium page (bench/csg-page.ts), so both backends
 * time the same code on the same triangles.
 */
import type { CSGOptions, CSGReport, Primitive } from '../src/csg/index.js';
import { renderCSG, shadeCSGPrimitives, shadeNearCaps } from '../src/csg/index.js';
import type { GLDevice } from '../src/gl/device.js';
import { GpuProgram } from '../src/gl/program.js';
import {
  csgSettings,
  opencsgCases,
  settingApplies,
  stackedHolesScene,
  views,
  type Camera,
  type CSGSetting,
  type OpenCSGCaseName,
  type ScenePrimitive,
} from '../test/csg-fixtures.js';
import { depthEncodingShaders, withVisibility } from '../test/csg-harness.js';

/**
 * How a timed frame shades the products: 'equal', OpenCSG's way — renderCSG writes depth,
 * then a pass with depth test EQUAL (shadeCSGPrimitives); 'in-transfer' — renderCSG's
 * `shade` option colours each product during its visibility transfer, with no pass after.
 */
export type CsgShading = 'equal' | 'in-transfer';

/** The shadings a bench times, in table order. */
export const csgShadings: readonly CsgShading[] = ['equal', 'in-transfer'];

/** A setting's label in the tables: the setting's own, marked where it shades in the transfer. */
export function shadedLabel(label: string, shading: CsgShading): string {
  return shading === 'equal' ? label : `${label} in transfer`;
}

/** One setting of renderCSG, as the tables name it (test/csg-fixtures.ts's matrix). */
export type CsgSetting = CSGSetting;
export { csgSettings };

/** A benchmark scene: partial products, camera, and the settings left out with the reason. */
export interface CsgScene {
  readonly name: string;
  readonly products: ScenePrimitive[][];
  readonly camera: Camera;
  readonly skip?: (s: CsgSetting) => string | null;
}

const scene = (name: string, key: OpenCSGCaseName, skip?: (s: CsgSetting) => string | null): CsgScene => ({
  name,
  products: opencsgCases[key].products(),
  camera: opencsgCases[key].camera(),
  skip: (s) =>
    settingApplies(opencsgCases[key], s)
      ? (skip?.(s) ?? null)
      : 'needs convex primitives (SCS, per-primitive Goldfeather)',
});

/** Every benchmark scene, in table row order. */
export const csgScenes: readonly CsgScene[] = [
  scene('basic', 'basic'),
  scene('widget', 'widget'),
  scene('grid2d (slab − 25 spheres)', 'grid2d'),
  scene('grid3d (cube − 27 spheres)', 'grid3d'),
  scene('pipe (3 products)', 'pipe'),
  scene('concave (torus ∩ slab − sphere)', 'concave'),
  scene('near cut (widget; clamp emulated on node, native in Chromium)', 'near cut'),
  // Layered Goldfeather without k plans for the footprints' bound of 41 layers: 44 075 draws, ~1.4 s per frame already at 128² (tested there).
  scene('cuberack (cube − 343 spheres)', 'cuberack', (s) =>
    s.label === 'GF layered'
      ? "41 layers (the footprints' bound) × 344 primitives ≈ 44 000 draws per frame; correct in the 128² tests"
      : null,
  ),
];

/** The scenes and settings whose footprint-optimisation gain is measured (both backends). */
export const csgGainCases: { name: string; products: ScenePrimitive[][]; camera: Camera; settings: string[] }[] = [
  {
    name: 'grid2d',
    products: csgScenes[2]!.products,
    camera: csgScenes[2]!.camera,
    settings: ['GF', 'SCS', 'SCS+stencil'],
  },
  {
    name: 'grid3d',
    products: csgScenes[3]!.products,
    camera: csgScenes[3]!.camera,
    settings: ['GF', 'SCS', 'SCS+stencil'],
  },
  {
    name: 'cuberack',
    products: csgScenes[7]!.products,
    camera: csgScenes[7]!.camera,
    settings: ['GF', 'SCS+stencil', 'SCS+OQ'],
  },
  {
    name: 'slab − 128 disjoint spheres',
    products: [stackedHolesScene(128, 1)],
    camera: views.front(),
    settings: ['GF', 'SCS', 'SCS+stencil'],
  },
  {
    name: 'slab − 32 spheres in 4-deep chains',
    products: [stackedHolesScene(32, 4)],
    camera: views.front(),
    settings: ['GF', 'SCS', 'SCS+stencil'],
  },
];

/** What one frame function reports after its frames: the first product's report figures, summed draws and passes. */
export interface CsgFrameFigures {
  k?: number;
  layers?: number;
  batches?: number;
  passes: number;
  draws: number;
  algorithm: string;
  variant?: string;
  depthComplexity: string;
  /** The strategy asked for when none ran (per-primitive Goldfeather). */
  unusedDepthComplexity?: string;
  estimates?: CSGReport['estimates'];
  reason: string;
}

/**
 * Prepares `device` for timing: returns a function that binds a set of partial
 * products and a setting to a timed frame and the figures of its last run.
 */
export function csgFrame(device: GLDevice) {
  const shading = new GpuProgram(
    device,
    depthEncodingShaders.vertex,
    depthEncodingShaders.fragment,
    'bench depth encoding',
  );
  const inTransfer = new GpuProgram(
    device,
    depthEncodingShaders.vertex,
    withVisibility(depthEncodingShaders.fragment),
    'bench depth encoding in the transfer',
  );
  const { gl } = device;
  const pixel = new Uint8Array(4);
  const shadeOptions: CSGOptions = {
    shade: (g, p, visibility) => {
      inTransfer.use();
      visibility.use(inTransfer);
      inTransfer.set({ uTransform: p.transform });
      p.draw(g);
    },
  };
  return (products: readonly (readonly Primitive[])[], options: CSGOptions, how: CsgShading = 'equal') => {
    let reports: CSGReport[] = [];
    const frame = () => {
      gl.clearColor(0, 0, 0, 0);
      device.state.push({ depth: { write: true }, colorMask: [true, true, true, true] });
      gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
      device.state.pop();
      if (how === 'in-transfer') {
        reports = products.map((p) => renderCSG(device, p, { ...options, ...shadeOptions }));
      } else {
        reports = products.map((p) => renderCSG(device, p, options));
        shading.use();
        // Each primitive inside the box its transfers drew, or not at all where none did.
        shadeCSGPrimitives(device, products.flat(), (g, p) => {
          shading.set({ uTransform: p.transform });
          p.draw(g);
        });
      }
      // The caps at the near plane, which no EQUAL pass reaches; (0, 0, 0, 1) is the depth encoding of depth 0.
      if (reports.some((r) => r.depthClamp !== 'off')) shadeNearCaps(device, [0, 0, 0, 1]);
      gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel);
    };
    const figures = (): CsgFrameFigures => {
      const r = reports[0]!;
      return {
        ...(r.measuredDepthComplexity !== undefined ? { k: r.measuredDepthComplexity } : {}),
        ...(r.layers !== undefined ? { layers: r.layers } : {}),
        ...(r.batches !== undefined ? { batches: r.batches } : {}),
        passes: reports.reduce((a, x) => a + x.passes, 0),
        draws: reports.reduce((a, x) => a + x.draws, 0),
        algorithm: r.algorithm,
        ...(r.variant ? { variant: r.variant } : {}),
        depthComplexity: r.depthComplexity,
        ...(r.unusedDepthComplexity ? { unusedDepthComplexity: r.unusedDepthComplexity } : {}),
        ...(r.estimates ? { estimates: r.estimates } : {}),
        reason: r.reason,
      };
    };
    return { frame, figures };
  };
}
