/**
 * Highlighting demo: a chess position in which the
 * white queen gives check ("planned": stroke-textured edges), the black knight must
 * take her ("selected": outlined in a signal colour) and the white rook mates next
 * ("emphasised": a halo). The pieces carry only logical `Highlight`s; the style sheet
 * on the scene decides how they look, so switching the sheet restyles the scene
 * without touching its graph. With the wall mirror on, the highlights show in the
 * reflection too.
 */
import { installPageChrome } from '../shared/page-chrome.js';
import { OrbitControls, startRenderLoop } from '../../src/browser.js';
import {
  AmbientLight,
  DirectionalLight,
  Group,
  Halo,
  Highlight,
  HighlightStyles,
  Mirrored,
  PerspectiveCamera,
  PlanarMirror,
  Renderer,
  Scene,
  Shape,
  Silhouette,
  TextureEdges,
  ToonShading,
  Transform,
  box,
  cone,
  cylinder,
  plane,
  sphere,
  type MaterialOptions,
  type Mesh,
  type Vector3,
} from '../../src/index.js';
import { createDeviceOrExplain } from '../shared/demo-device.js';
import { ExplainedFrame } from '../shared/explained-frame.js';

installPageChrome();

const canvas = document.getElementById('view') as HTMLCanvasElement;
const info = document.getElementById('info') as HTMLElement;
const explain = document.getElementById('explain') as HTMLElement;
const controls = document.getElementById('controls') as HTMLFormElement;

const SQUARE = 0.5;
const BOARD_TOP = 0.12;

/** World (x, z) of the centre of a square such as "e8"; rank 1 is nearest the camera (+z). */
function square(name: string): [number, number] {
  const file = name.charCodeAt(0) - 'a'.charCodeAt(0);
  const rank = Number(name.slice(1)) - 1;
  return [(file - 3.5) * SQUARE, (3.5 - rank) * SQUARE];
}

// The 64 squares: one shared box mesh, each square placed by a transform.
const cell = box({ width: SQUARE, height: BOARD_TOP, depth: SQUARE });
const lightSquare = { diffuse: [0.86, 0.82, 0.72], specular: [0.1, 0.1, 0.1] } as const satisfies MaterialOptions;
const darkSquare = { diffuse: [0.3, 0.36, 0.4], specular: [0.1, 0.1, 0.1] } as const satisfies MaterialOptions;
const squares: Group[] = [];
for (let i = 0; i < 64; i++) {
  const file = i % 8,
    rank = Math.floor(i / 8);
  const [x, z] = square(`${String.fromCharCode(97 + file)}${rank + 1}`);
  squares.push(
    new Group([
      Transform.translate(x, BOARD_TOP / 2, z),
      new Shape(cell, { material: (file + rank) % 2 === 0 ? darkSquare : lightSquare }),
    ]),
  );
}

// Pieces are stacks of generator solids, each part placed by its centre height above the board.
type Part = readonly [mesh: Mesh, centre: number, turn?: number];
const base = (radius: number): Part => [cylinder({ radius, height: 0.08, radialSegments: 32 }), 0.04];
const kinds = {
  pawn: [
    base(0.17),
    [cone({ radius: 0.13, height: 0.42, radialSegments: 32 }), 0.27],
    [sphere({ radius: 0.1, widthSegments: 24, heightSegments: 12 }), 0.5],
  ],
  rook: [
    base(0.2),
    [cylinder({ radius: 0.15, height: 0.5, radialSegments: 32 }), 0.33],
    [cylinder({ radius: 0.19, height: 0.16, radialSegments: 8 }), 0.64],
  ],
  queen: [
    base(0.21),
    [cone({ radius: 0.17, height: 0.8, radialSegments: 32 }), 0.46],
    [sphere({ radius: 0.14, widthSegments: 24, heightSegments: 12 }), 0.86],
    [sphere({ radius: 0.06, widthSegments: 12, heightSegments: 6 }), 1.02],
  ],
  king: [
    base(0.22),
    [cone({ radius: 0.18, height: 0.86, radialSegments: 32 }), 0.49],
    [sphere({ radius: 0.14, widthSegments: 24, heightSegments: 12 }), 0.9],
    [box({ width: 0.06, height: 0.26, depth: 0.06 }), 1.12],
    [box({ width: 0.2, height: 0.06, depth: 0.06 }), 1.14],
  ],
  // A knight: a body, a neck leaning forwards and a head, all boxes, so its edges are creases.
  knight: [
    base(0.2),
    [cylinder({ radius: 0.15, height: 0.3, radialSegments: 24 }), 0.23],
    [box({ width: 0.16, height: 0.36, depth: 0.22 }), 0.52, 0.35],
    [box({ width: 0.15, height: 0.14, depth: 0.3 }), 0.72],
  ],
} satisfies Record<string, readonly Part[]>;

