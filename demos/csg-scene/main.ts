/**
 * CSG declared in the scene graph: a slab with balls
 * carved out of its underside, whose holes show mainly in its shadow; the
 * "key", a plate drilled ten times; and a bump-mapped block with a ball
 * carved out under two shadowing lights. A wall mirror (a stencil mirror)
 * reflects all three. The checkboxes put each solid's plain primitives in place of
 * its CSG tree, make the key transparent (depth-peeled CSG; the
 * mirror then leaves the key out, as peeled transparency is drawn in the camera's
 * view only), and take the mirror away; the slider moves the carving ball.
 */
import { installPageChrome } from '../shared/page-chrome.js';
import {
  AmbientLight,
  Bumpmap,
  CSGPrimitive,
  CSGSubtraction,
  CSGUnion,
  DirectionalLight,
  Group,
  Mirrored,
  PlanarMirror,
  Scene,
  ShadowCasting,
  Shadowed,
  Shape,
  SpotLight,
  Texture,
  Transform,
  box,
  cylinder,
  plane,
  sphere,
  type CSGOperand,
  type MaterialOptions,
  type Vector3,
} from '../../src/index.js';
import type { SceneNode } from '../../src/extend.js';
import { onSlider, onToggle, runEffectDemo } from '../shared/effect-demo.js';

installPageChrome();

/** Domes in a 6x6 grid (linear normal map): the normal tilts away from each dome's centre. */
function hammered(): Texture {
  const size = 96,
    cells = 6,
    data = new Uint8Array(size * size * 4);
  for (let j = 0; j < size; j++)
    for (let i = 0; i < size; i++) {
      const u = ((((i + 0.5) / size) * cells) % 1) - 0.5,
        v = ((((j + 0.5) / size) * cells) % 1) - 0.5;
      const r = Math.hypot(u, v);
      // Inside the dome the slope grows towards its rim; between the domes the surface is flat.
      const slope = r < 0.42 ? 1.6 * r : 0;
      const n = [(slope * u) / Math.max(r, 1e-6), (slope * v) / Math.max(r, 1e-6), 1];
      const l = Math.hypot(n[0]!, n[1]!, n[2]!);
      data.set(
        [
          Math.round((n[0]! / l + 1) * 127.5),
          Math.round((n[1]! / l + 1) * 127.5),
          Math.round((n[2]! / l + 1) * 127.5),
          255,
        ],
        (j * size + i) * 4,
      );
    }
  return new Texture({ width: size, height: size, data }, { name: 'hammered', colorSpace: 'linear' });
}

const steel = {
  diffuse: [0.55, 0.6, 0.68],
  specular: [0.6, 0.6, 0.6],
  shininess: 70,
} as const satisfies MaterialOptions;
const copper = {
  diffuse: [0.75, 0.3, 0.2],
  specular: [0.5, 0.4, 0.35],
  shininess: 50,
} as const satisfies MaterialOptions;
const brass = {
  diffuse: [0.86, 0.62, 0.22],
  specular: [0.6, 0.5, 0.3],
  shininess: 60,
} as const satisfies MaterialOptions;
const bore = {
  diffuse: [0.5, 0.36, 0.14],
  specular: [0.3, 0.25, 0.15],
  shininess: 30,
} as const satisfies MaterialOptions;
const terracotta = {
  diffuse: [0.78, 0.45, 0.3],
  specular: [0.25, 0.22, 0.2],
  shininess: 30,
} as const satisfies MaterialOptions;
const glaze = {
  diffuse: [0.25, 0.45, 0.7],
  specular: [0.5, 0.5, 0.5],
  shininess: 60,
} as const satisfies MaterialOptions;

/** One leaf: a shape with the transforms that place it, inside its own primitive (or its own group when CSG is off). */
interface Leaf {
  readonly nodes: readonly SceneNode[];
  readonly name: string;
}
const leaf = (name: string, nodes: readonly SceneNode[]): Leaf => ({ name, nodes });

/** A left-deep union of the leaves, as a CSG tree. */
function union(leaves: readonly CSGOperand[]): CSGOperand {
  return leaves.slice(1).reduce<CSGOperand>((acc, l) => new CSGUnion(acc, l), leaves[0]!);
}

/** One exhibit: its place, its CSG tree and its plain primitives; `holder` shows one of the two. */
interface Exhibit {
  readonly holder: Group;
  readonly solid: CSGOperand;
  readonly plain: Group;
}
function exhibit(name: string, place: readonly SceneNode[], base: Leaf, cuts: readonly Leaf[]): Exhibit {
  const primitive = (l: Leaf) => new CSGPrimitive([...l.nodes], { name: l.name });
  const solid = new CSGSubtraction(primitive(base), union(cuts.map(primitive)), { name });
  // The same shapes and transforms, not carved: each leaf in a group of its own, so its transforms stay its own.
  const plain = new Group(
    [base, ...cuts].map((l) => new Group([...l.nodes], { name: l.name })),
    { name: `${name} (plain)` },
  );
  return { holder: new Group([...place, solid], { name: `${name} exhibit` }), solid, plain };
}

