import assert from 'node:assert/strict';
import { describe, test } from 'node:test';
import { box } from '../src/scene/generators.js';
import { Scene } from '../src/scene/scene.js';
import { Shape } from '../src/scene/shape.js';
import { Engine } from '../src/techniques/core/engine.js';
import { color, depth, stencil, texture, type PassDeclaration } from '../src/techniques/core/pass-declaration.js';
import {
  MissingResourceError,
  PassCycleError,
  StencilBudgetError,
  planPasses,
  type PassRequest,
} from '../src/techniques/core/pass-planner.js';
import { Technique, type ActivePass, type TechniqueFrame } from '../src/techniques/core/technique.js';
import { TechniqueProcessor } from '../src/techniques/core/technique-processor.js';

const owner = (label: string) => ({ label });
const req = (label: string, declaration: PassDeclaration): PassRequest => ({ declaration, owner: owner(label) });

describe('pass planning from declarations', () => {
  test('passes are ordered by what they read and write, not by request order', () => {
    const requests = [
      req('SilhouetteTechnique for Silhouette "sel"', {
        name: 'outline',
        type: 'non-shading',
        reads: [depth()],
        writes: [color('overlay')],
      }),
      req('TransparencyTechnique', {
        name: 'transparent',
        type: 'full-shading',
        reads: [depth()],
        writes: [color('over')],
      }),
      req('ShadowMapTechnique for ShadowCasting(sun)', {
        name: 'light:sun',
        type: 'single-light',
        reads: [texture('shadow:sun'), depth()],
        writes: [color('add')],
      }),
      req('main', { name: 'main', type: 'full-shading', writes: [color('replace'), depth()] }),
      req('ShadowMapTechnique for ShadowCasting(sun)', {
        name: 'shadow-map:sun',
        type: 'geometry-only',
        writes: [texture('shadow:sun')],
      }),
    ];
    const plan = planPasses(requests, 8);
    const order = plan.passes.map((p) => p.declaration.name);
    console.log(`planned order: ${order.join(' → ')}`);
    const at = (n: string) => order.indexOf(n);
    assert.ok(at('shadow-map:sun') < at('light:sun'), 'a texture is written before it is read');
    assert.ok(at('main') < at('light:sun'), 'light passes add onto the main pass');
    assert.ok(at('light:sun') < at('transparent'), 'transparency blends over the lit opaque image');
    assert.ok(at('transparent') < at('outline'), 'highlighting comes last');
  });

  test('a pass that declares a dependency runs after its producer even when requested first', () => {
    const plan = planPasses(
      [
        req('consumer', {
          name: 'use',
          type: 'full-shading',
          reads: [texture('t')],
          writes: [color('replace'), depth()],
        }),
        req('producer', { name: 'make', type: 'geometry-only', writes: [texture('t')] }),
      ],
      8,
    );
    assert.deepEqual(
      plan.passes.map((p) => p.declaration.name),
      ['make', 'use'],
    );
  });

  test('passes without a relation keep their request order', () => {
    const plan = planPasses(
      [
        req('a', { name: 'a', type: 'geometry-only', writes: [texture('a')] }),
        req('b', { name: 'b', type: 'geometry-only', writes: [texture('b')] }),
        req('c', { name: 'c', type: 'geometry-only', writes: [texture('c')] }),
      ],
      8,
    );
    assert.deepEqual(
      plan.passes.map((p) => p.declaration.name),
      ['a', 'b', 'c'],
    );
  });

  test('contradicting declarations are refused with an error naming the passes and their techniques', () => {
    assert.throws(
      () =>
        planPasses(
          [
            req('EnvironmentMirror "ball"', {
              name: 'env',
              type: 'full-shading',
              reads: [texture('cube')],
              writes: [texture('mirror')],
            }),
            req('PlanarMirror "floor"', {
              name: 'planar',
              type: 'full-shading',
              reads: [texture('mirror')],
              writes: [texture('cube')],
            }),
          ],
          8,
        ),
      (e: Error) => {
        console.log(e.message);
        return (
          e instanceof PassCycleError &&
          /pass "env" of EnvironmentMirror "ball"/.test(e.message) &&
          /pass "planar" of PlanarMirror "floor"/.test(e.message)
        );
      },
    );
  });

  test('reading what nobody writes is an error that names the reader', () => {
    assert.throws(
      () =>
        planPasses(
          [req('ShadowMapTechnique', { name: 'light', type: 'single-light', reads: [texture('shadow:lamp')] })],
          8,
        ),
      (e: Error) =>
        e instanceof MissingResourceError &&
        /pass "light" of ShadowMapTechnique reads texture "shadow:lamp"/.test(e.message),
    );
  });

  test('stencil bits are disjoint while lifetimes overlap and reused when they do not', () => {
    const plan = planPasses(
      [
        req('mirrors', { name: 'mark', type: 'non-shading', writes: [stencil('mirror', 3)] }),
        req('volumes', { name: 'volume', type: 'geometry-only', writes: [stencil('shadow', 4)] }),
        req('mirrors', {
          name: 'reflect',
          type: 'full-shading',
          reads: [stencil('mirror', 3)],
          writes: [color('add')],
        }),
        req('volumes', { name: 'shade', type: 'single-light', reads: [stencil('shadow', 4)], writes: [color('add')] }),
        req('outline', { name: 'outline', type: 'non-shading', writes: [stencil('outline', 8), color('overlay')] }),
      ],
      8,
    );
    const m = plan.stencil.get('mirror')!;
    const s = plan.stencil.get('shadow')!;
    const o = plan.stencil.get('outline')!;
    console.log(
      `stencil layout: mirror 0x${m.mask.toString(16)}, shadow 0x${s.mask.toString(16)}, outline 0x${o.mask.toString(16)}`,
    );
    assert.equal(m.mask & s.mask, 0, 'mirror and shadow bits are live together and must not overlap');
    assert.equal(o.mask, 0xff, 'the outline uses all bits once the others are done');
    assert.deepEqual(
      plan.stencilClears.get('outline'),
      ['outline'],
      'reused bits are cleared before their new first use',
    );
    assert.equal(plan.stencilClears.get('mark'), undefined, 'first users find the cleared frame stencil');
  });

  test('over-subscribing the stencil buffer names both effects', () => {
    assert.throws(
      () =>
        planPasses(
          [
            req('StencilMirrorTechnique for PlanarMirror "floor"', {
              name: 'mark',
              type: 'non-shading',
              writes: [stencil('mirror', 5)],
            }),
            req('ShadowVolumeTechnique for ShadowCasting(lamp)', {
              name: 'volume',
              type: 'geometry-only',
              writes: [stencil('shadow', 4)],
            }),
            req('StencilMirrorTechnique for PlanarMirror "floor"', {
              name: 'reflect',
              type: 'full-shading',
              reads: [stencil('mirror', 5)],
            }),
            req('ShadowVolumeTechnique for ShadowCasting(lamp)', {
              name: 'shade',
              type: 'single-light',
              reads: [stencil('shadow', 4)],
            }),
          ],
          8,
        ),
      (e: Error) => {
        console.log(e.message);
        return (
          e instanceof StencilBudgetError &&
          /ShadowVolumeTechnique for ShadowCasting\(lamp\)/.test(e.message) &&
          /StencilMirrorTechnique for PlanarMirror "floor"/.test(e.message)
        );
      },
    );
  });
});

