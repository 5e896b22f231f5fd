/**
 * Mirrors demo: a chess board before a wall
 * mirror and a second mirror at an angle. `PlanarMirror` makes a plane reflect,
 * `Mirrored(mirror)` says what appears in it: the red king carries its own pair, so the
 * checkbox that removes them takes the king out of both reflections and nothing else.
 * The sun's shadows are shadow maps, so they appear in the reflections too.
 */
import { installPageChrome } from '../shared/page-chrome.js';
import { OrbitControls, startRenderLoop } from '../../src/browser.js';
import {
  AmbientLight,
  DirectionalLight,
  Group,
  Mirrored,
  PerspectiveCamera,
  PlanarMirror,
  Renderer,
  Scene,
  ShadowCasting,
  Shadowed,
  Mesh,
  Shape,
  Silhouette,
  Transform,
  box,
  cone,
  cylinder,
  plane,
  sphere,
  type MaterialOptions,
  type Vector3,
} from '../../src/index.js';
import type { SceneNode } from '../../src/extend.js';
import { createDeviceOrExplain } from '../shared/demo-device.js';
import { ExplainedFrame } from '../shared/explained-frame.js';

installPageChrome();

const canvas = document.getElementById('view') as HTMLCanvasElement;
const info = document.getElementById('info') as HTMLElement;
const explain = document.getElementById('explain') as HTMLElement;
const controls = document.getElementById('controls') as HTMLFormElement;

// The board: 8×8 squares of 0.5 on a plinth; files a–h run along +x, rank 1 is nearest the camera (+z).
const SQUARE = 0.5;
const PLINTH_TOP = 0.3;
const BOARD_TOP = PLINTH_TOP + 0.06;

/** World (x, z) of the centre of a square such as "e8". */
function square(name: string): [number, number] {
  const file = name.charCodeAt(0) - 'a'.charCodeAt(0);
  const rank = Number(name.slice(1)) - 1;
  return [(file - 3.5) * SQUARE, (3.5 - rank) * SQUARE];
}

/** The light or the dark squares as one mesh of 32 boxes: two shapes instead of 64, so every view draws the board twice, not 64 times. */
function squares(dark: boolean): Mesh {
  // A little narrower than the squares: the plinth shows between them, and each box stays a closed mesh of its own.
  const cell = box({ width: SQUARE - 0.02, height: BOARD_TOP - PLINTH_TOP, depth: SQUARE - 0.02 });
  const n = cell.vertexCount;
  const positions: number[] = [],
    normals: number[] = [],
    uvs: number[] = [],
    indices: number[] = [];
  for (let i = 0; i < 64; i++) {
    const file = i % 8,
      rank = Math.floor(i / 8);
    // a1 is dark: file + rank even.
    if (((file + rank) % 2 === 0) !== dark) continue;
    const [x, z] = square(`${String.fromCharCode(97 + file)}${rank + 1}`);
    const first = positions.length / 3;
    for (let v = 0; v < n; v++)
      positions.push(
        cell.positions[3 * v]! + x,
        cell.positions[3 * v + 1]! + (PLINTH_TOP + BOARD_TOP) / 2,
        cell.positions[3 * v + 2]! + z,
      );
    normals.push(...cell.normals!);
    uvs.push(...cell.uvs!);
    indices.push(...Array.from(cell.indices!, (k) => k + first));
  }
  return new Mesh({ positions, normals, uvs, indices, name: dark ? 'dark squares' : 'light squares' });
}
const board = new Group(
  [
    new Group([
      Transform.translate(0, PLINTH_TOP / 2, 0),
      new Shape(box({ width: 8 * SQUARE + 0.3, height: PLINTH_TOP, depth: 8 * SQUARE + 0.3 }), {
        name: 'plinth',
        material: { diffuse: [0.3, 0.2, 0.13], specular: [0.1, 0.1, 0.1] },
      }),
    ]),
    new Shape(squares(false), {
      name: 'light squares',
      material: { diffuse: [0.86, 0.84, 0.78], specular: [0.15, 0.15, 0.15], shininess: 24 },
    }),
    new Shape(squares(true), {
      name: 'dark squares',
      material: { diffuse: [0.16, 0.22, 0.26], specular: [0.15, 0.15, 0.15], shininess: 24 },
    }),
  ],
  { name: 'board' },
);

