/**
 * effectgraph/builder: the scene in function style, reading like the scene file —
 * `scene(directionalLight({ direction: [0, -1, -1] }), translate(0, 1, 0), shape(box()))`.
 * Thin functions over the main entry's constructors.
 */
export {
  ambientLight,
  directionalLight,
  group,
  material,
  named,
  orthographicCamera,
  perspectiveCamera,
  pointLight,
  rotate,
  scale,
  scene,
  shape,
  spotLight,
  switchNode,
  texture,
  transform,
  translate,
} from './scene/builder.js';
