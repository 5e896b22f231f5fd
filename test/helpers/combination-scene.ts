/**
 * The subject of the combination matrix: a ball on a floor, and every effect of the
 * matrix as a declaration on it. A declaration can be varied for references: a shadow
 * effect's light without its shadow roles, mirrors as plain surfaces, the subject
 * opaque or fully clear, global effects left out, the CSG leaves drawn in id colours.
 */
import type { Attribute } from '../../src/scene/attribute.js';
import { PerspectiveCamera } from '../../src/scene/camera.js';
import { box, plane, sphere } from '../../src/scene/generators.js';
import { GreyscaleFilter, type GlobalEffect } from '../../src/scene/global-effects.js';
import { DepthOfField, MotionBlur, Stereo, Supersampling } from '../../src/scene/accumulation-effects.js';
import { Group } from '../../src/scene/group.js';
import { AmbientLight, DirectionalLight } from '../../src/scene/light.js';
import { Material } from '../../src/scene/material.js';
import { Mesh } from '../../src/scene/mesh.js';
import { EnvironmentMirror, Mirrored, PlanarMirror } from '../../src/scene/mirror.js';
import type { SceneNode } from '../../src/scene/node.js';
import { Scene } from '../../src/scene/scene.js';
import type { ShadowTechniqueName } from '../../src/scene/shadow-settings.js';
import { ShadowCasting, Shadowed } from '../../src/scene/shadow.js';
import { Shape } from '../../src/scene/shape.js';
import { Skeleton } from '../../src/scene/skeleton.js';
import { Silhouette } from '../../src/scene/silhouette.js';
import { Bumpmap, ToonShading } from '../../src/scene/surface-shading.js';
import { PBRShading } from '../../src/scene/pbr-shading.js';
import { EdgeEnhancement, GoochShading, HatchingShading } from '../../src/scene/npr-shading.js';
import { Halo } from '../../src/scene/halo.js';
import { TextureEdges } from '../../src/scene/texture-edges.js';
import { Alternative } from '../../src/scene/alternative.js';
import { CSGPrimitive, CSGSubtraction } from '../../src/scene/csg.js';
import { Texture } from '../../src/scene/texture.js';
import { Transform } from '../../src/scene/transform.js';
import { paletteColor } from './id-palette.js';

export type Vec3 = [number, number, number];

/** The camera every cell is seen with. */
export const matrixCamera = new PerspectiveCamera({
  fovY: 0.9,
  near: 0.1,
  far: 60,
  position: [2.4, 2.6, 5.5],
  target: [0, 0.8, 0],
});

/** How a reference varies a pair's declaration. */
export interface Variant {
  /** This shadow effect's light shines but casts no shadow (no ShadowCasting / Shadowed). */
  readonly unshadowed?: string;
  /** This shadow effect's light is left out (its lid stays). */
  readonly unlit?: string;
  /** Mirrors are plain surfaces (no mirror attribute, nothing Mirrored): all, or the planar ones only. */
  readonly plainMirrors?: boolean | 'planar';
  /** Shapes by name left out of the scene. */
  readonly hide?: readonly string[];
  /** The subject's alpha whatever the transparency effects declare (1: opaque, 0: clear glass). */
  readonly alpha?: number;
  /** Global effects left out. */
  readonly noGlobalEffects?: boolean;
  /** The time (in frames) the subject is posed at, as MotionBlur's sub-frames pose it; default 0. */
  readonly time?: number;
}

/** Where the subject's centre is at time `t` (frames): it slides along +x, 0.4 units per frame. */
export const subjectAt = (t: number): Vec3 => [0.4 * t, 0.9, 0];

