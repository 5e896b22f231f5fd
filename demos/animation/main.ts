/**
 * Animation: a crane arm turning about its mast (a LINEAR rotation clip on one
 * Transform, its hook swinging on a second), a block hopping with a squash (a
 * CUBICSPLINE translation and a STEP scale), and a skinned tentacle waving (a tube
 * bound to a chain of six joints, bent on the GPU), a figure walking a circle (a
 * humanoid skinned to eleven joints, see walker.ts), played by one AnimationPlayer, and
 * two Khronos sample models imported from glTF with their own clips: AnimatedMorphCube
 * (morph weights) and SimpleSkin (a skinned strip; both CC0, in ./models). The sun's
 * shadow, the wall mirror and the outlines follow by themselves: the player
 * writes the Transforms, and the renderer sees what moved. `?t=seconds` holds the
 * animation at that time (for tests and screenshots).
 */
import { OrbitControls, startRenderLoop } from '../../src/browser.js';
import { loadGLTF } from '../../src/gltf.js';
import {
  AmbientLight,
  AnimationClip,
  AnimationPlayer,
  DirectionalLight,
  Group,
  type MaterialOptions,
  Mesh,
  Mirrored,
  PerspectiveCamera,
  PlanarMirror,
  Renderer,
  Scene,
  ShadowCasting,
  Shadowed,
  Shape,
  Silhouette,
  Skeleton,
  Transform,
  type AnimationAction,
  box,
  cylinder,
  plane,
  sphere,
} from '../../src/index.js';
import { createDeviceOrExplain } from '../shared/demo-device.js';
import { ExplainedFrame } from '../shared/explained-frame.js';
import { installPageChrome } from '../shared/page-chrome.js';
import { walker } from './walker.js';

installPageChrome();

const canvas = document.getElementById('view') as HTMLCanvasElement;
const info = document.getElementById('info') as HTMLElement;
const explain = document.getElementById('explain') as HTMLElement;
const controls = document.getElementById('controls') as HTMLFormElement;

const sun = new DirectionalLight({ name: 'sun', intensity: 0.85, direction: [-0.5, -1, -0.35] });
sun.shadow = { technique: 'shadow-map', mapSize: 1024 };
const mirror = new PlanarMirror({ name: 'wall mirror', brightness: 0.85 });
const casts = new ShadowCasting({ light: sun });

const paint = (diffuse: [number, number, number], shininess = 40): MaterialOptions => ({
  diffuse,
  specular: [0.3, 0.3, 0.3],
  shininess,
});

// The animated nodes: the arm's turn, the hook's swing, the block's place and squash.
const armTurn = new Transform(undefined, { name: 'arm turn' });
const hookSwing = new Transform(undefined, { name: 'hook swing' });
const blockPlace = new Transform(undefined, { name: 'block place' });
const blockSquash = new Transform(undefined, { name: 'block squash' });

const crane = new Group(
  [
    casts,
    Transform.translate(-1.4, 0, 0.2),
    new Group([
      Transform.translate(0, 1.1, 0),
      new Shape(cylinder({ radius: 0.12, height: 2.2, radialSegments: 24 }), {
        name: 'mast',
        material: paint([0.8, 0.7, 0.2]),
      }),
    ]),
    Transform.translate(0, 2.2, 0),
    armTurn,
    new Group([
      Transform.translate(0.9, 0, 0),
      new Shape(box({ width: 2.2, height: 0.16, depth: 0.2 }), { name: 'arm', material: paint([0.85, 0.45, 0.15]) }),
    ]),
    Transform.translate(1.8, 0, 0),
    hookSwing,
    new Group([
      Transform.translate(0, -0.5, 0),
      new Shape(cylinder({ radius: 0.02, height: 1, radialSegments: 8 }), {
        name: 'rope',
        material: paint([0.2, 0.2, 0.2]),
      }),
    ]),
    Transform.translate(0, -1.05, 0),
    new Shape(sphere({ radius: 0.14, widthSegments: 24, heightSegments: 12 }), {
      name: 'hook',
      material: paint([0.6, 0.62, 0.66], 90),
    }),
  ],
  { name: 'crane' },
);