// A floating slab, four balls carved out of its underside; they come out of
// the top face only as small holes, the shadow on the floor shows them whole.
const slab = { centre: [-3.6, 1.55, 0.3] as Vector3, width: 1.9, height: 0.36, depth: 1.5, ballRadius: 0.42 };
const ballCentres: Vector3[] = [
  [-0.5, 0, -0.3],
  [0.5, 0, -0.3],
  [-0.5, 0, 0.3],
  [0.5, 0, 0.3],
].map(([x, , z]) => [x!, -slab.height / 2, z!]);
const slabExhibit = exhibit(
  'slab with balls',
  [Transform.translate(...slab.centre)],
  leaf('slab', [
    new Shape(box({ width: slab.width, height: slab.height, depth: slab.depth }), { name: 'slab', material: steel }),
  ]),
  ballCentres.map((c, i) =>
    leaf(`ball ${i + 1}`, [
      Transform.translate(...c),
      new Shape(sphere({ radius: slab.ballRadius, widthSegments: 48, heightSegments: 24 }), {
        name: `ball ${i + 1}`,
        material: copper,
      }),
    ]),
  ),
);

// The key, an upright plate minus a union of ten drills along z.
const key = { centre: [0, 0.75, 0] as Vector3, width: 2.8, height: 1.1, thickness: 0.2, holeRadius: 0.14 };
const holeOffsets: [number, number][] = [];
for (let row = 0; row < 2; row++)
  for (let k = 0; k < 5; k++) holeOffsets.push([(k - 2) * 0.52, row === 0 ? 0.24 : -0.24]);
const keyExhibit = exhibit(
  'key',
  [Transform.translate(...key.centre)],
  leaf('plate', [
    new Shape(box({ width: key.width, height: key.height, depth: key.thickness }), { name: 'plate', material: brass }),
  ]),
  holeOffsets.map(([x, y], i) =>
    leaf(`drill ${i + 1}`, [
      Transform.translate(x, y, 0),
      Transform.rotate(Math.PI / 2, [1, 0, 0]),
      new Shape(cylinder({ radius: key.holeRadius, height: 3 * key.thickness, radialSegments: 48 }), {
        name: `drill ${i + 1}`,
        material: bore,
      }),
    ]),
  ),
);

/** The key's shapes, whose materials the "transparent key" checkbox makes see-through. */
const keyShapes = (): Shape[] =>
  [keyExhibit.solid, keyExhibit.plain].flatMap(function shapes(n: SceneNode): Shape[] {
    return n instanceof Shape ? [n] : n instanceof Group ? n.children.flatMap(shapes) : [];
  });

// A hammered block, a ball carved from its top corner (the slider moves it), drilled through.
const block = { centre: [3.6, 0.65, 0.2] as Vector3, size: 1.3 };
const ballPlace = new Transform();
const bumped = exhibit(
  'hammered block',
  [Transform.translate(...block.centre), Transform.rotate(-0.5, [0, 1, 0])],
  // The bump map is the block's own attribute: the carved faces, shaded by the ball and the drill, stay smooth glaze.
  leaf('block', [
    new Bumpmap({ normalMap: hammered(), strength: 1 }),
    new Shape(box({ size: block.size }), { name: 'block', material: terracotta }),
  ]),
  [
    leaf('carving ball', [
      ballPlace,
      new Shape(sphere({ radius: 0.6, widthSegments: 64, heightSegments: 32 }), {
        name: 'carving ball',
        material: glaze,
      }),
    ]),
    leaf('block drill', [
      Transform.rotate(Math.PI / 2, [0, 0, 1]),
      new Shape(cylinder({ radius: 0.22, height: 2, radialSegments: 48 }), { name: 'block drill', material: glaze }),
    ]),
  ],
);
const exhibits = [slabExhibit, keyExhibit, bumped];

// Two shadowing lights: a sun from behind on the left (its shadows fall towards the camera, onto open floor) and a spot from the right.
const sun = new DirectionalLight({
  name: 'sun',
  color: [1, 0.94, 0.84],
  intensity: 0.85,
  direction: [0.3, -1, 0.55],
  shadow: { technique: 'shadow-map', mapSize: 2048 },
});
const spot = new SpotLight({
  name: 'spot',
  color: [0.55, 0.7, 1],
  intensity: 22,
  position: [7.5, 4.5, 3.5],
  direction: [-3.9, -3.9, -3.3],
  angle: 0.55,
  penumbra: 0.3,
  range: 25,
  shadow: { technique: 'shadow-map', mapSize: 2048 },
});

// The sun comes from behind, so an unshadowed fill from the camera's side lights the faces it shows.
const fill = new DirectionalLight({
  name: 'front fill',
  color: [1, 0.97, 0.92],
  intensity: 0.4,
  direction: [-0.25, -0.45, -1],
});