/** What effects put into the test scene. */
export interface Declaration {
  readonly variant: Variant;
  /** Attributes before the subject (the ball), outermost first. */
  readonly subject: Attribute[];
  /** Extra nodes: lights, mirrors, casters. */
  readonly nodes: SceneNode[];
  /** Attributes before the floor. */
  readonly floor: Attribute[];
  /** Placed first in the scene: Mirrored attributes, so everything after appears in the mirror. */
  readonly head: Attribute[];
  alpha: number;
  readonly effects: GlobalEffect[];
  /** The scene's transparency technique. */
  transparency: 'sorted' | 'depth-peeling';
  /** Build the subject as a CSG solid: the ball with a box carved out of it. */
  csg: boolean;
  /** The subject's alpha comes from an Alternative, not its material. */
  alternative: boolean;
  /** The subject's transform, which a MotionBlur poses (set by sceneOf once the subject is built). */
  place?: Transform;
}

/** Which reference checks an effect's contribution. */
export type Family = 'surface' | 'highlighting' | 'transparency' | 'shadow' | 'mirror' | 'global' | 'csg';

/** A planar mirror's plane, for the reflected camera. */
export interface MirrorPlane {
  readonly kind: 'planar';
  readonly point: Vec3;
  readonly normal: Vec3;
}

/** An environment mirror's centre, where its cube is taken. */
export interface MirrorCentre {
  readonly kind: 'environment';
  readonly centre: Vec3;
}

/** One effect of the matrix: its row, what it declares, and how errors name it. */
export interface Effect {
  readonly name: string;
  readonly category:
    | 'PR surface'
    | 'NPR surface'
    | 'highlighting'
    | 'transparency'
    | 'shadows'
    | 'reflection'
    | 'post-processing'
    | 'CSG';
  readonly family: Family;
  readonly declare: (d: Declaration) => void;
  /** Matches this effect in an error message or an explain() note. */
  readonly named: RegExp;
  /** Shapes the effect adds (lids, mirror surfaces): they occlude, so other effects' references leave them out. */
  readonly shapes: readonly string[];
  /** A shadow effect's light direction. */
  readonly light?: Vec3;
  /** A shadow effect's technique (soft shadows have a penumbra). */
  readonly technique?: ShadowTechniqueName;
  /** A mirror's geometry and the shape that shows the reflection. */
  readonly mirror?: (MirrorPlane | MirrorCentre) & { readonly shape: string };
}

function normalMap(period = 4, tilt = 0.6): Texture {
  const n = 16;
  const data = new Uint8Array(n * n * 4);
  for (let j = 0; j < n; j++)
    for (let i = 0; i < n; i++) {
      const x = tilt * Math.sin((2 * Math.PI * i) / period),
        y = tilt * Math.cos((2 * Math.PI * j) / period);
      const l = Math.hypot(x, y, 1);
      data.set(
        [Math.round((x / l + 1) * 127.5), Math.round((y / l + 1) * 127.5), Math.round((1 / l + 1) * 127.5), 255],
        4 * (j * n + i),
      );
    }
  return new Texture({ width: n, height: n, data }, { colorSpace: 'linear' });
}

/** A shadow-casting light of its own per shadow effect, so shadows combine for different lights, with a lid over the ball. */
function shadowEffect(name: string, technique: ShadowTechniqueName, direction: Vec3): Effect {
  return {
    name,
    category: 'shadows',
    family: 'shadow',
    named: /ShadowVolume|shadow volume|Shadow|shadow/,
    shapes: [`${name} lid`],
    light: direction,
    technique,
    declare: (d) => {
      const light = new DirectionalLight({ name, direction, intensity: 0.8, shadow: { technique, mapSize: 512 } });
      const lit = d.variant.unlit !== name;
      const casts = lit && d.variant.unshadowed !== name;
      d.nodes.push(
        ...(lit ? [light] : []),
        new Group([
          Transform.translate(-direction[0] * 0.9, 2.1, -direction[2] * 0.9),
          ...(casts ? [new ShadowCasting({ light })] : []),
          new Shape(box({ width: 0.6, height: 0.08, depth: 0.6 }), {
            name: `${name} lid`,
            attributes: [new Material({ diffuse: [0.2, 0.2, 0.2] })],
          }),
        ]),
      );
      if (!casts) return;
      d.subject.push(new ShadowCasting({ light }), new Shadowed({ light }));
      d.floor.push(new Shadowed({ light }));
    },
  };
}

