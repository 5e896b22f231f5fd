/**
 * Silhouette demo: a Silhouette attribute before a shape outlines it. The
 * outline is unlit and drawn over everything, so a selected shape stays visible
 * behind others; toggling the selection adds or removes the technique's two passes.
 */
import { installPageChrome } from '../shared/page-chrome.js';
import { Group, Scene, Silhouette, Transform } from '../../src/index.js';
import { onSlider, onToggle, runEffectDemo } from '../shared/effect-demo.js';
import { meshes, stage, standing } from '../shared/showcase-scene.js';

installPageChrome();

const selected = new Silhouette({ name: 'selected', color: [1, 0.55, 0.05], width: 3 });
const spin = new Transform();
const boxGroup = new Group([standing(meshes.box, -1.6, -0.2, 0.6, { diffuse: [0.85, 0.2, 0.18] })]);
const torusGroup = new Group([standing(meshes.torus, 1.2, -1.2, 0.9, { diffuse: [0.95, 0.75, 0.15] }, spin)]);
const scene = new Scene(
  [
    ...stage(),
    boxGroup,
    standing(meshes.sphere, 0.2, 1.4, 0.75, { diffuse: [0.85, 0.85, 0.88], specular: [0.5, 0.5, 0.5], shininess: 80 }),
    torusGroup,
    standing(meshes.cylinder, 0, -2.6, 0.8, { diffuse: [0.2, 0.65, 0.3] }),
  ],
  { name: 'silhouette', background: [0.07, 0.08, 0.1, 1] },
);

// Selecting puts the attribute first in the shape's group: it reaches what follows it there, nothing else.
const select = (group: Group) => (on: boolean) => {
  if (group.children.includes(selected)) group.remove(selected);
  if (on) group.insert(0, selected);
};
onToggle('select-box', select(boxGroup));
onToggle('select-torus', select(torusGroup));
onSlider('width', (width) => {
  selected.width = width;
});
runEffectDemo({
  scene,
  animate: (t) => {
    spin.matrix = Transform.rotate(t * 0.7, [0.3, 1, 0.2]).matrix;
  },
});
