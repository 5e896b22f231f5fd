/**
 * effectgraph/picking: which shape instance a world ray or a pixel meets first, where,
 * and on which triangle, line segment or point. An entry of its own because it builds on three.js and
 * three-mesh-bvh, optional peer dependencies an application that does not pick need
 * not install: `npm install three three-mesh-bvh` to use it.
 *
 * @example
 * ```ts
 * import { Picker } from 'effectgraph/picking';
 *
 * const picker = new Picker();
 * canvas.addEventListener('click', (event) => {
 *   const hit = picker.pick(scene, {
 *     screen: [event.offsetX, event.offsetY],
 *     camera,
 *     width: canvas.clientWidth,
 *     height: canvas.clientHeight,
 *   });
 *   if (hit) console.log(hit.shape.name, hit.point);
 * });
 * ```
 *
 * @module
 */
export {
  type PickOptions,
  type PickQuery,
  PickQueryError,
  type PickResult,
  Picker,
  type RayPickQuery,
  type ScreenPickQuery,
} from './techniques/picking/picking.js';