function planarMirror(
  name: string,
  technique: 'stencil' | 'texture',
  wall: string,
  point: Vec3,
  normal: Vec3,
  turn: number,
): Effect {
  return {
    name,
    category: 'reflection',
    family: 'mirror',
    named: /PlanarMirror|mirror/,
    shapes: [wall],
    mirror: { kind: 'planar', point, normal, shape: wall },
    declare: (d) => {
      const mirror = new PlanarMirror({ name: `${name} surface`, technique, brightness: 1 });
      const plain = d.variant.plainMirrors !== undefined && d.variant.plainMirrors !== false;
      if (!plain) d.head.push(new Mirrored({ mirror }));
      d.nodes.push(
        new Group([
          Transform.translate(...point),
          Transform.rotate(turn, [0, 1, 0]),
          ...(plain ? [] : [mirror]),
          new Shape(plane({ width: 4.4, height: 3 }), {
            name: wall,
            attributes: [new Material({ diffuse: [0.1, 0.1, 0.1] })],
          }),
        ]),
      );
    },
  };
}

const chromeCentre: Vec3 = [1.3, 0.5, 1.1];

function environmentMirror(name: string, ball: string, centre: Vec3): Effect {
  return {
    name,
    category: 'reflection',
    family: 'mirror',
    named: /EnvironmentMirror|mirror/,
    shapes: [ball],
    mirror: { kind: 'environment', centre, shape: ball },
    declare: (d) => {
      const mirror = new EnvironmentMirror({ name: `${name} surface`, size: 128, brightness: 1 });
      const plain = d.variant.plainMirrors === true;
      if (!plain) d.head.push(new Mirrored({ mirror }));
      d.nodes.push(
        new Group([
          Transform.translate(...centre),
          ...(plain ? [] : [mirror]),
          new Shape(sphere({ radius: 0.5, widthSegments: 48, heightSegments: 24 }), {
            name: ball,
            attributes: [new Material({ diffuse: [0.1, 0.1, 0.1] })],
          }),
        ]),
      );
    },
  };
}

/**
 * The diagonal of the matrix: a second effect of the same kind for another light or in
 * another place (two shadow maps for two lights, two stencil mirrors, two chrome balls).
 */
export const twins: Readonly<Record<string, Effect>> = {
  'shadow map': shadowEffect('second shadow map', 'shadow-map', [-0.8, -1, -0.5]),
  'shadow volume': shadowEffect('second shadow volume', 'shadow-volume', [0.7, -1, -0.6]),
  'soft shadow map': shadowEffect('second soft shadow map', 'soft-shadow-map', [0.6, -0.9, 0.5]),
  'stencil mirror': planarMirror(
    'second stencil mirror',
    'stencil',
    'left wall',
    [-2.2, 1.5, 0],
    [1, 0, 0],
    Math.PI / 2,
  ),
  'texture mirror': planarMirror('second texture mirror', 'texture', 'far wall', [0, 1.5, -2.2], [0, 0, 1], 0),
  'environment mirror': environmentMirror('second environment mirror', 'second chrome ball', [-1.2, 0.5, 1.3]),
  // Bump × bump for different lights: a fill light of its own, bumped by another map inside the first Bumpmap.
  Bumpmap: {
    name: 'Bumpmap for the fill light',
    category: 'PR surface',
    family: 'surface',
    named: /Bumpmap/,
    shapes: [],
    declare: (d) => {
      const fill = new DirectionalLight({ name: 'fill', direction: [0.8, -0.4, -0.5], intensity: 0.35 });
      if (d.variant.unlit !== 'Bumpmap for the fill light') d.nodes.push(fill);
      d.subject.push(new Bumpmap({ name: 'fill bumps', normalMap: normalMap(8 / 3, 0.8), lights: [fill] }));
    },
  },
  DepthOfField: {
    name: 'second DepthOfField',
    category: 'post-processing',
    family: 'global',
    named: /DepthOfField/,
    shapes: [],
    declare: (d) => {
      d.effects.push(new DepthOfField({ name: 'second lens', aperture: 0.3, focusDistance: 4, samples: 4 }));
    },
  },
};

