/**
 * Shadows demo: `ShadowCasting(light)` and `Shadowed(light)`
 * declare which shapes cast and receive each light's shadow, `light.shadow` says how
 * it is computed. The controls change only those declarations; the renderer's
 * explain() below shows which technique ran for each light, and why.
 */
import { installPageChrome } from '../shared/page-chrome.js';
import { OrbitControls, startRenderLoop } from '../../src/browser.js';
import {
  AmbientLight,
  DirectionalLight,
  Group,
  PerspectiveCamera,
  Renderer,
  Scene,
  ShadowCasting,
  Shadowed,
  Shape,
  SpotLight,
  Transform,
  box,
  cylinder,
  plane,
  sphere,
  torus,
  type ShadowSettings,
  type ShadowTechniqueName,
  type Vector3,
} from '../../src/index.js';
import type { PlacedLight, SceneNode } from '../../src/extend.js';
import { createDeviceOrExplain } from '../shared/demo-device.js';
import { ExplainedFrame } from '../shared/explained-frame.js';
import { standing } from '../shared/showcase-scene.js';

installPageChrome();

const canvas = document.getElementById('view') as HTMLCanvasElement;
const info = document.getElementById('info') as HTMLElement;
const explain = document.getElementById('explain') as HTMLElement;
const controls = document.getElementById('controls') as HTMLFormElement;

const sun = new DirectionalLight({ name: 'sun', color: [1, 0.92, 0.78], intensity: 0.85, direction: [-0.7, -1, 0.35] });
const spot = new SpotLight({
  name: 'spot',
  color: [0.45, 0.65, 1],
  intensity: 18,
  position: [-3.5, 5, 3],
  direction: [3.7, -5, -3.5],
  angle: 0.6,
  penumbra: 0.3,
  range: 20,
});

/** Each light with its two roles: the roles are the same objects while switched off, so toggling is only insert/remove. */
const lights = [sun, spot].map((light) => ({
  light,
  casts: new ShadowCasting({ light }),
  receives: new Shadowed({ light }),
}));

// The rook is the test's landmark: the sun's shadow of its top face lies on open floor.
const rook = { top: [-1.8, 1.2, -1.0] as Vector3, halfWidth: 0.45 };
const torusSpin = new Transform();
const orbiter = new Transform();
const pieces = new Group([
  standing(box({ width: 0.9, height: 1.2, depth: 0.9 }), rook.top[0], rook.top[2], 0.6, {
    diffuse: [0.8, 0.22, 0.18],
    shininess: 40,
  }),
  standing(cylinder({ radius: 0.16, height: 2.6, radialSegments: 32 }), 0.6, -0.6, 1.3, {
    diffuse: [0.9, 0.88, 0.8],
    shininess: 48,
  }),
  standing(sphere({ radius: 0.28, widthSegments: 32, heightSegments: 16 }), 0.6, -0.6, 2.8, {
    diffuse: [0.9, 0.88, 0.8],
    specular: [0.5, 0.5, 0.5],
    shininess: 80,
  }),
  standing(sphere({ radius: 0.5, widthSegments: 48, heightSegments: 24 }), -0.4, 1.5, 0.5, {
    diffuse: [0.3, 0.5, 0.9],
    specular: [0.6, 0.6, 0.6],
    shininess: 96,
  }),
  new Group([
    Transform.translate(-2.4, 0.35, 1.4),
    Transform.rotate(Math.PI / 4, [0, 1, 0]),
    new Shape(box({ size: 0.7 }), { name: 'cube', material: { diffuse: [0.55, 0.3, 0.85], shininess: 32 } }),
  ]),
  // An upright ring turning about the vertical: its shadow narrows to a line and widens again.
  new Group([
    Transform.translate(1.9, 0.72, 0.9),
    torusSpin,
    Transform.rotate(Math.PI / 2, [1, 0, 0]),
    new Shape(torus({ radius: 0.5, tube: 0.18, radialSegments: 24, tubularSegments: 64 }), {
      name: 'ring',
      material: { diffuse: [0.95, 0.75, 0.15], specular: [0.5, 0.45, 0.3], shininess: 64 },
    }),
  ]),
  // A ball circling the king: its shadow sweeps the floor and the other pieces.
  new Group([
    orbiter,
    new Shape(sphere({ radius: 0.28, widthSegments: 32, heightSegments: 16 }), {
      name: 'orbiter',
      material: { diffuse: [0.2, 0.7, 0.35], shininess: 32 },
    }),
  ]),
]);
const floor = new Group([
  Transform.rotate(-Math.PI / 2, [1, 0, 0]),
  new Shape(plane({ width: 14, height: 14 }), {
    name: 'floor',
    material: { diffuse: [0.72, 0.72, 0.7], specular: [0.08, 0.08, 0.08] },
  }),
]);
// The floor only receives: as a caster it would only widen the sun's map and shadow nothing.
const scene = new Scene(
  [new AmbientLight({ name: 'fill', color: [0.55, 0.6, 0.75], intensity: 0.15 }), floor, pieces],
  { name: 'shadows', background: [0.07, 0.08, 0.1, 1] },
);

