import assert from 'node:assert/strict';
import { after, describe, test } from 'node:test';
import { GpuBuffer } from '../src/gl/buffer.js';
import { ShaderCompileError, DisposedResourceError } from '../src/gl/errors.js';
import { RenderTarget } from '../src/gl/framebuffer.js';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { GpuProgram } from '../src/gl/program.js';
import { RenderStateStackError } from '../src/gl/render-state.js';
import { GpuTexture } from '../src/gl/texture.js';

const device = createHeadlessDevice(32, 32);
after(() => device.dispose());

const vs = `#version 300 es
layout(location = 0) in vec3 position;
void main() { gl_Position = vec4(position, 1.0); }`;
const fs = `#version 300 es
precision highp float;
uniform vec4 uColor;
out vec4 fragColor;
void main() { fragColor = uColor; }`;

describe('capabilities', () => {
  test('headless-gl reports its measured capabilities', () => {
    const caps = device.capabilities;
    console.log(`capabilities: ${JSON.stringify(caps)}`);
    assert.equal(caps.stencilBits, 8);
    assert.ok(caps.depthBits >= 24);
    assert.equal(caps.floatRenderTargets, true);
    assert.equal(caps.depthClamp, false, 'headless-gl has no EXT_depth_clamp: code must take the fallback');
    assert.equal(caps.synchronousOcclusionQueries, true);
    assert.ok(caps.maxDrawBuffers >= 4);
  });
});

describe('render-state cache', () => {
  test('push applies a change and pop restores the GL state exactly', () => {
    const { gl, state } = device;
    assert.equal(gl.isEnabled(gl.DEPTH_TEST), false);
    state.push({
      depth: { test: true, func: 'greater', write: false },
      stencil: {
        test: true,
        funcFront: ['equal', 3, 0x0f],
        opBack: ['keep', 'incr-wrap', 'decr-wrap'],
        writeMask: 0x7,
      },
      blend: { enabled: true, func: ['src-alpha', 'one-minus-src-alpha', 'one', 'zero'] },
      cull: { enabled: true, face: 'front' },
      colorMask: [true, false, true, false],
      scissor: { enabled: true, box: [1, 2, 3, 4] },
      polygonOffset: { enabled: true, factor: 1.5, units: 2 },
    });
    assert.equal(gl.isEnabled(gl.DEPTH_TEST), true);
    assert.equal(gl.getParameter(gl.DEPTH_FUNC), gl.GREATER);
    assert.equal(gl.getParameter(gl.DEPTH_WRITEMASK), false);
    assert.equal(gl.getParameter(gl.STENCIL_FUNC), gl.EQUAL);
    assert.equal(gl.getParameter(gl.STENCIL_REF), 3);
    assert.equal(gl.getParameter(gl.STENCIL_VALUE_MASK), 0x0f);
    assert.equal(gl.getParameter(gl.STENCIL_BACK_FUNC), gl.ALWAYS, 'funcFront leaves the back face alone');
    assert.equal(gl.getParameter(gl.STENCIL_BACK_PASS_DEPTH_FAIL), gl.INCR_WRAP);
    assert.equal(gl.getParameter(gl.STENCIL_BACK_PASS_DEPTH_PASS), gl.DECR_WRAP);
    assert.equal(gl.getParameter(gl.STENCIL_WRITEMASK), 0x7);
    assert.equal(gl.getParameter(gl.CULL_FACE_MODE), gl.FRONT);
    assert.deepEqual([...gl.getParameter(gl.COLOR_WRITEMASK)], [true, false, true, false]);
    assert.deepEqual([...gl.getParameter(gl.SCISSOR_BOX)], [1, 2, 3, 4]);
    assert.equal(gl.getParameter(gl.POLYGON_OFFSET_FACTOR), 1.5);
    state.push({ depth: { func: 'equal' } });
    assert.equal(gl.getParameter(gl.DEPTH_FUNC), gl.EQUAL);
    assert.equal(gl.getParameter(gl.DEPTH_WRITEMASK), false, 'a nested push inherits the fields it leaves out');
    state.pop();
    assert.equal(gl.getParameter(gl.DEPTH_FUNC), gl.GREATER);
    state.pop();
    assert.equal(gl.isEnabled(gl.DEPTH_TEST), false);
    assert.equal(gl.getParameter(gl.DEPTH_FUNC), gl.LESS);
    assert.equal(gl.getParameter(gl.DEPTH_WRITEMASK), true);
    assert.equal(gl.isEnabled(gl.STENCIL_TEST), false);
    assert.equal(gl.getParameter(gl.STENCIL_BACK_PASS_DEPTH_FAIL), gl.KEEP);
    assert.equal(gl.getParameter(gl.STENCIL_WRITEMASK), 0xff);
    assert.equal(gl.isEnabled(gl.BLEND), false);
    assert.equal(gl.isEnabled(gl.CULL_FACE), false);
    assert.deepEqual([...gl.getParameter(gl.COLOR_WRITEMASK)], [true, true, true, true]);
    assert.deepEqual([...gl.getParameter(gl.VIEWPORT)], [0, 0, 32, 32]);
    assert.equal(state.depth, 0);
  });

  test('popKeepingCull leaves culling on for the next draw of a run, and any push, pop or flush restores it', () => {
    const { gl, state } = device;
    const draw = { cull: { enabled: true, face: 'back', frontFace: 'ccw' } } as const;
    state.push({ depth: { test: true } });
    state.push(draw);
    state.popKeepingCull();
    assert.equal(gl.isEnabled(gl.CULL_FACE), true, 'culling stays as the run left it');
    assert.equal(state.current.cull.enabled, false, 'the state in effect is the popped-to one');
    const before = state.changes;
    state.push(draw);
    assert.equal(state.changes, before, 'the next draw of the run sends no culling');
    state.popKeepingCull();
    state.flush();
    assert.equal(gl.isEnabled(gl.CULL_FACE), false, 'flush sends what a draw without a push needs');
    state.push(draw);
    state.popKeepingCull();
    state.push({ blend: { enabled: true } });
    assert.equal(gl.isEnabled(gl.CULL_FACE), false, 'a push of other fields sends the culling in effect too');
    state.pop();
    state.push(draw);
    state.popKeepingCull();
    state.pop();
    assert.equal(gl.isEnabled(gl.CULL_FACE), false, 'an ordinary pop restores culling');
    assert.equal(gl.isEnabled(gl.DEPTH_TEST), false);
    assert.equal(state.depth, 0);
  });

  test('a pop without push is an error, not a silent leak', () => {
    assert.throws(() => device.state.pop(), RenderStateStackError);
  });
});