// Pieces are stacks of generator solids, each part placed by its centre height above the board.
type Part = readonly [mesh: Mesh, centre: number];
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
  bishop: [
    base(0.19),
    [cone({ radius: 0.15, height: 0.62, radialSegments: 32 }), 0.37],
    [sphere({ radius: 0.12, widthSegments: 24, heightSegments: 12 }), 0.66],
    [sphere({ radius: 0.045, widthSegments: 12, heightSegments: 6 }), 0.8],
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
} satisfies Record<string, readonly Part[]>;

const ivory = {
  diffuse: [0.9, 0.87, 0.78],
  specular: [0.4, 0.4, 0.4],
  shininess: 60,
} as const satisfies MaterialOptions;
const red = { diffuse: [0.8, 0.07, 0.06], specular: [0.4, 0.4, 0.4], shininess: 60 } as const satisfies MaterialOptions;

interface Piece {
  readonly name: string;
  /** The piece's group: attributes inserted first reach its parts and nothing else. */
  readonly group: Group;
  /** Its placement on the board (the moving rook's changes every frame). */
  readonly place: Transform;
}

function piece(name: string, kind: keyof typeof kinds, at: string, material: MaterialOptions): Piece {
  const [x, z] = square(at);
  const place = Transform.translate(x, BOARD_TOP, z);
  const parts = kinds[kind].map(
    ([mesh, centre]) =>
      new Group([Transform.translate(0, centre, 0), new Shape(mesh, { name: `${name} ${mesh.name}`, material })]),
  );
  return { name, group: new Group([place, ...parts], { name }), place };
}

const pieces = [
  piece('white king', 'king', 'g1', ivory),
  piece('white queen', 'queen', 'c3', ivory),
  piece('white rook', 'rook', 'd1', ivory),
  piece('white bishop', 'bishop', 'c4', ivory),
  ...['f2', 'g2', 'h3', 'e4'].map((at) => piece(`white pawn ${at}`, 'pawn', at, ivory)),
  piece('red rook', 'rook', 'a8', red),
  piece('red bishop', 'bishop', 'b7', red),
  ...['a6', 'f7', 'g6', 'h7'].map((at) => piece(`red pawn ${at}`, 'pawn', at, red)),
];
/** The red king stands apart in the scene: it carries its own Mirrored pair, which the checkbox removes. */
const king = piece('red king', 'king', 'e8', red);
const movingRook = pieces.find((p) => p.name === 'white rook')!;

// The sun (key light, shadowed) comes from the front left, so the shadows fall towards the wall mirror; an unshadowed
// fill from the back right lights the sides the camera and the mirrors see in the sun's shade.
const sun = new DirectionalLight({ name: 'sun', color: [1, 0.93, 0.8], intensity: 0.9, direction: [0.5, -1, -0.45] });
const fill = new DirectionalLight({
  name: 'fill',
  color: [0.85, 0.9, 1],
  intensity: 0.45,
  direction: [-0.5, -0.6, 0.6],
});
const casts = new ShadowCasting({ light: sun });
const receives = new Shadowed({ light: sun });