/** Records every call the processor makes. */
class RecordingTechnique extends Technique {
  readonly calls: string[];
  constructor(
    readonly name: string,
    calls: string[],
    private readonly options: {
      passes?: PassDeclaration[];
      join?: string;
      traverse?: boolean;
      filter?: (s: string) => boolean;
      more?: PassDeclaration;
    } = {},
  ) {
    super();
    this.calls = calls;
  }
  get label() {
    return this.name;
  }
  override start(frame: TechniqueFrame) {
    for (const p of this.options.passes ?? []) frame.requestPass(p);
    if (this.options.join) frame.joinPass(this.options.join);
  }
  override preparePass(pass: ActivePass) {
    this.calls.push(`${this.name}.preparePass(${pass.name})`);
    return this.options.traverse ?? true;
  }
  override prepareEval(pass: ActivePass, shape: Shape) {
    this.calls.push(`${this.name}.prepareEval(${pass.name},${shape.name})`);
    return this.options.filter ? this.options.filter(shape.name) : true;
  }
  override finishEval(pass: ActivePass, shape: Shape) {
    this.calls.push(`${this.name}.finishEval(${pass.name},${shape.name})`);
  }
  override finishPass(pass: ActivePass) {
    this.calls.push(`${this.name}.finishPass(${pass.name})`);
  }
  override nextPass(pass: ActivePass, frame: TechniqueFrame) {
    if (this.options.more && pass.name !== this.options.more.name) {
      frame.requestPass(this.options.more);
      this.options.more = undefined;
    }
  }
}

