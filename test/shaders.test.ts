import assert from 'node:assert/strict';
import { after, describe, test } from 'node:test';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { OrthographicCamera } from '../src/scene/camera.js';
import { linearToSrgb, srgbToLinear } from '../src/scene/color.js';
import { box, plane, sphere } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import { AmbientLight, DirectionalLight, PointLight, type Light } from '../src/scene/light.js';
import { Material } from '../src/scene/material.js';
import { Scene } from '../src/scene/scene.js';
import { Shape } from '../src/scene/shape.js';
import { SurfaceShading, ToonShading } from '../src/scene/surface-shading.js';
import type { DrawItem } from '../src/techniques/core/draw-item.js';
import { color, depth } from '../src/techniques/core/pass-declaration.js';
import type { PassView } from '../src/techniques/core/pass-view.js';
import { Renderer } from '../src/renderer.js';
import type { RenderResources } from '../src/techniques/resources/render-resources.js';
import { Shader } from '../src/techniques/shading/shader.js';
import type { ShadingOptions } from '../src/techniques/shading/options.js';
import { StandardShader } from '../src/techniques/shading/standard-shader.js';
import { Technique, type ActivePass, type TechniqueFrame } from '../src/techniques/core/technique.js';
import { compareImages } from './helpers/image-compare.js';

const size = 32;
const device = createHeadlessDevice(size, size);
after(() => device.dispose());
const ortho = new OrthographicCamera({
  left: -1,
  right: 1,
  bottom: -1,
  top: 1,
  near: 1,
  far: 20,
  position: [0, 0, 10],
  target: [0, 0, 0],
});
const encode = (linear: number) => Math.round(255 * linearToSrgb(Math.min(1, Math.max(0, linear))));

/** A surface shading of the test's own, named for the log. */
class MarkedShading extends SurfaceShading {
  get kind() {
    return 'MarkedShading';
  }
}

/** Records its lifecycle; draws with the standard shading in `passes` sub-passes. */
class RecordingShader extends Shader {
  private readonly standard: StandardShader;
  constructor(
    resources: RenderResources,
    private readonly attribute: MarkedShading,
    private readonly log: string[],
    private readonly passes = 1,
    private readonly applies = true,
  ) {
    super();
    this.standard = new StandardShader(resources);
  }
  get label() {
    return `RecordingShader(${this.attribute.name})`;
  }
  override isApplicable() {
    return this.applies;
  }
  override start(pass: ActivePass) {
    this.log.push(`${this.attribute.name}.start(${pass.name})`);
  }
  override pausePass() {
    this.log.push(`${this.attribute.name}.pause`);
  }
  override resume() {
    this.log.push(`${this.attribute.name}.resume`);
  }
  override needsPass(i: number) {
    return i < this.passes;
  }
  eval(item: DrawItem, view: PassView, options: ShadingOptions, index: number) {
    this.log.push(`${this.attribute.name}.eval(${item.shape.name},${index})`);
    this.standard.eval(item, view, options);
  }
  override stop() {
    this.log.push(`${this.attribute.name}.stop`);
  }
}

function recordingRenderer(log: string[], passes = 1, applies = true): Renderer {
  return new Renderer(device, {
    shaders: [
      (attribute, resources) =>
        attribute instanceof MarkedShading ? new RecordingShader(resources, attribute, log, passes, applies) : null,
    ],
  });
}

const small = () => box({ size: 0.2 });

describe('local techniques (§6.4)', () => {
  test('the innermost surface shading is responsible; nesting pauses and resumes the outer shader', () => {
    const log: string[] = [];
    const renderer = recordingRenderer(log);
    const outer = new MarkedShading({ name: 'outer' });
    const inner = new MarkedShading({ name: 'inner' });
    renderer.render(
      new Scene([
        new AmbientLight(),
        new Group([
          outer,
          new Shape(small(), { name: 's1' }),
          new Group([inner, new Shape(small(), { name: 's2' })]),
          new Shape(small(), { name: 's3' }),
        ]),
        new Shape(small(), { name: 's4' }),
      ]),
      ortho,
    );
    assert.deepEqual(
      log,
      [
        'outer.start(main)',
        'outer.eval(s1,0)',
        'outer.pause',
        'inner.start(main)',
        'inner.eval(s2,0)',
        'inner.stop',
        'outer.resume',
        'outer.eval(s3,0)',
        'outer.stop',
      ],
      's4 is outside both scopes: the StandardShader draws it',
    );
    renderer.dispose();
  });

  test('a shader that needs several sub-passes evaluates each shape that often', () => {
    const log: string[] = [];
    const renderer = recordingRenderer(log, 3);
    renderer.render(
      new Scene([
        new MarkedShading({ name: 'm' }),
        new Shape(small(), { name: 'a' }),
        new Shape(small(), { name: 'b' }),
      ]),
      ortho,
    );
    assert.deepEqual(
      log.filter((l) => l.includes('eval')),
      ['m.eval(a,0)', 'm.eval(a,1)', 'm.eval(a,2)', 'm.eval(b,0)', 'm.eval(b,1)', 'm.eval(b,2)'],
    );
    assert.equal(renderer.stats.drawCalls, 6, 'drawn straight into the canvas: no copy of a frame target');
    renderer.dispose();
  });

  test('where a shader does not apply to the pass type, the StandardShader draws', () => {
    const log: string[] = [];
    const renderer = recordingRenderer(log, 1, false);
    renderer.render(
      new Scene([new AmbientLight(), new MarkedShading({ name: 'm' }), new Shape(small(), { name: 'a' })]),
      ortho,
    );
    assert.deepEqual(log, []);
    assert.equal(renderer.stats.drawCalls, 1, 'the shape is still drawn');
    renderer.dispose();
  });
});

