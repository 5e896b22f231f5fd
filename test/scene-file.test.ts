import { test } from 'node:test';
import assert from 'node:assert/strict';
import {
  AmbientLight,
  DirectionalLight,
  type GreyscaleFilter,
  Mirrored,
  PlanarMirror,
  ShadowCasting,
  Shadowed,
  Group,
  Material,
  Mesh,
  Halo,
  Highlight,
  HighlightStyles,
  TextureEdges,
  Silhouette,
  ToonShading,
  GoochShading,
  HatchingShading,
  EdgeEnhancement,
  PerspectiveCamera,
  PointLight,
  SpotLight,
  box,
  SceneFileError,
  Shape,
  Switch,
  Texture,
  type Transform,
  loadScene,
  saveScene,
  type JsonObject,
} from '../src/scene/index.js';
import { inspect } from '../src/techniques/core/inspection.js';

function fails(json: unknown, message: string): void {
  assert.throws(
    () => loadScene(json),
    (error: unknown) => {
      assert.ok(error instanceof SceneFileError, `not a SceneFileError: ${String(error)}`);
      assert.equal(error.message, message);
      assert.equal(error.path, message.slice(0, message.indexOf(': ')));
      return true;
    },
  );
}

const cube = { type: 'shape', geometry: { type: 'box' } };

test('a wrong material value is reported with its JSON path', () => {
  fails(
    {
      children: [
        { type: 'group' },
        { type: 'transform', translate: [0, 1, 0] },
        cube,
        { type: 'shape', geometry: { type: 'sphere' }, material: { alpha: 'x' } },
      ],
    },
    'scene.children[3].material.alpha: expected number in [0,1], got "x"',
  );
});

test('values deep inside are reported with their path', () => {
  fails(
    { children: [{ type: 'group', children: [{ type: 'directional-light', color: [1, 2, 0] }] }] },
    'scene.children[0].children[0].color: expected sRGB colour [r, g, b] with components in [0,1], got [1, 2, 0]',
  );
  fails(
    { children: [{ type: 'shape', geometry: { type: 'sphere', radius: -2 } }] },
    'scene.children[0].geometry.radius: expected positive finite number, got -2',
  );
  fails(
    { children: [{ type: 'transform', rotate: { angle: 1, axis: [0, 0, 0] } }] },
    'scene.children[0].rotate.axis: expected non-zero [x, y, z] of finite numbers, got [0, 0, 0]',
  );
  fails({ camera: { type: 'perspective', near: 0 } }, 'scene.camera.near: expected positive finite number, got 0');
  fails(
    { children: [{ type: 'shape', geometry: { type: 'mesh', positions: [0, 0, 0, 1, 0, 0, 0, 'a', 0] } }] },
    'scene.children[0].geometry.positions[7]: expected finite number, got "a"',
  );
  fails(
    {
      children: [
        {
          type: 'shape',
          geometry: { type: 'mesh', name: 'tri', positions: [0, 0, 0, 1, 0, 0, 0, 1, 0], indices: [0, 1, 5] },
        },
      ],
    },
    'scene.children[0].geometry: mesh "tri": index 2 is 5, out of range for 3 vertices',
  );
  fails(
    { children: [{ type: 'texture', width: 1, height: 1, data: [0, 0, 0, 256] }] },
    'scene.children[0].data[3]: expected integer in [0,255], got 256',
  );
  fails(
    { children: [{ type: 'switch', active: 3, children: [cube] }] },
    'scene.children[0].active: expected integer in [-1,0], got 3',
  );
});

test('an unknown type lists the known ones', () => {
  fails(
    { children: [{ type: 'lite' }] },
    'scene.children[0].type: unknown node type "lite"; known types: group, switch, transform, shape, material, texture, ambient-light, environment-light, directional-light, point-light, spot-light, silhouette, halo, texture-edges, highlight, toon-shading, gooch-shading, hatching-shading, edge-enhancement, bumpmap, pbr-shading, csg-union, csg-intersection, csg-subtraction, csg-primitive, csg-partial-product, csg-complement, shadow-casting, shadowed, planar-mirror, environment-mirror, mirrored, alternative, use',
  );
  fails(
    { children: [{ type: 'shape', geometry: { type: 'teapot' } }] },
    'scene.children[0].geometry.type: unknown geometry type "teapot"; known types: box, sphere, cylinder, cone, torus, plane, mesh',
  );
  fails(
    { children: [{ name: 'no type' }] },
    'scene.children[0].type: missing; known types: group, switch, transform, shape, material, texture, ambient-light, environment-light, directional-light, point-light, spot-light, silhouette, halo, texture-edges, highlight, toon-shading, gooch-shading, hatching-shading, edge-enhancement, bumpmap, pbr-shading, csg-union, csg-intersection, csg-subtraction, csg-primitive, csg-partial-product, csg-complement, shadow-casting, shadowed, planar-mirror, environment-mirror, mirrored, alternative, use',
  );
});