describe('resources', () => {
  test('disposing every resource brings the live count back to zero', () => {
    const before = device.resources.count();
    const buffer = new GpuBuffer(device, 'vertex', new Float32Array(12));
    const texture = new GpuTexture(device, { width: 4, height: 4, format: 'rgba8' });
    const target = new RenderTarget(device, {
      width: 8,
      height: 8,
      color: ['rgba8', 'rgba16f'],
      depth: { format: 'depth24', sampled: true },
    });
    const program = new GpuProgram(device, vs, fs, 'flat');
    assert.equal(
      device.resources.count() - before,
      1 + 1 + 4 + 1,
      'the target owns two colour textures and a depth texture',
    );
    assert.ok(device.resources.byteSize() >= 48 + 64 + 8 * 8 * (4 + 8 + 4));
    for (const r of [buffer, texture, target, program]) r.dispose();
    buffer.dispose();
    assert.equal(device.resources.count(), before);
    assert.throws(() => program.use(), DisposedResourceError);
  });

  test('MRT works: a fragment shader writes two attachments (headless-gl drawBuffers fix)', () => {
    const { gl } = device;
    const target = new RenderTarget(device, { width: 4, height: 4, color: ['rgba8', 'rgba8'], depth: null });
    const mrt = new GpuProgram(
      device,
      vs,
      `#version 300 es
precision highp float;
layout(location = 0) out vec4 a;
layout(location = 1) out vec4 b;
void main() { a = vec4(1.0, 0.0, 0.0, 1.0); b = vec4(0.0, 0.0, 1.0, 1.0); }`,
      'mrt',
    );
    const quad = new GpuBuffer(device, 'vertex', new Float32Array([-1, -1, 0, 3, -1, 0, -1, 3, 0]));
    gl.bindFramebuffer(gl.FRAMEBUFFER, target.handle);
    device.state.push({ viewport: [0, 0, 4, 4] });
    mrt.use();
    gl.bindBuffer(gl.ARRAY_BUFFER, quad.handle);
    gl.enableVertexAttribArray(0);
    gl.vertexAttribPointer(0, 3, gl.FLOAT, false, 0, 0);
    gl.drawArrays(gl.TRIANGLES, 0, 3);
    const px = new Uint8Array(4);
    gl.readBuffer(gl.COLOR_ATTACHMENT1);
    gl.readPixels(1, 1, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px);
    assert.equal(gl.getError(), gl.NO_ERROR);
    assert.deepEqual([...px], [0, 0, 255, 255], 'second attachment holds the second output');
    device.state.pop();
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    for (const r of [target, mrt, quad]) r.dispose();
  });
});

describe('shader errors', () => {
  test('a compile error quotes the offending source line with its number', () => {
    const broken = fs.replace('fragColor = uColor;', 'fragColor = uColour;');
    let e: ShaderCompileError | undefined;
    try {
      new GpuProgram(device, vs, broken, 'broken');
    } catch (error) {
      e = error as ShaderCompileError;
    }
    assert.ok(e instanceof ShaderCompileError, 'compiling a broken shader throws ShaderCompileError');
    console.log(e.message);
    assert.match(e.message, /fragment shader of program "broken" failed to compile/);
    assert.match(e.message, />\s+5 \| void main\(\) \{ fragColor = uColour; \}/);
    assert.equal(device.resources.count('program'), 0, 'a failed program leaves nothing registered');
  });
});