const block = new Group(
  [
    casts,
    new Silhouette({ name: 'outline', color: [1, 0.55, 0.05], width: 3 }),
    Transform.translate(1.3, 0, 1),
    blockPlace,
    blockSquash,
    Transform.translate(0, 0.35, 0),
    new Shape(box({ size: 0.7 }), { name: 'block', material: paint([0.2, 0.55, 0.9]) }),
  ],
  { name: 'block' },
);

// The tentacle: a tube of rings along y, each vertex bound to its two nearest joints of a chain of six.
const JOINTS = 6,
  LENGTH = 1.8,
  RINGS = 36,
  SIDES = 16;
function tentacleMesh(): Mesh {
  const positions: number[] = [],
    normals: number[] = [],
    indices: number[] = [],
    joints: number[] = [],
    weights: number[] = [];
  const spacing = LENGTH / JOINTS;
  for (let r = 0; r <= RINGS; r++) {
    const y = (r / RINGS) * LENGTH;
    const radius = 0.16 * (1 - (0.75 * r) / RINGS);
    // Between joint centres the weight slides from one to the next.
    const at = Math.min(Math.max(y / spacing - 0.5, 0), JOINTS - 1);
    const j = Math.min(Math.floor(at), JOINTS - 2);
    const t = Math.min(at - j, 1);
    for (let k = 0; k <= SIDES; k++) {
      const phi = ((k % SIDES) / SIDES) * 2 * Math.PI;
      positions.push(radius * Math.cos(phi), y, -radius * Math.sin(phi));
      normals.push(Math.cos(phi), 0, -Math.sin(phi));
      joints.push(j, j + 1, 0, 0);
      weights.push(1 - t, t, 0, 0);
    }
  }
  for (let r = 0; r < RINGS; r++)
    for (let k = 0; k < SIDES; k++) {
      const a = r * (SIDES + 1) + k,
        b = a + SIDES + 1;
      indices.push(a, a + 1, b + 1, a, b + 1, b);
    }
  return new Mesh({ name: 'tentacle', positions, normals, indices, skin: { joints, weights } });
}
const spacing = LENGTH / JOINTS;
const tentacleJoints = Array.from({ length: JOINTS }, (_, j) =>
  Transform.translate(0, j === 0 ? 0 : spacing, 0, { name: `tentacle joint ${j}` }),
);
const skeleton = new Skeleton({
  name: 'tentacle',
  joints: tentacleJoints,
  parents: tentacleJoints.map((_, j) => j - 1),
  inverseBindMatrices: tentacleJoints.flatMap((_, j) => [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -j * spacing, 0, 1]),
});
const tentacle = new Group(
  [
    casts,
    new Silhouette({ name: 'tentacle outline', color: [0.2, 1, 0.4], width: 2 }),
    Transform.translate(0.1, 0, 1.6),
    new Shape(tentacleMesh(), { name: 'tentacle', skeleton, material: paint([0.75, 0.25, 0.55], 60) }),
  ],
  { name: 'tentacle' },
);

// The walker circles the middle of the room, between the crane and the mirror.
const walking = walker({ radius: 1.1, scale: 0.75, material: paint([0.85, 0.78, 0.62], 30) });
const figure = new Group(
  [
    casts,
    new Silhouette({ name: 'walker outline', color: [1, 0.3, 0.3], width: 2 }),
    Transform.translate(0.2, 0, -1.2),
    ...walking.nodes,
  ],
  { name: 'walker' },
);

// The Khronos samples join this group once fetched and imported (see loadSamples below).
const samples = new Group([casts], { name: 'Khronos samples' });