test('an unknown key is an error naming the key', () => {
  fails(
    { children: [{ type: 'material', difuse: [1, 0, 0] }] },
    'scene.children[0].difuse: unknown key; expected one of type, id, name, diffuse, specular, shininess, emissive, alpha, doubleSided',
  );
  fails(
    { backgroud: [0, 0, 0, 1] },
    'scene.backgroud: unknown key; expected one of $schema, name, background, camera, effects, transparency, children, highlightStyles, skeletons, animations',
  );
  fails(
    { children: [{ type: 'transform', matrix: new Array(16).fill(0), scale: 2 }] },
    'scene.children[0].matrix: cannot be combined with "scale"; give either a matrix or translate/rotate/scale',
  );
});

test('use shares a subgraph (a DAG) and beacons resolve, also forwards', () => {
  const { scene } = loadScene({
    children: [
      { type: 'directional-light', name: 'sun', beacon: 'pivot', direction: [0, 0, -1] },
      { type: 'group', id: 'lamp', children: [{ type: 'material', id: 'red', diffuse: [1, 0, 0] }, cube] },
      { type: 'transform', id: 'pivot', rotate: { angle: Math.PI / 2, axis: [0, 1, 0] } },
      { type: 'use', ref: 'lamp' },
      { type: 'shape', geometry: { type: 'cone' }, attributes: [{ type: 'use', ref: 'red' }] },
    ],
  });
  const [sun, lamp, pivot, again, coneShape] = scene.children;
  assert.equal(again, lamp);
  assert.ok(sun instanceof DirectionalLight && sun.beacon === pivot);
  assert.ok(coneShape instanceof Shape && lamp instanceof Group && coneShape.attributes[0] === lamp.children[0]);
  const light = inspect(scene).lights[0]!;
  assert.ok(Math.abs(light.worldDirection![0] + 1) < 1e-6, `direction ${Array.from(light.worldDirection!)}`);
});

test('bad references are reported', () => {
  fails(
    { children: [{ type: 'use', ref: 'nothing' }] },
    'scene.children[0].ref: no node has id "nothing"; ids in this file: none',
  );
  fails(
    { children: [{ type: 'group', id: 'g', children: [{ type: 'use', ref: 'g' }] }] },
    'scene.children[0].children[0].ref: "g" (scene.children[0]) contains this reference, so using it here would create a cycle',
  );
  fails(
    {
      children: [
        { type: 'group', id: 'g' },
        { type: 'group', id: 'g' },
      ],
    },
    'scene.children[1].id: duplicate id "g" (first used at scene.children[0])',
  );
  fails(
    { children: [{ type: 'point-light', beacon: 'missing' }] },
    'scene.children[0].beacon: no node has id "missing"; ids in this file: none',
  );
});

