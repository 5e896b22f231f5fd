import assert from 'node:assert/strict';
import { after, describe, test } from 'node:test';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { Alternative } from '../src/scene/alternative.js';
import { InvalidValueError } from '../src/scene/errors.js';
import { box, plane, sphere } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import type { SceneNode } from '../src/scene/node.js';
import { Scene } from '../src/scene/scene.js';
import { loadScene, saveScene } from '../src/scene/scene-file.js';
import { Shape } from '../src/scene/shape.js';
import { Silhouette } from '../src/scene/silhouette.js';
import { Transform } from '../src/scene/transform.js';
import { StencilBudgetError } from '../src/techniques/core/pass-planner.js';
import { Renderer } from '../src/renderer.js';
import { colorError, composite, traceLayers, type ReferencePixel } from './helpers/transparency-reference.js';

const size = 80;
const device = createHeadlessDevice(size, size);
after(() => device.dispose());

type Rgb = [number, number, number];
const unlit = (emissive: Rgb, alpha = 1, doubleSided = false) => ({
  diffuse: [0, 0, 0] as Rgb,
  specular: [0, 0, 0] as Rgb,
  emissive,
  alpha,
  doubleSided,
});
const camera = new PerspectiveCamera({ fovY: 0.8, near: 0.5, far: 20, position: [0.5, 0.7, 4], target: [0, 0, 0] });

/** Which alternative (and alpha) each shape belongs to, for the reference. */
const membership = new Map<Shape, { id: string; alpha: number }>();

function alternative(id: string, alpha: number, shapes: Shape[], at: [number, number, number] = [0, 0, 0]): Group {
  for (const s of shapes) membership.set(s, { id, alpha });
  return new Group([new Alternative({ id, alpha }), Transform.translate(...at), ...shapes]);
}

/** An opaque wall behind, an opaque sphere partly in front of the alternatives' place. */
function opaqueScene(): SceneNode[] {
  return [
    new Group([
      Transform.translate(0, 0, -1.5),
      new Shape(plane({ width: 7, height: 7 }), { material: unlit([0.5, 0.48, 0.45]) }),
    ]),
    new Group([
      Transform.translate(-0.55, -0.35, 0.9),
      new Shape(sphere({ radius: 0.35, widthSegments: 32, heightSegments: 16 }), {
        material: unlit([0.85, 0.2, 0.15]),
      }),
    ]),
  ];
}

function surfaces(shape: Shape) {
  const m = shape.material!;
  const alt = membership.get(shape);
  return alt ? { color: m.emissive, alpha: alt.alpha, group: alt.id } : { color: m.emissive, alpha: m.alpha };
}

/** The §3.3.3 answer: per alternative in order, only its nearest layer, blended by its alpha; then the other transparent layers. */
function frontLayersOnly(p: ReferencePixel, order: readonly string[]): number[] {
  let c: number[] = p.opaque;
  for (const id of order) {
    const front = p.layers.find((l) => l.group === id);
    if (front) c = c.map((v, k) => (1 - front.alpha) * v + front.alpha * front.color[k]!);
  }
  const others = p.layers.filter((l) => l.group === undefined);
  return composite({ opaque: c as Rgb, layers: others });
}

function render(scene: Scene, renderer = new Renderer(device)): { pixels: Uint8Array; explain: string } {
  renderer.render(scene, camera);
  return { pixels: device.readPixels(), explain: renderer.explain() };
}