// The mirror comes first: Mirrored reaches only what follows it, so the glass is not in its own reflection.
const scene = new Scene(
  [
    new AmbientLight({ intensity: 0.2 }),
    sun,
    new Group([
      Transform.translate(0, 1.5, -2.6),
      new Group([
        Transform.translate(0, 0, -0.06),
        new Shape(box({ width: 6.2, height: 3.2, depth: 0.1 }), {
          name: 'mirror frame',
          material: paint([0.25, 0.16, 0.1]),
        }),
      ]),
      mirror,
      new Shape(plane({ width: 6, height: 3 }), { name: 'wall mirror', material: paint([0.55, 0.6, 0.66], 120) }),
    ]),
    new Mirrored({ name: 'in the wall mirror', mirror }),
    new Group([
      new Shadowed({ light: sun }),
      Transform.rotate(-Math.PI / 2, [1, 0, 0]),
      new Shape(plane({ width: 9, height: 7 }), { name: 'floor', material: paint([0.72, 0.72, 0.7], 16) }),
    ]),
    crane,
    block,
    tentacle,
    figure,
    samples,
  ],
  { name: 'animation', background: [0.07, 0.08, 0.1, 1] },
);

const about = (axis: 'y' | 'z', angle: number) =>
  axis === 'y' ? [0, Math.sin(angle / 2), 0, Math.cos(angle / 2)] : [0, 0, Math.sin(angle / 2), Math.cos(angle / 2)];

// A full turn in 8 s as four quarter turns (slerp takes the short way, so a key per quarter); the hook swings ±0.3 rad.
const turn = new AnimationClip(
  [
    {
      target: armTurn,
      path: 'rotation',
      sampler: { times: [0, 2, 4, 6, 8], values: [0, 1, 2, 3, 4].flatMap((k) => about('y', (k * Math.PI) / 2)) },
    },
    {
      target: hookSwing,
      path: 'rotation',
      sampler: { times: [0, 1, 2], values: [...about('z', 0.3), ...about('z', -0.3), ...about('z', 0.3)] },
    },
  ],
  { name: 'turn', duration: 8 },
);

