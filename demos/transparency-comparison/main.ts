/**
 * Transparency compared: one scene — a transparent knot and ball
 * that pass through each other above a transparent floor, opaque shapes below and
 * through it — drawn opaque, by depth peeling, by sorted transparency and as
 * alternatives, side by side; and a city-planning view that cross-fades two building
 * designs at one site with two Alternatives of alpha t and 1 − t.
 */
import { installPageChrome } from '../shared/page-chrome.js';
import { OrbitControls, startRenderLoop } from '../../src/browser.js';
import {
  AmbientLight,
  Alternative,
  DirectionalLight,
  Group,
  PerspectiveCamera,
  Renderer,
  Scene,
  Shape,
  Transform,
  box,
  cylinder,
  plane,
  sphere,
  torus,
  type MaterialOptions,
  type TransparencySettings,
} from '../../src/index.js';
import type { GLDevice, SceneNode } from '../../src/extend.js';
import { createDeviceOrExplain } from '../shared/demo-device.js';
import { onSlider } from '../shared/effect-demo.js';
import { FrameMeter } from '../shared/frame-meter.js';

installPageChrome();

type Mode = 'opaque' | 'peeling' | 'sorted' | 'alternatives';

const knotMesh = torus({ radius: 0.7, tube: 0.28, radialSegments: 24, tubularSegments: 72 });
const ballMesh = sphere({ radius: 0.55, widthSegments: 40, heightSegments: 20 });

/** The scene in one of the four modes. */
function comparisonScene(mode: Mode): Scene {
  const see = (options: MaterialOptions): MaterialOptions =>
    mode === 'opaque' || mode === 'alternatives' ? { ...options, alpha: 1 } : options;
  const knot = new Shape(knotMesh, {
    name: 'knot',
    material: see({
      diffuse: [0.95, 0.45, 0.6],
      specular: [0.5, 0.5, 0.5],
      shininess: 64,
      alpha: 0.5,
      doubleSided: true,
    }),
  });
  const ball = new Shape(ballMesh, {
    name: 'ball',
    material: see({
      diffuse: [0.95, 0.9, 0.5],
      specular: [0.5, 0.5, 0.5],
      shininess: 64,
      alpha: 0.5,
      doubleSided: true,
    }),
  });
  const floor = new Shape(plane({ width: 6, height: 6 }), {
    name: 'floor',
    material: see({ diffuse: [0.45, 0.6, 0.8], specular: [0.1, 0.1, 0.1], alpha: 0.55, doubleSided: true }),
  });
  const object: SceneNode[] = [
    Transform.translate(0, 1.1, 0),
    new Group([Transform.rotate(0.5, [1, 0, 0.3]), knot]),
    new Group([Transform.translate(0.35, 0, 0), ball]),
  ];
  const floorNodes: SceneNode[] = [Transform.rotate(-Math.PI / 2, [1, 0, 0]), floor];
  const transparency: Partial<TransparencySettings> =
    mode === 'peeling' ? { technique: 'depth-peeling', layers: 'adaptive', maxLayers: 8 } : {};
  return new Scene(
    [
      new AmbientLight({ color: [0.6, 0.65, 0.8], intensity: 0.25 }),
      new DirectionalLight({ color: [1, 0.95, 0.85], intensity: 1, direction: [-0.4, -1, -0.5] }),
      // Below and through the floor: seen through it.
      new Group([
        Transform.translate(-1.4, -0.6, 0.8),
        new Shape(box({ size: 0.9 }), { material: { diffuse: [0.9, 0.45, 0.1] } }),
      ]),
      new Group([
        Transform.translate(1.5, 0.2, -0.9),
        new Shape(cylinder({ radius: 0.35, height: 2.4, radialSegments: 40 }), {
          material: { diffuse: [0.3, 0.75, 0.4] },
        }),
      ]),
      new Group([
        Transform.translate(0, -1.5, 0),
        Transform.rotate(-Math.PI / 2, [1, 0, 0]),
        new Shape(plane({ width: 8, height: 8 }), { material: { diffuse: [0.35, 0.33, 0.3] } }),
      ]),
      new Group(mode === 'alternatives' ? [new Alternative({ id: 'object', alpha: 0.5 }), ...object] : object),
      new Group(mode === 'alternatives' ? [new Alternative({ id: 'floor', alpha: 0.55 }), ...floorNodes] : floorNodes),
    ],
    { name: `transparency: ${mode}`, background: [0.07, 0.08, 0.1, 1], transparency },
  );
}