// The mirrors: a wall mirror behind the board and one at an angle on the left, each in a frame.
interface MirrorPlacement {
  readonly name: string;
  readonly attribute: PlanarMirror;
  /** Centre of the glass and its turn about the vertical (0 faces +z). */
  readonly centre: Vector3;
  readonly yaw: number;
  readonly width: number;
  readonly height: number;
}
const wall: MirrorPlacement = {
  name: 'wall mirror',
  attribute: new PlanarMirror({ name: 'wall mirror' }),
  centre: [0, 1.95, -2.9],
  yaw: 0,
  width: 7,
  height: 3.1,
};
const side: MirrorPlacement = {
  name: 'side mirror',
  attribute: new PlanarMirror({ name: 'side mirror' }),
  centre: [-3.7, 1.55, -0.4],
  yaw: 1.05,
  width: 3,
  height: 2.5,
};
const mirrors = [wall, side];
// Seen in the other mirror, a mirror is its own surface: a cool grey, so it still reads as glass.
const glass = {
  diffuse: [0.55, 0.6, 0.66],
  specular: [0.8, 0.8, 0.8],
  shininess: 120,
} as const satisfies MaterialOptions;
const frame = {
  diffuse: [0.25, 0.16, 0.1],
  specular: [0.2, 0.2, 0.2],
  shininess: 30,
} as const satisfies MaterialOptions;

function framedMirror(m: MirrorPlacement): Group {
  return new Group(
    [
      Transform.translate(...m.centre),
      Transform.rotate(m.yaw, [0, 1, 0]),
      // The frame lies just behind the glass, so the glass's oblique near plane keeps it out of its own reflection.
      // The frame casts the mirror's shadow; the glass, an open plane in front of it, need not.
      new Group([
        casts,
        Transform.translate(0, 0, -0.06),
        new Shape(box({ width: m.width + 0.24, height: m.height + 0.24, depth: 0.1 }), {
          name: `${m.name} frame`,
          material: frame,
        }),
      ]),
      m.attribute,
      new Shape(plane({ width: m.width, height: m.height }), { name: m.name, material: glass }),
    ],
    { name: m.name },
  );
}
const wallMirror = framedMirror(wall);
const sideMirror = framedMirror(side);

const kingInMirrors = [
  new Mirrored({ name: 'king in the wall mirror', mirror: wall.attribute }),
  new Mirrored({ name: 'king in the side mirror', mirror: side.attribute }),
];
king.group.insert(0, casts);
king.group.insert(0, kingInMirrors[1]!);
king.group.insert(0, kingInMirrors[0]!);

const room = new Group(
  [
    new Group([
      Transform.rotate(-Math.PI / 2, [1, 0, 0]),
      new Shape(plane({ width: 16, height: 16 }), {
        name: 'floor',
        material: { diffuse: [0.42, 0.36, 0.3], specular: [0.05, 0.05, 0.05] },
      }),
    ]),
    // The wall the mirror hangs on; behind the wall mirror, so only the side mirror shows it.
    new Group([
      Transform.translate(0, 3, -3.05),
      new Shape(plane({ width: 16, height: 6 }), {
        name: 'wall',
        material: { diffuse: [0.5, 0.52, 0.56], specular: [0.02, 0.02, 0.02] },
      }),
    ]),
  ],
  { name: 'room' },
);

// Attributes reach what follows them: the king comes before the scene-wide Mirrored pair, so only its own pair puts it in the mirrors.
const sideInScene = new Mirrored({ name: 'in the side mirror', mirror: side.attribute });
const mirrored = new Group(
  [
    new Mirrored({ name: 'in the wall mirror', mirror: wall.attribute }),
    sideInScene,
    room,
    wallMirror,
    sideMirror,
    // The room and the glass only receive (the frames cast): as casters they would only widen the sun's map.
    casts,
    board,
    ...pieces.map((p) => p.group),
  ],
  { name: 'mirrored' },
);
const scene = new Scene(
  [
    new AmbientLight({ name: 'ambient', color: [0.6, 0.65, 0.8], intensity: 0.2 }),
    sun,
    fill,
    receives,
    king.group,
    mirrored,
  ],
  { name: 'mirrors', background: [0.06, 0.07, 0.09, 1] },
);

/** The white rook walks up the d-file and back. */
function animate(seconds: number): void {
  const [x, z0] = square('d1');
  const ranks = (3 * (1 - Math.cos(seconds * 0.7))) / 2;
  movingRook.place.matrix = Transform.translate(x, BOARD_TOP, z0 - ranks * SQUARE).matrix;
}