function animate(seconds: number): void {
  torusSpin.matrix = Transform.rotate(seconds * 0.8, [0, 1, 0]).matrix;
  const angle = seconds * 0.6;
  orbiter.matrix = Transform.translate(0.6 + 1.3 * Math.cos(angle), 1.7, -0.6 + 1.3 * Math.sin(angle)).matrix;
}

/** Puts `node` first in `group` when `on` (attributes reach what follows them), takes it out otherwise. */
function present(group: Group, node: SceneNode, on: boolean): void {
  const there = group.children.includes(node);
  if (on && !there) group.insert(0, node);
  if (!on && there) group.remove(node);
}

let animating = true;
function applyControls(): void {
  const form = new FormData(controls);
  const settings: Partial<ShadowSettings> = {
    technique: String(form.get('technique')) as ShadowTechniqueName,
    mapSize: Number(form.get('mapSize')),
    filterTaps: Number(form.get('filterTaps')) as ShadowSettings['filterTaps'],
  };
  for (const { light, casts, receives } of lights) {
    const name = light.name;
    light.shadow = settings;
    present(scene, light, form.has(name));
    present(scene, receives, form.has(`${name}Shadow`));
    present(pieces, casts, form.has(`${name}Shadow`));
  }
  animating = form.has('animate');
}
controls.addEventListener('change', applyControls);
applyControls();

const device = createDeviceOrExplain(canvas);
const renderer = new Renderer(device);
const target: Vector3 = [0, 0.6, 0];
const camera = new PerspectiveCamera({ fovY: (45 * Math.PI) / 180, near: 0.1, far: 100, position: [0, 5, 9], target });
const orbit = new OrbitControls(camera, canvas, {
  target,
  distance: 9.5,
  azimuth: 0.5,
  elevation: 0.5,
  minDistance: 2,
  maxDistance: 40,
});

let seconds = 0;
let last = performance.now();
const explained = new ExplainedFrame(renderer, device, explain, info);
startRenderLoop(canvas, device, ({ time }) => {
  orbit.update();
  const now = performance.now();
  if (animating) seconds += (now - last) / 1000;
  last = now;
  animate(seconds);
  explained.render(scene, camera, time);
});

declare global {
  interface Window {
    /** This page's own objects, for tests: the lights, the landmark caster, the last render error. */
    effectgraphShadowsDemo?: {
      sun: DirectionalLight;
      spot: SpotLight;
      lights: readonly PlacedLight[];
      /** Centre of the rook's top face (world) and its half width: the sun's shadow of it falls on open floor. */
      rook: { top: Vector3; halfWidth: number };
      /** Animation time in seconds; set it (with "animate" off) for a repeatable frame. */
      seconds: number;
      /** `Name: message` of the error the last frame's render() threw, or null. */
      readonly renderError: string | null;
    };
  }
}

window.effectgraphDemo = {
  device,
  renderer,
  scene,
  camera,
  orbit,
  get frames() {
    return explained.meter.frames;
  },
};
window.effectgraphShadowsDemo = {
  sun,
  spot,
  lights: [sun, spot],
  rook,
  get seconds() {
    return seconds;
  },
  set seconds(value: number) {
    seconds = value;
  },
  get renderError() {
    return explained.error;
  },
};
