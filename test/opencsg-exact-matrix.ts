/**
 * The case matrix both backends check on OpenCSG's exact scenes (test/opencsg-scenes/):
 * every scene × outside camera × setting that can render it, at OpenCSG's 512², except
 * the Cuberack (344 primitives, every footprint over every other): its per-primitive
 * Goldfeather, layered Goldfeather and plain SCS need 50 000–275 000 draws a frame
 * (17–120 s on llvmpipe), so it runs the settings whose schedules end early (queries,
 * the readback that ends stencil-less SCS, `auto`) at 128².
 */
import type { CSGOptions } from '../src/csg/index.js';
import { csgSettings, type Camera, type CSGSetting, type ScenePrimitive } from './csg-fixtures.js';
import { loadOpenCSGScenes, sceneExtract } from './opencsg-scene-data.js';

/** One scene × camera with the settings it runs and its viewport side. */
export interface ExactCase {
  readonly scene: string;
  readonly camera: string;
  readonly products: ScenePrimitive[][];
  readonly view: Camera;
  readonly size: number;
  readonly settings: readonly CSGSetting[];
}

/** The test matrix's settings plus `auto` with occlusion queries asked for. */
export const exactSettings: readonly CSGSetting[] = [
  ...csgSettings,
  { label: 'auto+OQ', options: { algorithm: 'auto', depthComplexity: 'occlusion-query' } },
];

const cuberackSettings = new Set(['SCS+stencil', 'SCS+OQ', 'auto', 'auto+stencil', 'auto+OQ']);

const convexOnly = (o: CSGOptions) => o.algorithm === 'scs' || o.goldfeatherVariant === 'per-primitive';

/** Every exact scene × outside camera, in the data's order. */
export function exactCases(): ExactCase[] {
  const { scenes, cameras } = loadOpenCSGScenes(sceneExtract);
  const out: ExactCase[] = [];
  for (const [scene, products] of scenes) {
    const concave = products.flat().some((p) => (p.convexity ?? 1) > 1);
    const settings = exactSettings.filter(
      (s) => !(concave && convexOnly(s.options)) && (scene !== 'Cuberack' || cuberackSettings.has(s.label)),
    );
    for (const camera of ['outside_rot0', 'outside_rot30'])
      out.push({
        scene,
        camera,
        products,
        view: cameras.get(camera)!,
        size: scene === 'Cuberack' ? 128 : 512,
        settings,
      });
  }
  return out;
}