/** Puts `node` at `index` in `group` when `on`, takes it out otherwise. */
function present(group: Group, node: SceneNode, on: boolean, index = 0): void {
  const there = group.children.includes(node);
  if (on && !there) group.insert(index, node);
  if (!on && there) group.remove(node);
}

const highlight = new Silhouette({ name: 'highlight', color: [1, 0.55, 0.05], width: 3 });
const selectable = [king, ...pieces];
const select = controls.elements.namedItem('highlight') as HTMLSelectElement;
// The white king by default: it stands in front, and clear of other pieces in both reflections.
for (const p of selectable) select.add(new Option(p.name, p.name, p.name === 'white king', p.name === 'white king'));

let animating = true;
function applyControls(): void {
  const form = new FormData(controls);
  const brightness = Number(form.get('brightness'));
  for (const m of mirrors) m.attribute.brightness = brightness;
  (document.getElementById('brightness-value') as HTMLOutputElement).value = brightness.toFixed(2);
  // Hidden, the side mirror leaves the scene with its frame, and so leaves the wall mirror too.
  present(mirrored, sideMirror, form.has('sideMirror'), mirrored.children.indexOf(wallMirror) + 1);
  present(mirrored, sideInScene, form.has('sideMirror'), 1);
  // The king's pair: [wall, side]; the side one goes with the side mirror.
  for (const [i, m] of kingInMirrors.entries())
    present(king.group, m, form.has('kingMirrored') && (i === 0 || form.has('sideMirror')), i);
  for (const p of selectable) present(p.group, highlight, form.get('highlight') === p.name);
  animating = form.has('animate');
}
controls.addEventListener('input', applyControls);
controls.addEventListener('change', applyControls);
applyControls();

const device = createDeviceOrExplain(canvas);
const renderer = new Renderer(device);
const target: Vector3 = [0, 0.8, -0.4];
const camera = new PerspectiveCamera({ fovY: (45 * Math.PI) / 180, near: 0.1, far: 100, position: [4, 5, 8], target });
const orbit = new OrbitControls(camera, canvas, {
  target,
  distance: 9,
  azimuth: 0.5,
  elevation: 0.42,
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
  animate(seconds);
  explained.render(scene, camera, time);
});

/** A mirror's glass as the test needs it: world corners (counter-clockwise seen from the front) and front normal. */
function glassOf(m: MirrorPlacement): { name: string; attribute: PlanarMirror; corners: Vector3[]; normal: Vector3 } {
  const c = Math.cos(m.yaw),
    s = Math.sin(m.yaw);
  const right: Vector3 = [c, 0, -s];
  const at = (u: number, v: number): Vector3 => [
    m.centre[0] + u * right[0],
    m.centre[1] + v,
    m.centre[2] + u * right[2],
  ];
  const w = m.width / 2,
    h = m.height / 2;
  return {
    name: m.name,
    attribute: m.attribute,
    corners: [at(-w, -h), at(w, -h), at(w, h), at(-w, h)],
    normal: [s, 0, c],
  };
}

declare global {
  interface Window {
    /** This page's own objects, for tests. */
    effectgraphMirrorsDemo?: {
      /** The wall mirror and the side mirror. */
      mirrors: ReturnType<typeof glassOf>[];
      /** The red king: world points on its axis (body and collar) and its Mirrored pair. */
      king: { axis: Vector3[]; mirrored: readonly Mirrored[] };
      /** Animation time in seconds; set it (with "animate" off) for a repeatable frame. */
      seconds: number;
      /** `Name: message` of the error the last frame's render() threw, or null. */
      readonly renderError: string | null;
    };
  }
}

const [kx, kz] = square('e8');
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
window.effectgraphMirrorsDemo = {
  mirrors: mirrors.map(glassOf),
  // The body low down and half way up, and the collar: where the king is widest (not the thin cross).
  king: { axis: [0.3, 0.5, 0.9].map((y): Vector3 => [kx, BOARD_TOP + y, kz]), mirrored: kingInMirrors },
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