test('save then load gives an equivalent scene', () => {
  const json: JsonObject = {
    name: 'demo',
    background: [0.1, 0.2, 0.3, 1],
    camera: {
      type: 'perspective',
      fovY: 0.8,
      near: 0.5,
      far: 50,
      position: [0, 2, 8],
      target: [0, 0, 0],
      up: [0, 1, 0],
    },
    effects: [{ type: 'greyscale', amount: 0.5 }, { type: 'sepia' }],
    children: [
      { type: 'ambient-light', color: [0.2, 0.2, 0.2], intensity: 0.5 },
      { type: 'silhouette', color: [1, 0.5, 0], width: 4 },
      { type: 'toon-shading', bands: 4 },
      {
        type: 'spot-light',
        name: 'spot',
        position: [0, 5, 0],
        direction: [0, -1, 0],
        angle: 0.4,
        penumbra: 0.3,
        range: 20,
        beacon: 'arm',
      },
      {
        type: 'texture',
        width: 1,
        height: 2,
        data: [255, 0, 0, 255, 0, 255, 0, 255],
        wrap: 'clamp',
        colorSpace: 'linear',
      },
      {
        type: 'group',
        id: 'arm',
        children: [
          { type: 'transform', translate: [1, 2, 3], rotate: { angle: 0.5, axis: [1, 0, 0] }, scale: 2 },
          {
            type: 'shape',
            name: 'ball',
            geometry: { type: 'sphere', radius: 0.7, widthSegments: 10 },
            material: { alpha: 0.5, diffuse: [1, 0, 0] },
          },
        ],
      },
      {
        type: 'switch',
        active: 1,
        children: [
          { type: 'use', ref: 'arm' },
          { type: 'shape', geometry: { type: 'plane', width: 3 } },
        ],
      },
      {
        type: 'shape',
        geometry: { type: 'mesh', name: 'tri', positions: [0, 0, 0, 1, 0, 0, 0, 1, 0], indices: [0, 1, 2] },
      },
    ],
  };
  const first = loadScene(json);
  const saved = saveScene(first.scene, first.camera);
  const second = loadScene(JSON.parse(JSON.stringify(saved)));
  assert.deepEqual(saveScene(second.scene, second.camera), saved, 'save is a fixpoint after one round');

  const s = second.scene;
  assert.equal(s.name, 'demo');
  assert.deepEqual(s.background, [0.1, 0.2, 0.3, 1]);
  assert.ok(second.camera instanceof PerspectiveCamera && second.camera.fovY === 0.8 && second.camera.far === 50);
  assert.deepEqual(
    s.effects.map((e) => [e.kind, (e as GreyscaleFilter).amount]),
    [
      ['GreyscaleFilter', 0.5],
      ['SepiaFilter', 1],
    ],
  );
  const [, silhouette, toon, spot, texture, arm, sw, tri] = s.children;
  assert.ok(silhouette instanceof Silhouette && silhouette.width === 4);
  assert.ok(toon instanceof ToonShading && toon.bands === 4);
  assert.ok(
    texture instanceof Texture && texture.wrap === 'clamp' && texture.colorSpace === 'linear' && texture.height === 2,
  );
  assert.ok(sw instanceof Switch && sw.active === 1 && sw.children[0] === arm, 'shared subgraph stays shared');
  assert.ok(spot instanceof DirectionalLight === false && (spot as { beacon?: unknown }).beacon === arm);
  const ball = (arm as Group).children[1] as Shape;
  assert.equal(ball.material?.alpha, 0.5);
  assert.deepEqual(ball.geometry.generator, {
    type: 'sphere',
    options: { radius: 0.7, widthSegments: 10, heightSegments: 16 },
  });
  const t1 = ((first.scene.children[5] as Group).children[0] as Transform).matrix;
  const t2 = ((arm as Group).children[0] as Transform).matrix;
  assert.deepEqual(Array.from(t2), Array.from(t1));
  assert.equal((tri as Shape).geometry.triangleCount, 1);
  assert.ok(
    first.scene.children[5] instanceof Group &&
      (first.scene.children[5].children[1] as Shape).material instanceof Material,
  );
});

test('NPR surface shadings save and load with every option', () => {
  const json: JsonObject = {
    children: [
      { type: 'gooch-shading', name: 'tones', warm: [0.7, 0.6, 0.1], cool: [0.1, 0.2, 0.7], alpha: 0.3, beta: 0.5 },
      { type: 'hatching-shading', ink: [0.1, 0, 0.2], paper: [1, 0.9, 0.8], spacing: 9 },
      { type: 'edge-enhancement', color: [0.2, 0.1, 0], width: 3, depthThreshold: 0.05, normalThreshold: 25 },
      { type: 'shape', geometry: { type: 'box' } },
    ],
  };
  const first = loadScene(json);
  const saved = saveScene(first.scene);
  assert.deepEqual(saveScene(loadScene(JSON.parse(JSON.stringify(saved))).scene), saved, 'save is a fixpoint');
  const [gooch, hatching, edges] = loadScene(saved).scene.children;
  assert.ok(gooch instanceof GoochShading && gooch.name === 'tones');
  assert.deepEqual([gooch.warm, gooch.cool, gooch.alpha, gooch.beta], [[0.7, 0.6, 0.1], [0.1, 0.2, 0.7], 0.3, 0.5]);
  assert.ok(hatching instanceof HatchingShading);
  assert.deepEqual([hatching.ink, hatching.paper, hatching.spacing], [[0.1, 0, 0.2], [1, 0.9, 0.8], 9]);
  assert.ok(edges instanceof EdgeEnhancement);
  assert.deepEqual(
    [edges.color, edges.width, edges.depthThreshold, edges.normalThreshold],
    [[0.2, 0.1, 0], 3, 0.05, 25],
  );

  fails(
    { children: [{ type: 'edge-enhancement', width: 7 }] },
    'scene.children[0].width: expected integer in [1,4], got 7',
  );
  fails(
    { children: [{ type: 'gooch-shading', alpha: 2 }] },
    'scene.children[0].alpha: expected number in [0,1], got 2',
  );
  fails(
    { children: [{ type: 'hatching-shading', density: 3 }] },
    'scene.children[0].density: unknown key; expected one of type, id, name, ink, paper, spacing',
  );
});