describe('ToonShader', () => {
  test('diffuse light comes in flat bands: cos 45° lights like cos 0° with three bands', () => {
    const diffuse = [0.6, 0.4, 0.2] as const;
    const floor = (shading: SurfaceShading[]) =>
      new Scene([
        new AmbientLight({ intensity: 0.1 }),
        new DirectionalLight({ direction: [-1, 0, -1] }),
        ...shading,
        new Shape(plane({ width: 4, height: 4 }), { material: { diffuse, specular: [0, 0, 0] } }),
      ]);
    const renderer = new Renderer(device);
    renderer.render(floor([new ToonShading({ bands: 3 })]), ortho);
    const toon = device.readPixels();
    // ceil(0.7071 · 3) / 3 = 1: the band above the cosine.
    const expected = diffuse.map((c) => encode(srgbToLinear(c) * (0.1 + 1)));
    const got = [...toon.subarray(0, 3)];
    console.log(`toon: ${got.join(',')} expected ${expected.join(',')}`);
    for (let c = 0; c < 3; c++) assert.ok(Math.abs(got[c]! - expected[c]!) <= 1);
    renderer.render(floor([]), ortho);
    const smooth = [...device.readPixels().subarray(0, 3)];
    assert.ok(smooth[0]! < got[0]! - 10, 'the standard shading is darker at 45°');
    renderer.dispose();
  });

  test('toon shading ignores shadows: a light claimed for a single-light pass still lights it, once', () => {
    const scene = () =>
      new Scene([
        new AmbientLight({ intensity: 0.1 }),
        new PointLight({ name: 'lamp', position: [0.5, 0.5, 2], intensity: 3 }),
        new ToonShading(),
        new Shape(sphere({ radius: 0.7 }), { material: new Material({ diffuse: [0.8, 0.5, 0.3] }) }),
      ]);
    // A technique of one's own keeps the frame in the sRGB frame target; the reference takes the same path, so the images agree bit for bit.
    const plain = new Renderer(device, { techniques: [() => null] });
    plain.render(scene(), ortho);
    const reference = device.readPixels();
    plain.dispose();
    class ClaimLamp extends Technique {
      constructor(
        private readonly claimed: Set<Light>,
        private readonly lamp: Light,
      ) {
        super();
      }
      get label() {
        return 'ClaimLamp';
      }
      override start(frame: TechniqueFrame) {
        this.claimed.add(this.lamp);
        frame.requestPass({
          name: 'light:lamp',
          type: 'single-light',
          light: this.lamp,
          reads: [depth()],
          writes: [color('add')],
        });
      }
      override preparePass() {
        device.state.push({
          blend: { enabled: true, func: ['one', 'one', 'one', 'one'] },
          depth: { func: 'equal', write: false },
        });
        return true;
      }
      override finishPass() {
        device.state.pop();
      }
    }
    const s = scene();
    const lamp = s.children[1] as Light;
    const split = new Renderer(device, { techniques: [(services) => new ClaimLamp(services.claimedLights, lamp)] });
    split.render(s, ortho);
    compareImages(
      { width: size, height: size, data: device.readPixels() },
      { width: size, height: size, data: reference },
      { name: 'toon-ignores-light-pass', threshold: 0, includeAA: true, maxRmse: 0 },
    );
    assert.match(split.explain(), /note: ToonShader draws 1 shape instance; NPR shading ignores shadows/);
    split.dispose();
  });
});

describe('extra attributes and attribute filtering (§6.3.2)', () => {
  test("a pass's own material is not overridden by the scene's", () => {
    const override = new Material({
      name: 'technique green',
      diffuse: [0, 0, 0],
      specular: [0, 0, 0],
      emissive: [0, 1, 0],
    });
    class Overlay extends Technique {
      get label() {
        return 'Overlay';
      }
      override start(frame: TechniqueFrame) {
        frame.requestPass({
          name: 'overlay',
          type: 'full-shading',
          writes: [color('overlay')],
          attributes: [override],
          ignoredAttributeTypes: ['material'],
        });
      }
      override preparePass() {
        device.state.push({ depth: { test: false } });
        return true;
      }
      override finishPass() {
        device.state.pop();
      }
    }
    const renderer = new Renderer(device, { techniques: [() => new Overlay()] });
    renderer.render(
      new Scene([
        new AmbientLight(),
        new Material({ diffuse: [1, 0, 0] }),
        new Shape(plane({ width: 4, height: 4 }), { material: { diffuse: [0, 0, 1] } }),
      ]),
      ortho,
    );
    const p = [...device.readPixels().subarray(0, 3)];
    assert.deepEqual(p, [0, 255, 0], 'neither the group material nor the shape material replaced the pass material');
    renderer.dispose();
  });
});