// A hop of 1.2 s: up and down by a Hermite spline (zero tangents at the ground, a soft top), squashed on landing.
const hop = new AnimationClip(
  [
    {
      target: blockPlace,
      path: 'translation',
      sampler: {
        times: [0, 0.6, 1.2],
        values: [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
        interpolation: 'CUBICSPLINE',
      },
    },
    {
      target: blockSquash,
      path: 'scale',
      sampler: { times: [0, 0.1, 1.1], values: [1.2, 0.75, 1.2, 1, 1, 1, 1.15, 0.8, 1.15], interpolation: 'STEP' },
    },
  ],
  { name: 'hop' },
);

// Each joint bends 0.35 rad about z and back every 2 s, a quarter period behind the one below it: a wave up the tentacle.
const wave = new AnimationClip(
  tentacleJoints.map((joint, j) => ({
    target: joint,
    path: 'rotation' as const,
    sampler: {
      times: [0, 0.5, 1, 1.5, 2],
      values: [0, 1, 2, 3, 4].flatMap((k) => about('z', 0.35 * Math.sin(((k - j) * Math.PI) / 2))),
    },
  })),
  { name: 'wave' },
);

const player = new AnimationPlayer();
const turning = player.action(turn).play();
const hopping = player.action(hop).play();
const waving = player.action(wave).play();
const sampleActions: AnimationAction[] = [];
const walkActions = walking.clips.map((clip) => player.action(clip).play());

const held = new URLSearchParams(location.search).get('t');
const heldTime = held === null ? undefined : Number(held);

function applyControls(): void {
  const form = new FormData(controls);
  const speed = Number(form.get('speed'));
  turning.speed = speed;
  hopping.speed = speed;
  waving.speed = speed;
  for (const action of [...walkActions, ...sampleActions]) action.speed = speed;
  const hopOn = form.has('hop');
  // Fade the hop in or out; the block eases back to its rest pose as its weight goes.
  if (hopOn !== hopShown) {
    if (hopOn) hopping.fadeIn(0.5);
    else hopping.fadeOut(0.5);
    hopShown = hopOn;
  }
  playing = form.has('playing');
}
let playing = true;
let hopShown = true;
controls.addEventListener('input', applyControls);
controls.addEventListener('change', applyControls);

const device = createDeviceOrExplain(canvas);
const renderer = new Renderer(device);
const target: [number, number, number] = [0, 1, 0];
const camera = new PerspectiveCamera({ fovY: (45 * Math.PI) / 180, near: 0.1, far: 100, position: [3, 4, 8], target });
const orbit = new OrbitControls(camera, canvas, {
  target,
  distance: 8.5,
  azimuth: 0.45,
  elevation: 0.38,
  minDistance: 2,
  maxDistance: 30,
});

const explained = new ExplainedFrame(renderer, device, explain, info);
applyControls();
if (heldTime !== undefined && Number.isFinite(heldTime)) player.time = heldTime;

/** A sample's file (with the buffers it names beside it) and where it stands in the room. */
interface SampleModel {
  file: string;
  place: Transform;
  outline?: Silhouette;
}
const sampleModels: SampleModel[] = [
  {
    // A 2-unit cube: 0.35 makes it 0.7 across, resting on the floor.
    file: 'AnimatedMorphCube.gltf',
    place: Transform.compose({ translation: [2.5, 0.35, -0.5], scale: 0.35 }, { name: 'morph cube place' }),
    outline: new Silhouette({ name: 'morph cube outline', color: [0.3, 0.8, 1], width: 2 }),
  },
  {
    // A 1 × 2 strip in the xy plane bending at its middle joint: 0.6 makes it 1.2 tall.
    file: 'simple_skin.gltf',
    place: Transform.compose(
      { translation: [-3.1, 0, 1.3], rotation: [0, Math.sin(0.2), 0, Math.cos(0.2)], scale: 0.6 },
      { name: 'simple skin place' },
    ),
  },
];
const sampleStatus = { loaded: [] as string[], failed: [] as string[] };
const sampleNote = document.getElementById('samples') as HTMLElement;

/** Fetches and imports the samples; each clip plays in step with the page's clock, so `?t=` holds it too. */
async function loadSamples(): Promise<void> {
  for (const { file, place, outline } of sampleModels) {
    try {
      const fetchBytes = async (name: string) => {
        const response = await fetch(new URL(`./models/${name}`, location.href));
        if (!response.ok) throw new Error(`models/${name}: HTTP ${response.status}`);
        return new Uint8Array(await response.arrayBuffer());
      };
      const bytes = await fetchBytes(file);
      const json = JSON.parse(new TextDecoder().decode(bytes)) as { buffers?: { uri?: string }[] };
      const resources: Record<string, Uint8Array> = {};
      for (const { uri } of json.buffers ?? [])
        if (uri && !uri.startsWith('data:')) resources[uri] = await fetchBytes(uri);
      const model = await loadGLTF(bytes, { resources });
      samples.add(new Group([...(outline ? [outline] : []), place, model.root], { name: file }));
      for (const clip of model.animations) {
        const action = player.action(clip).play();
        action.time = player.time;
        action.speed = turning.speed;
        sampleActions.push(action);
      }
      sampleStatus.loaded.push(file);
    } catch (error) {
      sampleStatus.failed.push(`${file}: ${(error as Error).message}`);
    }
  }
  // Poses the new clips at the present time (a held page does not call update).
  player.poseAt(player.time);
  sampleNote.textContent =
    sampleStatus.failed.length === 0
      ? `Khronos samples playing: ${sampleStatus.loaded.join(', ')}`
      : `Khronos samples not shown: ${sampleStatus.failed.join('; ')}`;
}
const samplesReady = loadSamples();
startRenderLoop(canvas, device, ({ time, delta }) => {
  orbit.update();
  if (heldTime === undefined && playing) player.update(delta / 1000);
  explained.render(scene, camera, time);
});

declare global {
  interface Window {
    /** This page's own objects, for tests. */
    effectgraphAnimationDemo?: {
      player: AnimationPlayer;
      renderer: Renderer;
      frames: () => number;
      /** Settles once the Khronos samples are imported (or failed), with the files of each. */
      samples: Promise<{ loaded: string[]; failed: string[] }>;
    };
  }
}
window.effectgraphAnimationDemo = {
  player,
  renderer,
  frames: () => explained.meter.frames,
  samples: samplesReady.then(() => sampleStatus),
};
