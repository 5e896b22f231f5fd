/**
 * A highlighted shape is highlighted in its reflection too (§5.3, §6.3.5, Abb. 28), in
 * every kind of mirror: stencil mirrors draw the outline and the strokes in the
 * reflected view's region; texture mirrors and cube maps draw them into the
 * reflection's own target.
 * Measured as the outline-coloured pixels a Mirrored highlighted box adds to the
 * frame over the same box not Mirrored (whose direct outline is the same in both).
 */
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { after, test } from 'node:test';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { box, plane, sphere } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import { Material } from '../src/scene/material.js';
import { EnvironmentMirror, Mirrored, PlanarMirror } from '../src/scene/mirror.js';
import type { SceneNode } from '../src/scene/node.js';
import { Scene } from '../src/scene/scene.js';
import { Shape } from '../src/scene/shape.js';
import { Silhouette } from '../src/scene/silhouette.js';
import { TextureEdges } from '../src/scene/texture-edges.js';
import { Transform } from '../src/scene/transform.js';
import { Renderer } from '../src/renderer.js';
import { outputDir, writePng } from './helpers/image-compare.js';

const size = 160;
const device = createHeadlessDevice(size, size);
after(() => device.dispose());
const signal = [0.1, 1, 0.2] as const;
const ink = [0.1, 0.2, 1] as const;
const flat = (c: readonly [number, number, number]) =>
  new Material({ diffuse: [0, 0, 0], specular: [0, 0, 0], emissive: [...c] });

function pixelsOf(pixels: Uint8Array, c: readonly [number, number, number]): number {
  let n = 0;
  for (let p = 0; p < size * size; p++) {
    if (
      Math.abs(pixels[4 * p]! - c[0] * 255) +
        Math.abs(pixels[4 * p + 1]! - c[1] * 255) +
        Math.abs(pixels[4 * p + 2]! - c[2] * 255) <
      40
    )
      n++;
  }
  return n;
}
const outlinePixels = (pixels: Uint8Array) => pixelsOf(pixels, signal);

const kinds = [
  {
    name: 'stencil mirror',
    mirror: () => new PlanarMirror({ brightness: 1, technique: 'stencil' }),
    joined: /outline:Shape[^\n]*by SilhouetteTechnique/,
  },
  {
    name: 'texture mirror',
    mirror: () => new PlanarMirror({ brightness: 1, technique: 'texture' }),
    joined: /mirror-texture:[^\n]*with [^\n]*SilhouetteTechnique/,
  },
  {
    name: 'environment mirror',
    mirror: () => new EnvironmentMirror({ brightness: 1, size: 256 }),
    joined: /environment-map:[^\n]*with [^\n]*SilhouetteTechnique/,
  },
] as const;

for (const kind of kinds) {
  test(`${kind.name}: the reflection of a highlighted shape is highlighted`, () => {
    const render = (mirroredBox: boolean) => {
      const mirror = kind.mirror();
      const highlighted = new Group([
        Transform.translate(
          mirror instanceof EnvironmentMirror ? -0.2 : -0.6,
          0.7,
          mirror instanceof EnvironmentMirror ? 0.2 : 0.8,
        ),
        new Silhouette({ color: [...signal], width: 3 }),
        new TextureEdges({ stroke: 'solid', color: [...ink], width: 2 }),
        new Shape(box({ size: 0.9 }), { attributes: [flat([0.8, 0.3, 0.1])] }),
      ]);
      const reflector: SceneNode =
        mirror instanceof EnvironmentMirror
          ? new Group([
              Transform.translate(1.2, 0.8, 0.2),
              mirror,
              new Shape(sphere({ radius: 0.9, widthSegments: 64, heightSegments: 32 }), {
                attributes: [flat([0.05, 0.05, 0.05])],
              }),
            ])
          : new Group([
              Transform.translate(0, 1.2, -1.5),
              mirror,
              new Shape(plane({ width: 5, height: 3 }), { attributes: [flat([0.05, 0.05, 0.05])] }),
            ]);
      const scene = new Scene(
        [
          ...(mirroredBox ? [] : [highlighted]),
          new Mirrored({ mirror }),
          new Group([
            Transform.rotate(-Math.PI / 2, [1, 0, 0]),
            new Shape(plane({ width: 8, height: 8 }), { attributes: [flat([0.3, 0.3, 0.35])] }),
          ]),
          ...(mirroredBox ? [highlighted] : []),
          reflector,
        ],
        { background: [0, 0, 0, 1] },
      );
      const renderer = new Renderer(device);
      const view =
        mirror instanceof EnvironmentMirror
          ? new PerspectiveCamera({ fovY: 0.6, near: 0.1, far: 40, position: [3.2, 1.4, 3.2], target: [0.9, 0.8, 0.2] })
          : new PerspectiveCamera({ fovY: 0.8, near: 0.1, far: 40, position: [1.2, 2.2, 5], target: [0, 0.8, 0] });
      renderer.render(scene, view);
      const pixels = device.readPixels();
      const explain = renderer.explain();
      renderer.dispose();
      return { pixels, explain };
    };
    const mirrored = render(true),
      alone = render(false);
    writePng(join(outputDir, 'reflected-highlighting', `${kind.name.replace(/ /g, '-')}.png`), {
      width: size,
      height: size,
      data: mirrored.pixels,
    });
    const added = outlinePixels(mirrored.pixels) - outlinePixels(alone.pixels);
    const strokes = pixelsOf(mirrored.pixels, ink) - pixelsOf(alone.pixels, ink);
    console.log(
      `${kind.name}: outline px ${outlinePixels(mirrored.pixels)} with the box Mirrored, ${outlinePixels(alone.pixels)} without: the reflection adds ${added}; TextureEdges strokes add ${strokes}`,
    );
    // On the chrome ball 2-px strokes shrink to a few pixels: there only the joined pass is checked.
    if (kind.name === 'environment mirror')
      assert.match(mirrored.explain, /environment-map:[^\n]*TextureEdgesTechnique/);
    else assert.ok(strokes > 20, `the reflection adds only ${strokes} stroke pixels`);
    assert.match(mirrored.explain, kind.joined);
    // A cube face outlines at its own resolution, and the convex ball shrinks the outline to a thin arc.
    assert.ok(
      added > (kind.name === 'environment mirror' ? 10 : 40),
      `the reflection adds only ${added} outline pixels`,
    );
  });
}