describe('alternatives (§3.3.3): only the front layer of each alternative shows', () => {
  test('a closed double-sided box: its back faces contribute nothing', () => {
    const cube = new Shape(box({ size: 1.2 }), { material: unlit([0.1, 0.35, 0.95], 1, true) });
    const scene = new Scene([...opaqueScene(), alternative('design A', 0.5, [cube])]);
    const renderer = new Renderer(device);
    const { pixels, explain } = render(scene, renderer);
    renderer.dispose();
    const reference = traceLayers(scene, camera, size, size, surfaces);
    const front = colorError(
      pixels,
      reference.map((p) => frontLayersOnly(p, ['design A'])),
    );
    // Both layers of the box, as a transparent shape would show it.
    const both = colorError(
      pixels,
      reference.map((p) => composite(p)),
    );
    console.log(
      `alternative box: against its front layer only mean ${front.mean.toFixed(3)} (${(100 * front.over8).toFixed(2)} % > 8); against front and back layers mean ${both.mean.toFixed(3)} (${(100 * both.over8).toFixed(1)} % > 8)`,
    );
    assert.ok(front.mean < 0.6 && front.over8 < 0.01, 'matches the front-layer reference');
    assert.ok(both.over8 > 0.1, 'and clearly not the picture with back faces');
    const names = [...explain.matchAll(/^\d+\. (\S+) /gm)].map((m) => m[1]);
    assert.deepEqual(names, ['main', 'alternatives:save-depth', 'alternatives:mark', 'alternative:design']);
    assert.match(explain, /main .*\n.*drew 2 shapes, filtered 1/);
  });

  test('two overlapping alternatives, each in its own stencil bit, blended in the order met', () => {
    const a = new Shape(box({ size: 1 }), { material: unlit([0.1, 0.35, 0.95], 1, true) });
    const b = new Shape(sphere({ radius: 0.7, widthSegments: 40, heightSegments: 20 }), {
      material: unlit([0.95, 0.8, 0.1], 1, true),
    });
    const scene = new Scene([
      ...opaqueScene(),
      alternative('a', 0.5, [a], [-0.3, 0, 0]),
      alternative('b', 0.6, [b], [0.15, 0.1, -0.4]),
    ]);
    const renderer = new Renderer(device);
    const { pixels, explain } = render(scene, renderer);
    renderer.dispose();
    const reference = traceLayers(scene, camera, size, size, surfaces);
    const overlap = reference.filter(
      (p) => p.layers.some((l) => l.group === 'a') && p.layers.some((l) => l.group === 'b'),
    ).length;
    const e = colorError(
      pixels,
      reference.map((p) => frontLayersOnly(p, ['a', 'b'])),
    );
    console.log(
      `two alternatives (${overlap} pixels show both): mean ${e.mean.toFixed(3)} max ${e.max.toFixed(0)} (${(100 * e.over8).toFixed(2)} % > 8)`,
    );
    assert.ok(overlap > 300, 'the alternatives overlap on screen');
    assert.ok(e.mean < 0.6 && e.over8 < 0.01);
    assert.match(explain, /stencil: "alternative:a" bits 0x01, "alternative:b" bits 0x02/);
    assert.equal(device.resources.count(), 0, 'dispose frees the saved-depth target and the restore program');
  });

  test('the opaque depth is restored: a transparent quad behind the alternative still shows through it', () => {
    const cube = new Shape(box({ size: 1 }), { material: unlit([0.1, 0.35, 0.95], 1, true) });
    const glass = new Shape(plane({ width: 2.4, height: 1 }), { material: unlit([0.2, 0.9, 0.3], 0.5) });
    const scene = new Scene([
      ...opaqueScene(),
      alternative('a', 0.5, [cube]),
      new Group([Transform.translate(0, 0.2, -1), glass]),
    ]);
    const { pixels } = render(scene);
    const reference = traceLayers(scene, camera, size, size, surfaces);
    const e = colorError(
      pixels,
      reference.map((p) => frontLayersOnly(p, ['a'])),
    );
    const behind = reference.filter(
      (p) => p.layers.some((l) => l.group === 'a') && p.layers.some((l) => l.group === undefined),
    ).length;
    console.log(
      `alternative + sorted transparency behind it (${behind} pixels): mean ${e.mean.toFixed(3)} (${(100 * e.over8).toFixed(2)} % > 8)`,
    );
    assert.ok(behind > 200);
    assert.ok(e.mean < 0.6 && e.over8 < 0.01);
  });

  test('alpha 0 shows the opaque scene alone, alpha 1 the front layer opaque', () => {
    const make = () => new Shape(box({ size: 1.2 }), { material: unlit([0.1, 0.35, 0.95], 1, true) });
    const withAlpha = (alpha: number) =>
      render(new Scene([...opaqueScene(), alternative('a', alpha, [make()])])).pixels;
    const without = render(new Scene(opaqueScene())).pixels;
    const asOpaque = render(new Scene([...opaqueScene(), make()])).pixels;
    const maxDiff = (x: Uint8Array, y: Uint8Array) => x.reduce((m, v, i) => Math.max(m, Math.abs(v - y[i]!)), 0);
    const zero = maxDiff(withAlpha(0), without),
      one = maxDiff(withAlpha(1), asOpaque);
    console.log(
      `alpha 0 vs no alternative: max ${zero}; alpha 1 vs the shape drawn opaque: max ${one}; alpha 0.5 vs opaque ${maxDiff(withAlpha(0.5), asOpaque)}`,
    );
    assert.ok(zero <= 1 && one <= 1);
    assert.ok(maxDiff(withAlpha(0.5), asOpaque) > 40, 'half-way differs from both');
  });

  test('more alternatives than stencil bits are refused by name; the renderer stays usable; bits are shared once alternatives are done', () => {
    const renderer = new Renderer(device);
    const many = new Scene([
      ...opaqueScene(),
      ...Array.from({ length: 9 }, (_, i) =>
        alternative(
          `plan ${i}`,
          0.3,
          [new Shape(box({ size: 0.2 }), { material: unlit([0.2, 0.2, 0.9]) })],
          [i * 0.2 - 0.8, 0, 0],
        ),
      ),
    ]);
    assert.throws(
      () => renderer.render(many, camera),
      (e: unknown) =>
        e instanceof StencilBudgetError &&
        /9 Alternatives \("plan 0", "plan 1", .*"plan 8"\) need one stencil bit each .* 8 stencil bits/.test(e.message),
    );
    // Eight alternatives and a Silhouette fit: the outline's bit is handed out again once the alternatives are drawn.
    const crowded = new Scene([
      ...opaqueScene(),
      new Silhouette(),
      ...Array.from({ length: 8 }, (_, i) =>
        alternative(
          `plan ${i}`,
          0.3,
          [new Shape(box({ size: 0.2 }), { material: unlit([0.2, 0.2, 0.9]) })],
          [i * 0.2 - 0.8, 0, 0],
        ),
      ),
    ]);
    renderer.render(crowded, camera);
    assert.match(renderer.explain(), /"alternative:plan 7" bits 0x80, "silhouette" bits 0x01/);
    const cube = new Shape(box({ size: 1.2 }), { material: unlit([0.1, 0.35, 0.95], 1, true) });
    const fine = new Scene([...opaqueScene(), alternative('a', 0.5, [cube])]);
    const { pixels } = render(fine, renderer);
    renderer.dispose();
    const e = colorError(
      pixels,
      traceLayers(fine, camera, size, size, surfaces).map((p) => frontLayersOnly(p, ['a'])),
    );
    console.log(`after the refusals: mean ${e.mean.toFixed(3)}`);
    assert.ok(e.mean < 0.6);
  });

  test('Alternative validates its options and round-trips through the scene file', () => {
    assert.throws(
      () => new Alternative({ id: '', alpha: 0.5 }),
      (e: unknown) => e instanceof InvalidValueError && /\.id: expected a non-empty string/.test(e.message),
    );
    assert.throws(() => new Alternative({ id: 'a', alpha: 1.5 }), /\.alpha: expected number in \[0,1\], got 1.5/);
    assert.throws(() => new Alternative({ id: 'a', opacity: 0.5 } as never), /opacity: is not an option; use "alpha"/);
    const attribute = new Alternative({ id: 'tower', alpha: 0.25 });
    const scene = new Scene([new Group([attribute, new Shape(box())])]);
    const json = JSON.parse(JSON.stringify(saveScene(scene)));
    const loaded = loadScene(json).scene;
    const back = (loaded.children[0] as Group).children[0] as Alternative;
    assert.ok(back instanceof Alternative);
    assert.equal(back.alternativeId, 'tower');
    assert.equal(back.alpha, 0.25);
    assert.throws(
      () => loadScene({ children: [{ type: 'alternative', alpha: 0.5 }] }),
      /scene\.children\[0\]\.alternative: expected a non-empty string naming the alternative, got undefined/,
    );
    attribute.alpha = 0.75;
    assert.equal(attribute.alpha, 0.75);
  });

  test('two attributes of one id with different alphas are refused naming both', () => {
    const scene = new Scene([alternative('x', 0.3, [new Shape(box())]), alternative('x', 0.6, [new Shape(box())])]);
    assert.throws(
      () => render(scene),
      /Alternative.* and Alternative.* both name alternative "x" but give alpha 0.3 and 0.6/,
    );
  });
});