const ivory = {
  diffuse: [0.92, 0.88, 0.78],
  specular: [0.4, 0.4, 0.4],
  shininess: 60,
} as const satisfies MaterialOptions;
const ebony = {
  diffuse: [0.12, 0.11, 0.1],
  specular: [0.5, 0.5, 0.5],
  shininess: 60,
} as const satisfies MaterialOptions;

/** A piece's group: a Highlight inserted first reaches its parts and nothing else. */
function piece(
  name: string,
  kind: keyof typeof kinds,
  at: string,
  material: MaterialOptions,
): { group: Group; at: string } {
  const [x, z] = square(at);
  const parts = (kinds[kind] as readonly Part[]).map(
    ([mesh, centre, turn]) =>
      new Group([
        Transform.translate(0, centre, 0),
        ...(turn ? [Transform.rotate(turn, [1, 0, 0])] : []),
        new Shape(mesh, { name: `${name} ${mesh.name}`, material }),
      ]),
  );
  return { group: new Group([Transform.translate(x, BOARD_TOP, z), ...parts], { name }), at };
}

// The white queen gives check on e7, the black knight on c8 takes her next, the white rook on d1 then mates.
const queen = piece('white queen', 'queen', 'e7', ivory);
const knight = piece('black knight', 'knight', 'c8', ebony);
const rook = piece('white rook', 'rook', 'd1', ivory);
queen.group.insert(0, new Highlight({ name: 'check', style: 'planned' }));
knight.group.insert(0, new Highlight({ name: 'to move', style: 'selected' }));
rook.group.insert(0, new Highlight({ name: 'mates next', style: 'emphasised' }));
const others = [
  piece('white king', 'king', 'g1', ivory),
  piece('black king', 'king', 'e8', ebony),
  ...['f2', 'g2', 'h2'].map((at) => piece(`white pawn ${at}`, 'pawn', at, ivory)),
  ...['a7', 'f7', 'g7', 'h6'].map((at) => piece(`black pawn ${at}`, 'pawn', at, ebony)),
  piece('black rook', 'rook', 'a8', ebony),
];

/** The style sheets the page offers: a classic look, the library's defaults, and a third look. */
const sheets: Record<string, HighlightStyles> = {
  classic: new HighlightStyles(
    {
      selected: [new Silhouette({ color: [1, 0.55, 0], width: 3 })],
      emphasised: [new Halo({ color: [1, 0.9, 0.35], width: 16, opacity: 0.75 })],
      planned: [new TextureEdges({ stroke: 'ink', color: [0.05, 0.03, 0.02], width: 3.5, creaseAngle: 35 })],
    },
    { name: 'seed' },
  ),
  'library defaults': HighlightStyles.defaults(),
  blueprint: new HighlightStyles(
    {
      selected: [
        new Halo({ color: [0.2, 0.9, 1], width: 12, opacity: 0.8 }),
        new TextureEdges({ stroke: 'pencil', color: [0.1, 0.3, 0.9], width: 2.5 }),
      ],
      emphasised: [new Silhouette({ color: [1, 0.1, 0.8], width: 4 })],
      planned: [new TextureEdges({ stroke: 'dashed', color: [0.1, 0.35, 0.95], width: 3, period: 14 })],
    },
    { name: 'blueprint' },
  ),
};