test('constructors refuse unknown options with a hint instead of silently using defaults', () => {
  const cases: Array<[() => unknown, RegExp]> = [
    [
      () => new Material({ color: [1, 0, 0] } as never),
      /Material #\d+\.color: is not an option; the base colour is "diffuse"/,
    ],
    [() => new Material({ opacity: 0.5 } as never), /opacity: is not an option; use "alpha"/],
    [
      () => new DirectionalLight({ position: [0, 5, 0] } as never),
      /DirectionalLight #\d+\.position: is not an option; a directional light has no position/,
    ],
    [() => new PointLight({ distance: 4 } as never), /PointLight #\d+\.distance: is not an option; use "range"/],
    [() => new SpotLight({ anlge: 0.3 } as never), /SpotLight #\d+\.anlge: is not an option \(known: .*angle/],
    [() => new Shape(box(), { materal: {} } as never), /Shape #\d+\.materal: is not an option/],
    [() => new Mesh(box() as never), /new Mesh\(\) takes vertex data, not a Mesh/],
  ];
  for (const [make, message] of cases) assert.throws(make, message);
});

test('an unknown global effect names its path and the known types', () => {
  assert.throws(
    () => loadScene({ effects: [{ type: 'bokeh' }] }),
    (e: Error) =>
      e instanceof SceneFileError &&
      e.message ===
        'scene.effects[0].type: unknown global effect "bokeh"; known types: greyscale, sepia, depth-of-field, supersampling, stereo, motion-blur, blur, sharpen, depth-edges, tone-mapping',
  );
});

test('shadow roles name their light by id; the light keeps its shadow settings through save and load', () => {
  const json = {
    children: [
      { type: 'shadow-casting', light: 'sun' },
      {
        type: 'directional-light',
        id: 'sun',
        direction: [0, -1, 0],
        shadow: { technique: 'shadow-map', mapSize: 1024, filterTaps: 4 },
      },
      { type: 'shape', geometry: { type: 'box' }, attributes: [{ type: 'shadowed', light: 'sun' }] },
    ],
  };
  const { scene } = loadScene(json);
  const [casting, sun, shape] = scene.children;
  assert.ok(casting instanceof ShadowCasting && sun instanceof DirectionalLight && casting.light === sun);
  assert.deepEqual(
    { ...sun.shadow },
    { technique: 'shadow-map', mapSize: 1024, filterTaps: 4, slopeBias: 1.5, normalBias: 1, lightSize: 0.1 },
  );
  const receiver = (shape as Shape).attributes[0];
  assert.ok(receiver instanceof Shadowed && receiver.light === sun);
  const saved = saveScene(scene);
  assert.deepEqual(saveScene(loadScene(saved).scene), saved);

  fails(
    { children: [{ type: 'shadowed' }] },
    'scene.children[0].light: missing; give the id of the light whose shadow is meant',
  );
  fails(
    {
      children: [
        { type: 'group', id: 'g', name: 'g' },
        { type: 'shadowed', light: 'g' },
      ],
    },
    'scene.children[1].light: expected a directional, point or spot light, got Group "g"',
  );
  fails(
    { children: [{ type: 'point-light', shadow: { size: 512 } }] },
    'scene.children[0].shadow.size: is not an option; use "mapSize" (texels per side) (known: technique, mapSize, filterTaps, slopeBias, normalBias, lightSize)',
  );
  fails(
    { children: [{ type: 'point-light', shadow: { mapSize: 1000 } }] },
    'scene.children[0].shadow.mapSize: expected a power of two in [256,8192], got 1000',
  );
  assert.throws(
    () => new Shadowed({ light: new AmbientLight() as never }),
    /Shadowed #\d+\.light: expected a directional, point or spot light \(ambient light casts no shadow\), got "AmbientLight #\d+"/,
  );
});

test('mirrored names its planar mirror by id, and both survive save and load', () => {
  const json = {
    children: [
      { type: 'mirrored', mirror: 'wall' },
      { type: 'shape', geometry: { type: 'box' } },
      { type: 'planar-mirror', id: 'wall', brightness: 0.7, background: [0, 0, 0.2, 1] },
      { type: 'shape', geometry: { type: 'plane' } },
      { type: 'mirrored', mirror: 'chrome' },
      { type: 'environment-mirror', id: 'chrome', size: 128 },
      { type: 'shape', geometry: { type: 'sphere' } },
    ],
  };
  const { scene } = loadScene(json);
  const [mirrored, , wall] = scene.children;
  assert.ok(mirrored instanceof Mirrored && wall instanceof PlanarMirror && mirrored.mirror === wall);
  assert.equal(wall.brightness, 0.7);
  const saved = saveScene(scene);
  assert.deepEqual(saveScene(loadScene(saved).scene), saved);
  fails(
    { children: [{ type: 'mirrored' }] },
    'scene.children[0].mirror: missing; give the id of the planar-mirror or environment-mirror whose reflection is meant',
  );
  fails(
    { children: [{ type: 'planar-mirror', brightness: 2 }] },
    'scene.children[0].brightness: expected number in [0,1], got 2',
  );
});

test('halo, texture-edges, highlight and the highlightStyles sheet survive save and load', () => {
  const json = {
    children: [
      { type: 'halo', color: [1, 0.8, 0.2], width: 9, opacity: 0.5 },
      {
        type: 'texture-edges',
        stroke: 'dashed',
        color: [0, 0, 1],
        width: 3,
        period: 10,
        creaseAngle: 45,
        silhouettes: false,
      },
      { type: 'texture-edges', stroke: { width: 2, height: 1, data: [0, 0, 0, 255, 0, 0, 0, 0] } },
      {
        type: 'shape',
        geometry: { type: 'box' },
        attributes: [
          { type: 'highlight', style: 'selected' },
          { type: 'highlight', style: 'draft' },
        ],
      },
    ],
    highlightStyles: {
      selected: [
        { type: 'silhouette', color: [1, 0, 0], width: 2 },
        { type: 'halo', id: 'glow', width: 20 },
      ],
      draft: [{ type: 'texture-edges', stroke: 'ink', width: 4 }],
    },
  };
  const { scene } = loadScene(json);
  const saved = saveScene(scene);
  const again = loadScene(JSON.parse(JSON.stringify(saved))).scene;
  assert.deepEqual(saveScene(again), saved, 'save is a fixpoint after one round');
  const [halo, dashed, textured, shape] = again.children;
  assert.ok(halo instanceof Halo && halo.width === 9 && halo.opacity === 0.5 && halo.color[1] === 0.8);
  assert.ok(
    dashed instanceof TextureEdges &&
      dashed.stroke === 'dashed' &&
      dashed.period === 10 &&
      dashed.creaseAngle === 45 &&
      !dashed.silhouettes,
  );
  assert.ok(textured instanceof TextureEdges && textured.stroke instanceof Texture && textured.stroke.width === 2);
  const highlights = (shape as Shape).attributes;
  assert.deepEqual(
    highlights.map((h) => h instanceof Highlight && h.style),
    ['selected', 'draft'],
  );
  assert.deepEqual(again.highlightStyles.styles, ['selected', 'draft']);
  const [outline, glow] = again.highlightStyles.get('selected')!;
  assert.ok(outline instanceof Silhouette && outline.width === 2 && glow instanceof Halo && glow.width === 20);
  assert.ok(again.highlightStyles.get('draft')![0] instanceof TextureEdges);

  // A scene with the default sheet writes no section, and loads the defaults back.
  const plain = saveScene(loadScene({ children: [cube] }).scene);
  assert.equal(plain.highlightStyles, undefined);
  assert.deepEqual(loadScene(plain).scene.highlightStyles.styles, HighlightStyles.defaults().styles);

  assert.throws(
    () => loadScene({ highlightStyles: { selected: [{ type: 'toon-shading' }] } }),
    /^SceneFileError: scene\.highlightStyles\.selected\[0\]: expected a silhouette, halo or texture-edges, got ToonShading #\d+$/,
  );
  fails(
    { children: [{ type: 'texture-edges', stroke: 'chalk' }] },
    'scene.children[0].stroke: expected one of "solid", "pencil", "dashed", "ink", got "chalk"',
  );
  fails({ children: [{ type: 'halo', width: 0 }] }, 'scene.children[0].width: expected number in [1,64], got 0');
  fails({ children: [{ type: 'highlight' }] }, 'scene.children[0].style: expected string, got undefined');
});
