/**
 * The first demo: five closed shapes on a floor, lit by a directional, a point and a
 * spot light of different colours plus a dim ambient fill. Everything is declared in
 * one group: the lights come first, so they light every shape that follows them.
 */
import { installPageChrome } from '../shared/page-chrome.js';
import { OrbitControls, startRenderLoop } from '../../src/browser.js';
import {
  AmbientLight,
  DirectionalLight,
  Group,
  PerspectiveCamera,
  PointLight,
  Scene,
  Shape,
  SpotLight,
  Renderer,
  Transform,
  box,
  cone,
  cylinder,
  plane,
  sphere,
  torus,
  type MaterialOptions,
  type Mesh,
} from '../../src/index.js';
import { createDeviceOrExplain } from '../shared/demo-device.js';
import { FrameMeter } from '../shared/frame-meter.js';

installPageChrome();

const canvas = document.getElementById('view') as HTMLCanvasElement;
const info = document.getElementById('info') as HTMLElement;

/** A shape standing on the floor at (x, z), moved up by `lift` so its base touches y = 0. */
function placed(mesh: Mesh, x: number, z: number, lift: number, material: MaterialOptions, spin?: Transform): Group {
  const children = [Transform.translate(x, lift, z), ...(spin ? [spin] : []), new Shape(mesh, { material })];
  return new Group(children);
}

// Turned every frame so that continuous rendering is visible.
const torusSpin = new Transform();

const scene = new Scene(
  [
    new AmbientLight({ name: 'fill', color: [0.55, 0.6, 0.75], intensity: 0.12 }),
    new DirectionalLight({ name: 'sun', color: [1, 0.93, 0.8], intensity: 0.85, direction: [-0.4, -1, -0.5] }),
    new PointLight({ name: 'blue lamp', color: [0.35, 0.6, 1], intensity: 5, position: [-3, 2.2, 2.2], range: 14 }),
    new SpotLight({
      name: 'orange spot',
      color: [1, 0.55, 0.25],
      intensity: 22,
      position: [3.5, 5, 2.5],
      direction: [-0.45, -1, -0.3],
      angle: 0.5,
      penumbra: 0.35,
      range: 20,
    }),
    new Group([
      Transform.rotate(-Math.PI / 2, [1, 0, 0]),
      new Shape(plane({ width: 14, height: 14, widthSegments: 8, heightSegments: 8 }), {
        name: 'floor',
        material: { diffuse: [0.72, 0.72, 0.7], specular: [0.1, 0.1, 0.1], shininess: 16 },
      }),
    ]),
    placed(box({ size: 1.2 }), -2.6, -0.6, 0.6, { diffuse: [0.85, 0.2, 0.18], shininess: 48 }),
    placed(sphere({ radius: 0.75, widthSegments: 48, heightSegments: 24 }), -0.6, 1.2, 0.75, {
      diffuse: [0.85, 0.85, 0.88],
      specular: [0.6, 0.6, 0.6],
      shininess: 96,
    }),
    placed(
      torus({ radius: 0.6, tube: 0.22, radialSegments: 24, tubularSegments: 64 }),
      0.6,
      -1.4,
      0.9,
      { diffuse: [0.95, 0.75, 0.15], specular: [0.5, 0.45, 0.3], shininess: 64 },
      torusSpin,
    ),
    placed(cylinder({ radius: 0.5, height: 1.6, radialSegments: 40 }), 2.5, -0.2, 0.8, {
      diffuse: [0.2, 0.65, 0.3],
      shininess: 32,
    }),
    placed(cone({ radius: 0.6, height: 1.4, radialSegments: 40 }), 1.4, 1.7, 0.7, {
      diffuse: [0.55, 0.3, 0.85],
      shininess: 32,
    }),
  ],
  { name: 'basic', background: [0.07, 0.08, 0.1, 1] },
);

const camera = new PerspectiveCamera({
  fovY: (45 * Math.PI) / 180,
  near: 0.1,
  far: 100,
  position: [0, 5, 10],
  target: [0, 0.5, 0],
});

const device = createDeviceOrExplain(canvas);
const renderer = new Renderer(device);
const orbit = new OrbitControls(camera, canvas, {
  target: [0, 0.5, 0],
  distance: 9.5,
  azimuth: 0.35,
  elevation: 0.45,
  minDistance: 2,
  maxDistance: 40,
});

const started = performance.now();
const meter = new FrameMeter((fps, ms) => {
  const s = renderer.stats;
  info.textContent = device.lost
    ? 'context lost — waiting for restore'
    : `${fps.toFixed(0)} fps · ${ms.toFixed(1)} ms · ${device.width}×${device.height} · ${s.drawCalls} draws · ${s.triangles} triangles`;
});
startRenderLoop(canvas, device, ({ time }) => {
  orbit.update();
  // While the context is lost the renderer draws nothing; it recreates its GPU objects on restore.
  torusSpin.matrix = Transform.rotate(((performance.now() - started) / 1000) * 0.8, [0.3, 1, 0.2]).matrix;
  renderer.render(scene, camera);
  meter.tick(time);
});

window.effectgraphDemo = {
  device,
  renderer,
  scene,
  camera,
  orbit,
  get frames() {
    return meter.frames;
  },
};