const toon = new ToonShading({ name: 'toon', bands: 3 });
// A wall mirror behind the board; the game is Mirrored in it, highlights included.
const wallMirror = new PlanarMirror({ name: 'wall mirror', brightness: 0.85 });
const inMirror = new Mirrored({ name: 'in the wall mirror', mirror: wallMirror });
const wall = new Group(
  [
    Transform.translate(0, 1.3, -2.6),
    new Group([
      Transform.translate(0, 0, -0.06),
      new Shape(box({ width: 5.2, height: 2.8, depth: 0.1 }), {
        name: 'mirror frame',
        material: { diffuse: [0.25, 0.16, 0.1] },
      }),
    ]),
    wallMirror,
    new Shape(plane({ width: 5, height: 2.6 }), {
      name: 'wall mirror',
      material: { diffuse: [0.55, 0.6, 0.66], specular: [0.8, 0.8, 0.8], shininess: 120 },
    }),
  ],
  { name: 'wall' },
);
const turn = new Transform(undefined, { name: 'board turn' });
const game = new Group([turn, ...squares, ...[queen, knight, rook, ...others].map((p) => p.group)], { name: 'game' });
const scene = new Scene(
  [
    new AmbientLight({ intensity: 0.25, color: [0.6, 0.65, 0.8] }),
    new DirectionalLight({ name: 'sun', intensity: 0.95, color: [1, 0.95, 0.85], direction: [0.4, -1, -0.5] }),
    new DirectionalLight({ name: 'fill', intensity: 0.35, color: [0.8, 0.85, 1], direction: [-0.6, -0.5, 0.6] }),
    game,
  ],
  { name: 'highlighting', background: [0.1, 0.11, 0.13, 1], highlightStyles: sheets.classic! },
);

const select = controls.elements.namedItem('sheet') as HTMLSelectElement;
for (const [i, name] of Object.keys(sheets).entries()) select.add(new Option(name, name, i === 0, i === 0));

let animating = true;
function applyControls(): void {
  const form = new FormData(controls);
  // Only the sheet changes: the scene graph, with its Highlights, stays as it is.
  scene.highlightStyles = sheets[String(form.get('sheet'))]!;
  const hasToon = game.children.includes(toon);
  if (form.has('toon') && !hasToon) game.insert(1, toon);
  if (!form.has('toon') && hasToon) game.remove(toon);
  const hasMirror = scene.children.includes(wall);
  if (form.has('mirror') && !hasMirror) {
    scene.add(wall);
    game.insert(0, inMirror);
  }
  if (!form.has('mirror') && hasMirror) {
    scene.remove(wall);
    game.remove(inMirror);
  }
  animating = form.has('animate');
}
controls.addEventListener('input', applyControls);
controls.addEventListener('change', applyControls);
applyControls();

const device = createDeviceOrExplain(canvas);
const renderer = new Renderer(device);
const target: Vector3 = [0, 0.3, 0];
const camera = new PerspectiveCamera({ fovY: (40 * Math.PI) / 180, near: 0.1, far: 100, position: [3, 4, 5], target });
const orbit = new OrbitControls(camera, canvas, {
  target,
  distance: 6.2,
  azimuth: 0.35,
  elevation: 0.62,
  minDistance: 2,
  maxDistance: 30,
});

let seconds = 0;
let last = performance.now();
const explained = new ExplainedFrame(renderer, device, explain, info);
startRenderLoop(canvas, device, ({ time }) => {
  orbit.update();
  const now = performance.now();
  if (animating) seconds += (now - last) / 1000;
  last = now;
  turn.matrix = Transform.rotate(0.35 * Math.sin(seconds * 0.4), [0, 1, 0]).matrix;
  explained.render(scene, camera, time);
});

declare global {
  interface Window {
    /** This page's own objects, for tests. */
    effectgraphHighlightingDemo?: {
      /** The names of the style sheets the page offers. */
      sheets: string[];
      /** World points on the axes of the three highlighted pieces (board not turned). */
      pieces: { style: string; axis: Vector3[] }[];
      /** Animation time in seconds; set it (with "animate" off) for a repeatable frame. */
      seconds: number;
      readonly renderError: string | null;
    };
  }
}

const axis = (at: string, heights: number[]): Vector3[] => {
  const [x, z] = square(at);
  return heights.map((y): Vector3 => [x, BOARD_TOP + y, z]);
};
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
window.effectgraphHighlightingDemo = {
  sheets: Object.keys(sheets),
  pieces: [
    { style: 'planned', axis: axis(queen.at, [0.3, 0.6, 0.86]) },
    { style: 'selected', axis: axis(knight.at, [0.25, 0.5, 0.72]) },
    { style: 'emphasised', axis: axis(rook.at, [0.2, 0.4, 0.64]) },
  ],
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
