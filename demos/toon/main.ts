/**
 * Toon shading demo: a ToonShading attribute makes the ToonShader (a local
 * technique) responsible for the shapes after it; the others keep the standard shading.
 */
import { installPageChrome } from '../shared/page-chrome.js';
import { Group, Scene, ToonShading, Transform } from '../../src/index.js';
import { onSlider, runEffectDemo } from '../shared/effect-demo.js';
import { meshes, stage, standing } from '../shared/showcase-scene.js';

installPageChrome();

const toon = new ToonShading({ bands: 3 });
const spin = new Transform();
const scene = new Scene(
  [
    ...stage(),
    new Group([
      toon,
      standing(meshes.sphere, -1.4, 0.6, 0.75, { diffuse: [0.9, 0.45, 0.2], specular: [0.6, 0.6, 0.6], shininess: 40 }),
      standing(meshes.torus, 0.6, -0.8, 0.9, { diffuse: [0.3, 0.6, 0.95], specular: [0.5, 0.5, 0.5] }, spin),
    ]),
    standing(meshes.cylinder, 2.2, 0.9, 0.8, { diffuse: [0.2, 0.65, 0.3] }),
  ],
  { name: 'toon', background: [0.07, 0.08, 0.1, 1] },
);

onSlider('bands', (bands) => {
  toon.bands = bands;
});
runEffectDemo({
  scene,
  animate: (t) => {
    spin.matrix = Transform.rotate(t * 0.7, [0.3, 1, 0.2]).matrix;
  },
});
