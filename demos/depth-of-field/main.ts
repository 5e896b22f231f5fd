/**
 * Depth-of-field demo, a focus series: five models recede from
 * the camera — the Stanford bunny (a scanned model, from the `bunny` package) or a
 * procedural skull (demos/shared/skull-model.ts) — and the focus slider moves the sharp
 * plane from the first to the last. `DepthOfField` is a
 * scene-configuration attribute; in accumulation mode the scene is rendered
 * from points on the lens, a few per animation frame, refining while the view is
 * still (progressive) and starting again when anything changes.
 */
import { installPageChrome } from '../shared/page-chrome.js';
import {
  AmbientLight,
  DepthOfField,
  DirectionalLight,
  Group,
  Scene,
  Shape,
  Switch,
  Transform,
  plane,
  type DepthOfFieldMode,
} from '../../src/index.js';
import { bunnyModel } from '../shared/bunny-model.js';
import { onSlider, onToggle, runEffectDemo } from '../shared/effect-demo.js';
import { skullModel } from '../shared/skull-model.js';

installPageChrome();

// A coarser skull (20k triangles instead of 46k): every sub-frame draws five of them.
const skull = skullModel({ around: 128, down: 80 });
const bone = {
  diffuse: [0.86, 0.81, 0.7] as [number, number, number],
  specular: [0.25, 0.24, 0.22] as [number, number, number],
  shininess: 24,
};
const bunny = bunnyModel(1.5);
// Each place shows one of the two models: the bunny first, the skull on the checkbox.
const models = [0, 1, 2, 3, 4].map(
  (i) =>
    new Switch(
      [
        new Group([
          Transform.translate(-2.6 + i * 1.35, 0, 2 - i * 2.4),
          Transform.rotate(0.6 - i * 0.08, [0, 1, 0]),
          new Shape(bunny, { name: `bunny ${i + 1}`, material: bone }),
        ]),
        new Group([
          Transform.translate(-2.6 + i * 1.35, 0.95, 2 - i * 2.4),
          Transform.rotate(0.25 - i * 0.08, [0, 1, 0]),
          new Shape(skull, { name: `skull ${i + 1}`, material: bone }),
        ]),
      ],
      { active: 0 },
    ),
);
const scene = new Scene(
  [
    new AmbientLight({ name: 'fill', color: [0.6, 0.65, 0.8], intensity: 0.22 }),
    new DirectionalLight({ name: 'key', color: [1, 0.95, 0.85], intensity: 1, direction: [-0.4, -0.6, -0.8] }),
    new Group([
      Transform.rotate(-Math.PI / 2, [1, 0, 0]),
      new Shape(plane({ width: 40, height: 40 }), {
        name: 'table',
        material: { diffuse: [0.38, 0.32, 0.27], specular: [0.05, 0.05, 0.05] },
      }),
    ]),
    ...models,
  ],
  { name: 'depth-of-field', background: [0.05, 0.05, 0.07, 1] },
);

const settings = { focus: 7.5, aperture: 0.35, mode: 'accumulation' as DepthOfFieldMode, progressive: true };
let dof: DepthOfField;
/** Mode and progressive refinement are fixed per effect: a change makes a new one. */
const rebuild = () => {
  dof = new DepthOfField({
    name: 'lens',
    aperture: settings.aperture,
    focusDistance: settings.focus,
    mode: settings.mode,
    samples: settings.progressive ? 2 : 12,
    progressive: settings.progressive,
    maxSamples: 96,
  });
  scene.effects = [dof];
};
rebuild();
const show = (id: string, text: string) => {
  (document.getElementById(id) as HTMLElement).textContent = text;
};
onSlider('focus', (v) => {
  settings.focus = v;
  dof.focusDistance = v;
  show('focus-value', v.toFixed(1));
});
onSlider('aperture', (v) => {
  settings.aperture = v;
  dof.aperture = v;
  show('aperture-value', v.toFixed(2));
});
onToggle('progressive', (on) => {
  settings.progressive = on;
  rebuild();
});
onToggle('skulls', (on) => {
  for (const m of models) m.active = on ? 1 : 0;
});
for (const input of Array.from(document.querySelectorAll<HTMLInputElement>('input[name="mode"]'))) {
  input.addEventListener('change', () => {
    if (input.checked) {
      settings.mode = input.value as DepthOfFieldMode;
      rebuild();
    }
  });
}
runEffectDemo({ scene, target: [0, 0.9, -2.5], distance: 10 });
