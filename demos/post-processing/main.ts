/**
 * Post-processing demo: grey-scale and sepia filters are scene-configuration
 * attributes in `scene.effects`, applied in list order by the
 * MultiSceneRenderer; their matrices work in linear light.
 */
import { installPageChrome } from '../shared/page-chrome.js';
import { GreyscaleFilter, Scene, SepiaFilter, Transform } from '../../src/index.js';
import type { GlobalEffect } from '../../src/extend.js';
import { onSlider, onToggle, runEffectDemo } from '../shared/effect-demo.js';
import { meshes, stage, standing } from '../shared/showcase-scene.js';

installPageChrome();

const greyscale = new GreyscaleFilter();
const sepia = new SepiaFilter();
const spin = new Transform();
const scene = new Scene(
  [
    ...stage(),
    standing(meshes.box, -2, -0.6, 0.6, { diffuse: [0.85, 0.2, 0.18] }),
    standing(meshes.sphere, -0.3, 1.2, 0.75, { diffuse: [0.3, 0.5, 0.95], specular: [0.5, 0.5, 0.5], shininess: 80 }),
    standing(meshes.torus, 1, -1.2, 0.9, { diffuse: [0.95, 0.75, 0.15] }, spin),
    standing(meshes.cylinder, 2.4, 0.6, 0.8, { diffuse: [0.2, 0.65, 0.3] }),
  ],
  { name: 'post-processing', background: [0.3, 0.45, 0.6, 1] },
);

const chosen = { greyscale: false, sepia: true };
const update = () => {
  const effects: GlobalEffect[] = [];
  if (chosen.greyscale) effects.push(greyscale);
  if (chosen.sepia) effects.push(sepia);
  scene.effects = effects;
};
onToggle('greyscale', (on) => {
  chosen.greyscale = on;
  update();
});
onToggle('sepia', (on) => {
  chosen.sepia = on;
  update();
});
onSlider('amount', (amount) => {
  greyscale.amount = amount;
  sepia.amount = amount;
});
runEffectDemo({
  scene,
  animate: (t) => {
    spin.matrix = Transform.rotate(t * 0.7, [0.3, 1, 0.2]).matrix;
  },
});
