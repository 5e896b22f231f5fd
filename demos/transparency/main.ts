/**
 * Transparency demo: three glass shapes (material alpha < 1) among opaque ones. The
 * scene only declares alpha; the TransparencyTechnique leaves them out of the main
 * pass and draws them back to front afterwards, as the explanation below shows.
 */
import { installPageChrome } from '../shared/page-chrome.js';
import { Material, Scene, Transform } from '../../src/index.js';
import { onSlider, runEffectDemo } from '../shared/effect-demo.js';
import { meshes, stage, standing } from '../shared/showcase-scene.js';

installPageChrome();

const glass = [
  new Material({
    name: 'blue glass',
    diffuse: [0.3, 0.5, 0.95],
    specular: [0.6, 0.6, 0.6],
    shininess: 96,
    alpha: 0.45,
  }),
  new Material({
    name: 'green glass',
    diffuse: [0.3, 0.9, 0.4],
    specular: [0.6, 0.6, 0.6],
    shininess: 96,
    alpha: 0.45,
    doubleSided: true,
  }),
  new Material({ name: 'amber glass', diffuse: [1, 0.7, 0.2], specular: [0.6, 0.6, 0.6], shininess: 96, alpha: 0.45 }),
];
const spin = new Transform();
const scene = new Scene(
  [
    ...stage(),
    standing(meshes.box, -2.2, -1, 0.6, { diffuse: [0.85, 0.2, 0.18] }),
    standing(meshes.cylinder, 2.3, -1.2, 0.8, { diffuse: [0.9, 0.9, 0.9] }),
    standing(meshes.sphere, -0.8, 0.9, 0.75, glass[0]!),
    standing(meshes.torus, 0.9, 0.2, 0.9, glass[1]!, spin),
    standing(meshes.box, 1.6, 1.8, 0.6, glass[2]!),
  ],
  { name: 'transparency', background: [0.07, 0.08, 0.1, 1] },
);

onSlider('alpha', (alpha) => {
  for (const m of glass) m.alpha = alpha;
});
runEffectDemo({
  scene,
  animate: (t) => {
    spin.matrix = Transform.rotate(t * 0.7, [0.3, 1, 0.2]).matrix;
  },
});