/** Every effect of the matrix, in the order of its rows. */
export const effects: readonly Effect[] = [
  {
    name: 'Bumpmap',
    category: 'PR surface',
    family: 'surface',
    named: /Bumpmap/,
    shapes: [],
    declare: (d) => {
      d.subject.push(new Bumpmap({ name: 'bumps', normalMap: normalMap() }));
    },
  },
  {
    name: 'PBRShading',
    category: 'PR surface',
    family: 'surface',
    named: /PBRShading|PBR/,
    shapes: [],
    declare: (d) => {
      d.subject.push(new PBRShading({ name: 'plastic', metallic: 0.2, roughness: 0.45 }));
    },
  },
  {
    name: 'ToonShading',
    category: 'NPR surface',
    family: 'surface',
    named: /ToonShading|NPR/,
    shapes: [],
    declare: (d) => {
      d.subject.push(new ToonShading({ name: 'toon', bands: 3 }));
    },
  },
  {
    name: 'GoochShading',
    category: 'NPR surface',
    family: 'surface',
    named: /GoochShading|NPR/,
    shapes: [],
    declare: (d) => {
      d.subject.push(new GoochShading({ name: 'gooch' }));
    },
  },
  {
    name: 'HatchingShading',
    category: 'NPR surface',
    family: 'surface',
    named: /HatchingShading|NPR/,
    shapes: [],
    declare: (d) => {
      d.subject.push(new HatchingShading({ name: 'hatching', spacing: 4 }));
    },
  },
  {
    name: 'EdgeEnhancement',
    category: 'NPR surface',
    family: 'surface',
    named: /EdgeEnhancement/,
    shapes: [],
    declare: (d) => {
      d.subject.push(new EdgeEnhancement({ name: 'edges', width: 2 }));
    },
  },
  {
    name: 'Silhouette',
    category: 'highlighting',
    family: 'highlighting',
    named: /Silhouette/,
    shapes: [],
    declare: (d) => {
      d.subject.push(new Silhouette({ name: 'outline', color: [0.1, 1, 0.2], width: 3 }));
    },
  },
  {
    name: 'Halo',
    category: 'highlighting',
    family: 'highlighting',
    named: /Halo/,
    shapes: [],
    declare: (d) => {
      d.subject.push(new Halo({ name: 'glow', color: [1, 0.2, 0.9], width: 10, opacity: 0.8 }));
    },
  },
  {
    name: 'TextureEdges',
    category: 'highlighting',
    family: 'highlighting',
    named: /TextureEdges/,
    shapes: [],
    declare: (d) => {
      d.subject.push(new TextureEdges({ name: 'strokes', stroke: 'ink', color: [0.1, 0.1, 0.9], width: 3 }));
    },
  },
  {
    name: 'sorted transparency',
    category: 'transparency',
    family: 'transparency',
    named: /alpha|Transparency/,
    shapes: [],
    declare: (d) => {
      d.alpha = 0.5;
    },
  },
  {
    name: 'depth peeling',
    category: 'transparency',
    family: 'transparency',
    named: /alpha|DepthPeeling|transparen/,
    shapes: [],
    declare: (d) => {
      d.alpha = 0.5;
      d.transparency = 'depth-peeling';
    },
  },
  {
    name: 'Alternative',
    category: 'transparency',
    family: 'transparency',
    named: /Alternative/,
    shapes: [],
    declare: (d) => {
      // An Alternative's alpha replaces the material's: the opaque variant leaves it out, the clear one makes it 0.
      d.alternative = true;
      if (d.variant.alpha !== 1)
        d.subject.push(new Alternative({ name: 'design', id: 'design', alpha: d.variant.alpha ?? 0.5 }));
    },
  },
  // Each light's shadow falls where a view shows it: towards the back mirror, the side mirror, the camera.
  shadowEffect('shadow map', 'shadow-map', [0.3, -0.7, -1]),
  shadowEffect('shadow volume', 'shadow-volume', [-0.9, -1, 0.4]),
  shadowEffect('soft shadow map', 'soft-shadow-map', [-0.7, -0.8, 0.6]),
  planarMirror('stencil mirror', 'stencil', 'back wall', [0, 1.5, -2.2], [0, 0, 1], 0),
  planarMirror('texture mirror', 'texture', 'side wall', [-2.2, 1.5, 0], [1, 0, 0], Math.PI / 2),
  environmentMirror('environment mirror', 'chrome ball', chromeCentre),
  // Accumulated over the lens, focused on the subject: the floor's near and far parts blur.
  {
    name: 'DepthOfField',
    category: 'post-processing',
    family: 'global',
    named: /DepthOfField/,
    shapes: [],
    declare: (d) => {
      d.effects.push(new DepthOfField({ name: 'lens', aperture: 0.5, focusDistance: 6.2, samples: 4 }));
    },
  },
  // Two eyes converging in front of the subject, one anaglyph image: the subject and its shadow are doubled.
  {
    name: 'Stereo',
    category: 'post-processing',
    family: 'global',
    named: /Stereo/,
    shapes: [],
    declare: (d) => {
      d.effects.push(new Stereo({ name: 'eyes', eyeSeparation: 0.8, convergence: 4 }));
    },
  },
  // Four sub-pixel offsets averaged: every edge is smoothed.
  {
    name: 'Supersampling',
    category: 'post-processing',
    family: 'global',
    named: /Supersampling/,
    shapes: [],
    declare: (d) => {
      d.effects.push(new Supersampling({ name: 'smooth', samples: 4 }));
    },
  },
  // Four times over the open half of the frame, the subject sliding along +x: it is smeared.
  {
    name: 'MotionBlur',
    category: 'post-processing',
    family: 'global',
    named: /MotionBlur/,
    shapes: [],
    declare: (d) => {
      d.effects.push(
        new MotionBlur({
          name: 'shutter',
          samples: 4,
          shutter: 0.5,
          at: (t) => {
            d.place!.matrix = Transform.translate(...subjectAt(t)).matrix;
          },
        }),
      );
    },
  },
  {
    name: 'GreyscaleFilter',
    category: 'post-processing',
    family: 'global',
    named: /Greyscale/,
    shapes: [],
    declare: (d) => {
      d.effects.push(new GreyscaleFilter());
    },
  },
  {
    name: 'CSG',
    category: 'CSG',
    family: 'csg',
    named: /CSG/,
    shapes: [],
    declare: (d) => {
      d.csg = true;
    },
  },
];