/** Two designs for one site among existing blocks. */
const designA = new Alternative({ id: 'design A', alpha: 0.5 });
const designB = new Alternative({ id: 'design B', alpha: 0.5 });
function planningScene(): Scene {
  const block = (x: number, z: number, w: number, h: number, d: number, diffuse: [number, number, number]) =>
    new Group([
      Transform.translate(x, h / 2, z),
      new Shape(box({ width: w, height: h, depth: d }), { material: { diffuse } }),
    ]);
  return new Scene(
    [
      new AmbientLight({ color: [0.6, 0.65, 0.8], intensity: 0.3 }),
      new DirectionalLight({ color: [1, 0.95, 0.85], intensity: 1, direction: [-0.5, -1, -0.3] }),
      new Group([
        Transform.rotate(-Math.PI / 2, [1, 0, 0]),
        new Shape(plane({ width: 14, height: 14 }), { material: { diffuse: [0.5, 0.5, 0.48] } }),
      ]),
      block(-3, -1, 1.6, 1.2, 2.4, [0.75, 0.7, 0.62]),
      block(3, 0.5, 1.8, 1.6, 1.8, [0.7, 0.72, 0.78]),
      block(0.2, -3.2, 3.5, 0.9, 1.2, [0.78, 0.7, 0.6]),
      // Design A: one tower.
      new Group([
        designA,
        Transform.translate(0, 2, 0),
        new Shape(box({ width: 1.2, height: 4, depth: 1.2 }), {
          material: { diffuse: [0.3, 0.55, 0.95], specular: [0.3, 0.3, 0.3] },
        }),
      ]),
      // Design B: a low block with a round pavilion.
      new Group([
        designB,
        new Group([
          Transform.translate(0, 0.6, 0.3),
          new Shape(box({ width: 3, height: 1.2, depth: 1.6 }), { material: { diffuse: [0.95, 0.55, 0.25] } }),
        ]),
        new Group([
          Transform.translate(-0.8, 1.6, 0.3),
          new Shape(cylinder({ radius: 0.6, height: 0.8, radialSegments: 32 }), {
            material: { diffuse: [0.95, 0.8, 0.3] },
          }),
        ]),
      ]),
    ],
    { name: 'planning', background: [0.55, 0.68, 0.85, 1] },
  );
}

interface View {
  readonly device: GLDevice;
  readonly renderer: Renderer;
  readonly scene: Scene;
  readonly frames: number;
}

const camera = new PerspectiveCamera({ fovY: 0.8, near: 0.1, far: 50, position: [3.5, 3.2, 5], target: [0, 0.5, 0] });
const planningCamera = new PerspectiveCamera({ fovY: 0.8, near: 0.1, far: 60, position: [6, 5, 8], target: [0, 1, 0] });
const views: Record<string, View> = {};
const info = document.getElementById('info') as HTMLElement;

const orbit = new OrbitControls(camera, document.getElementById('view-opaque')!, {
  target: [0, 0.5, 0],
  distance: 6.8,
  azimuth: 0.6,
  elevation: 0.5,
  minDistance: 2,
  maxDistance: 30,
});
const planningOrbit = new OrbitControls(planningCamera, document.getElementById('view-planning')!, {
  target: [0, 1, 0],
  distance: 11,
  azimuth: 0.6,
  elevation: 0.45,
  minDistance: 4,
  maxDistance: 40,
});

function startView(name: string, scene: Scene, viewCamera: PerspectiveCamera, controls?: OrbitControls): void {
  const canvas = document.getElementById(`view-${name}`) as HTMLCanvasElement;
  const explain = document.getElementById(`explain-${name}`) as HTMLElement;
  const device = createDeviceOrExplain(canvas);
  const renderer = new Renderer(device);
  let shown = '';
  // The five views share one animation frame: one figure for the page.
  const meter = new FrameMeter((fps, ms) => {
    info.textContent = `${fps.toFixed(0)} fps · ${ms.toFixed(0)} ms per frame of all five views`;
  });
  const view: View = {
    device,
    renderer,
    scene,
    get frames() {
      return meter.frames;
    },
  };
  startRenderLoop(canvas, device, ({ time }) => {
    // The view that owns the controls moves the shared camera before the others draw.
    controls?.update();
    try {
      renderer.render(scene, viewCamera);
    } catch (error) {
      explain.textContent = `${(error as Error).name}: ${(error as Error).message}`;
      throw error;
    }
    const plan = renderer.explain();
    if (plan !== shown) explain.textContent = shown = plan;
    meter.tick(time);
  });
  views[name] = view;
}

const modes: readonly Mode[] = ['opaque', 'peeling', 'sorted', 'alternatives'];
for (const mode of modes) startView(mode, comparisonScene(mode), camera, mode === 'opaque' ? orbit : undefined);
startView('planning', planningScene(), planningCamera, planningOrbit);

/** Cross-fades the designs: design A at alpha t, design B at 1 − t. */
function setBlend(t: number): void {
  designA.alpha = t;
  designB.alpha = 1 - t;
}
onSlider('blend', setBlend);

declare global {
  interface Window {
    /** This page's objects, for tests. */
    effectgraphTransparencyDemo?: {
      views: Record<string, View>;
      camera: PerspectiveCamera;
      orbit: OrbitControls;
      planningOrbit: OrbitControls;
      setBlend(t: number): void;
    };
  }
}
window.effectgraphTransparencyDemo = { views, camera, orbit, planningOrbit, setBlend };