const mirror = new PlanarMirror({ name: 'wall mirror', technique: 'stencil', brightness: 0.85 });
const mirrorAt = { centre: [0, 1.9, -2.6] as Vector3, width: 11, height: 3.2 };
const wall = new Group(
  [
    Transform.translate(...mirrorAt.centre),
    new Group([
      Transform.translate(0, 0, -0.07),
      new Shape(box({ width: mirrorAt.width + 0.3, height: mirrorAt.height + 0.3, depth: 0.1 }), {
        name: 'mirror frame',
        material: { diffuse: [0.18, 0.14, 0.12], specular: [0.2, 0.2, 0.2], shininess: 30 },
      }),
    ]),
    mirror,
    new Shape(plane({ width: mirrorAt.width, height: mirrorAt.height }), {
      name: 'wall mirror',
      material: { diffuse: [0.5, 0.55, 0.6], specular: [0.8, 0.8, 0.8], shininess: 120 },
    }),
  ],
  { name: 'wall mirror' },
);
const inMirror = new Mirrored({ mirror });
const floor = new Group(
  [
    Transform.rotate(-Math.PI / 2, [1, 0, 0]),
    new Shape(plane({ width: 18, height: 14 }), {
      name: 'floor',
      material: { diffuse: [0.7, 0.7, 0.72], specular: [0.05, 0.05, 0.05] },
    }),
  ],
  { name: 'floor' },
);

const shown = new Group(
  [new ShadowCasting({ light: sun }), new ShadowCasting({ light: spot }), ...exhibits.map((e) => e.holder)],
  { name: 'exhibits' },
);
// The floor is Mirrored too: the reflected exhibits stand on it.
const mirrored = new Group([inMirror, floor, shown], { name: 'mirrored' });
const scene = new Scene(
  [
    new AmbientLight({ name: 'fill', color: [0.6, 0.65, 0.8], intensity: 0.18 }),
    sun,
    spot,
    fill,
    new Shadowed({ light: sun }),
    new Shadowed({ light: spot }),
    wall,
    mirrored,
  ],
  { name: 'csg-scene', background: [0.07, 0.08, 0.1, 1] },
);

onToggle('csg', (on) => {
  for (const e of exhibits) {
    const [from, to] = on ? [e.plain, e.solid] : [e.solid, e.plain];
    if (e.holder.children.includes(from)) e.holder.remove(from);
    if (!e.holder.children.includes(to)) e.holder.add(to);
  }
});
// The plate and its drills' walls see-through, peeled layer by layer.
onToggle('transparent', (on) => {
  for (const shape of keyShapes()) shape.material!.alpha = on ? (shape.name === 'plate' ? 0.45 : 0.7) : 1;
});
onToggle('mirror', (on) => {
  // Without the attribute the glass is a grey plane, and Mirrored names a mirror that is not there: it goes too.
  if (on && !wall.children.includes(mirror)) {
    wall.insert(2, mirror);
    mirrored.insert(0, inMirror);
  }
  if (!on && wall.children.includes(mirror)) {
    wall.remove(mirror);
    mirrored.remove(inMirror);
  }
});
// The ball's centre moves along the block's diagonal: at 0 it would hollow the block, towards 1 it only nicks the corner.
onSlider('ball', (value) => {
  ballPlace.matrix = Transform.translate(value, value, value).matrix;
  (document.getElementById('ball-value') as HTMLOutputElement).value = value.toFixed(2);
});

const target: [number, number, number] = [0, 0.8, 0];
runEffectDemo({ scene, target, distance: 11 });
// Nearly frontal, looking a little down: the key's holes are seen through, the shadows lie on open floor.
const { orbit } = window.effectgraphDemo!;
orbit.azimuth = 0.18;
orbit.elevation = 0.36;

declare global {
  interface Window {
    /** This page's geometry, for tests: where the holes are, in world coordinates. */
    effectgraphCsgSceneDemo?: {
      /** Unit vector the sun's light travels along. */
      sunDirection: Vector3;
      slab: {
        centre: Vector3;
        width: number;
        height: number;
        depth: number;
        ballRadius: number;
        ballCentres: Vector3[];
      };
      key: {
        centre: Vector3;
        width: number;
        height: number;
        thickness: number;
        holeRadius: number;
        holes: [number, number][];
      };
      block: { centre: Vector3; size: number };
      /** The wall mirror's glass: centre (it faces +z), width and height. */
      mirror: { centre: Vector3; width: number; height: number };
    };
  }
}

const d = sun.direction;
const dl = Math.hypot(d[0], d[1], d[2]);
window.effectgraphCsgSceneDemo = {
  sunDirection: [d[0] / dl, d[1] / dl, d[2] / dl],
  slab: { ...slab, ballCentres },
  key: { ...key, holes: holeOffsets },
  block,
  mirror: mirrorAt,
};