/** The CSG leaves' id colours (id 0: the ball, 1: the carved box). */
export const csgIdColor = (id: number): Vec3 => paletteColor(id + 1).map((v) => v / 255) as Vec3;

/** The scene of the effects `chosen`, varied by `variant`; with `csgIds` the CSG leaves are unlit id colours. */
export function sceneOf(chosen: readonly Effect[], variant: Variant = {}, csgIds = false): Scene {
  const d: Declaration = {
    variant,
    subject: [],
    nodes: [],
    floor: [],
    head: [],
    alpha: 1,
    effects: [],
    transparency: 'sorted',
    csg: false,
    alternative: false,
  };
  for (const e of chosen) e.declare(d);
  const alpha = d.alternative ? 1 : (variant.alpha ?? d.alpha);
  const material = (id: number) =>
    csgIds
      ? new Material({ diffuse: [0, 0, 0], specular: [0, 0, 0], emissive: csgIdColor(id), alpha })
      : new Material({ name: 'paint', diffuse: [0.9, 0.45, 0.15], specular: [0.3, 0.3, 0.3], shininess: 24, alpha });
  const ball = new Shape(sphere({ radius: 0.7, widthSegments: 32, heightSegments: 16 }), {
    name: 'subject',
    attributes: [material(0)],
  });
  const subject: SceneNode = d.csg
    ? new CSGSubtraction(
        new CSGPrimitive([ball], { name: 'subject solid' }),
        new CSGPrimitive([
          Transform.translate(0.45, 0.45, 0.45),
          new Shape(box({ size: 0.9 }), { name: 'carved', attributes: [material(1)] }),
        ]),
        { name: 'carved ball' },
      )
    : ball;
  const place = Transform.translate(...subjectAt(variant.time ?? 0));
  d.place = place;
  const hidden = new Set(variant.hide ?? []);
  const visible = (node: SceneNode): boolean =>
    !(node instanceof Shape && hidden.has(node.name)) &&
    !(node instanceof Group && node.children.some((c) => c instanceof Shape && hidden.has(c.name)));
  return new Scene(
    [
      ...d.head,
      new AmbientLight({ intensity: 0.15 }),
      new DirectionalLight({ name: 'key', direction: [-0.3, -1, -0.6], intensity: 0.6 }),
      ...d.nodes.filter(visible),
      // The floor ends at the planar mirrors' planes, so nothing stands behind a mirror.
      new Group([
        ...d.floor,
        Transform.translate(1.4, 0, 1.4),
        Transform.rotate(-Math.PI / 2, [1, 0, 0]),
        new Shape(plane({ width: 7.2, height: 7.2 }), {
          name: 'floor',
          attributes: [new Material({ diffuse: [0.7, 0.7, 0.7] })],
        }),
      ]),
      ...(hidden.has('subject') ? [] : [new Group([place, ...d.subject, subject])]),
    ],
    {
      background: [0.15, 0.2, 0.3, 1],
      effects: variant.noGlobalEffects ? [] : d.effects,
      transparency: { technique: d.transparency },
    },
  );
}