describe('TechniqueProcessor', () => {
  const scene = new Scene([new Shape(box(), { name: 'a' }), new Shape(box(), { name: 'b' })]);

  test('combined passes: preparePass results are OR-ed, prepareEval results AND-ed, finish in reverse', () => {
    const calls: string[] = [];
    const drawn: string[] = [];
    const mirror = new RecordingTechnique('mirror', calls, {
      passes: [{ name: 'mirrored', type: 'full-shading', writes: [color('add')] }],
      traverse: false,
      filter: () => true,
    });
    const highlight = new RecordingTechnique('highlight', calls, {
      join: 'mirrored',
      traverse: true,
      filter: (s) => s === 'b',
    });
    const report = new TechniqueProcessor([mirror, highlight]).run({
      root: scene,
      engine: new Engine(),
      stencilBits: 8,
      clearStencil: () => {},
      stateDepth: () => 0,
      drawShape: (shape, _e, pass) => drawn.push(`${pass.name}:${shape.name}`),
    });
    assert.deepEqual(drawn, ['mirrored:b'], 'one true preparePass traverses; one false prepareEval filters');
    assert.deepEqual(calls, [
      'mirror.preparePass(mirrored)',
      'highlight.preparePass(mirrored)',
      'mirror.prepareEval(mirrored,a)',
      'highlight.prepareEval(mirrored,a)',
      'mirror.finishEval(mirrored,a)',
      'mirror.prepareEval(mirrored,b)',
      'highlight.prepareEval(mirrored,b)',
      'highlight.finishEval(mirrored,b)',
      'mirror.finishEval(mirrored,b)',
      'highlight.finishPass(mirrored)',
      'mirror.finishPass(mirrored)',
    ]);
    assert.equal(report.passes[0]!.shapesDrawn, 1);
    assert.equal(report.passes[0]!.shapesFiltered, 1);
    assert.deepEqual(report.passes[0]!.joined, ['highlight']);
  });

  test('a pass requested in nextPass is planned into the rest of the frame', () => {
    const calls: string[] = [];
    const order: string[] = [];
    const t = new RecordingTechnique('mirrors', calls, {
      passes: [
        { name: 'main', type: 'full-shading', writes: [color('replace'), depth()] },
        { name: 'blend', type: 'non-shading', reads: [depth()], writes: [color('over')] },
      ],
      more: { name: 'reflect:floor', type: 'full-shading', reads: [depth()], writes: [color('add')] },
    });
    new TechniqueProcessor([t]).run({
      root: scene,
      engine: new Engine(),
      stencilBits: 8,
      clearStencil: () => {},
      stateDepth: () => 0,
      drawShape: (_s, _e, pass) => {
        if (!order.includes(pass.name)) order.push(pass.name);
      },
    });
    assert.deepEqual(order, ['main', 'reflect:floor', 'blend'], 'the added pass runs before the later over-pass');
  });
});

describe('TechniqueProcessor refuses misuse', () => {
  const scene = new Scene([new Shape(box(), { name: 'a' })]);
  const target = {
    root: scene,
    engine: new Engine(),
    stencilBits: 8,
    clearStencil: () => {},
    stateDepth: () => 0,
    drawShape: () => {},
  };

  test('requesting a pass while a pass runs is an error, not a pass that silently never runs', () => {
    class Late extends Technique {
      get label() {
        return 'Late';
      }
      override start(frame: TechniqueFrame) {
        frame.requestPass({ name: 'p', type: 'full-shading', writes: [color('replace')] });
      }
      override preparePass(_pass: ActivePass, frame: TechniqueFrame) {
        frame.requestPass({ name: 'q', type: 'full-shading', writes: [color('add')] });
        return true;
      }
    }
    assert.throws(
      () => new TechniqueProcessor([new Late()]).run(target),
      /Late requested pass "q" while a pass runs; request passes in start\(\) or nextPass\(\)/,
    );
  });

  test('joining a pass nobody requested names the joiner and the pass', () => {
    class Joiner extends Technique {
      get label() {
        return 'Joiner';
      }
      override start(frame: TechniqueFrame) {
        frame.joinPass('mian');
      }
    }
    assert.throws(
      () => new TechniqueProcessor([new Joiner()]).run(target),
      /Joiner joined pass "mian", which no technique of this frame requested/,
    );
  });

  test('a pass that leaves render state pushed is named', () => {
    let depth = 0;
    class Leaky extends Technique {
      get label() {
        return 'Leaky';
      }
      override start(frame: TechniqueFrame) {
        frame.requestPass({ name: 'leak', type: 'full-shading', writes: [color('replace')] });
      }
      override preparePass() {
        depth++;
        return false;
      }
    }
    assert.throws(
      () => new TechniqueProcessor([new Leaky()]).run({ ...target, stateDepth: () => depth }),
      /pass "leak" of Leaky left 1 render state\(s\) pushed/,
    );
  });

  test('when preparePass throws, only the techniques that prepared are finished', () => {
    const finished: string[] = [];
    class Ok extends Technique {
      get label() {
        return 'Ok';
      }
      override start(frame: TechniqueFrame) {
        frame.requestPass({ name: 'p', type: 'full-shading', writes: [color('replace')] });
      }
      override finishPass() {
        finished.push('Ok');
      }
    }
    class Broken extends Technique {
      get label() {
        return 'Broken';
      }
      override start(frame: TechniqueFrame) {
        frame.joinPass('p');
      }
      override preparePass(): boolean {
        throw new Error('boom');
      }
      override finishPass() {
        finished.push('Broken');
      }
    }
    assert.throws(() => new TechniqueProcessor([new Ok(), new Broken()]).run(target), /boom/);
    assert.deepEqual(finished, ['Ok']);
  });
});