/** The shape named 'subject' in a scene made by `sceneOf`. */
export function subjectOf(scene: Scene): Shape {
  const pending: unknown[] = [...scene.children];
  while (pending.length > 0) {
    const node = pending.pop();
    if (node instanceof Shape && node.name === 'subject') return node;
    if (node instanceof Group) pending.push(...node.children);
  }
  throw new Error('no subject');
}

/** The matrix's ball, skinned to two joints: the upper half follows the second, posed bent and shifted. */
export function skinnedBall(radius = 0.7, widthSegments = 32): { mesh: Mesh; skeleton: Skeleton } {
  const ball = sphere({ radius, widthSegments, heightSegments: widthSegments / 2 });
  const joints: number[] = [];
  const weights: number[] = [];
  for (let v = 0; v < ball.vertexCount; v++) {
    const t = Math.min(1, Math.max(0, (ball.positions[3 * v + 1]! + 0.3) / 0.6));
    const w = t * t * (3 - 2 * t);
    joints.push(0, 1, 0, 0);
    weights.push(1 - w, w, 0, 0);
  }
  const mesh = new Mesh({
    name: 'skinned ball',
    positions: ball.positions,
    normals: ball.normals!,
    uvs: ball.uvs!,
    indices: ball.indices!,
    skin: { joints, weights },
  });
  const pose = Transform.compose({ translation: [0.3, 0.1, 0.15], rotation: [0.3, 0.2, 0, 0.93] });
  const skeleton = new Skeleton({ name: 'ball', joints: [new Transform(), pose], parents: [-1, 0] });
  return { mesh, skeleton };
}
