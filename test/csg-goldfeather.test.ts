import assert from 'node:assert/strict';
import { describe, test } from 'node:test';
import { renderCSG } from '../src/csg/render-csg.js';
import { checkProduct, rig } from './csg-check.js';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { basicScene, concaveScene, gpuPrimitives, views, widgetScene } from './csg-fixtures.js';
import { compileProgram, depthEncodingShaders } from './csg-harness.js';

const size = 160;
const { device } = rig(size);
const identity = new Float32Array([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]);

describe('Goldfeather (convex primitives, stencil parity)', () => {
  test('basic: two spheres intersected minus an ellipsoid matches the ray-cast reference', () => {
    assert.equal(
      checkProduct('basic', basicScene(), views.overview(), { algorithm: 'goldfeather' }).reports[0]!.algorithm,
      'goldfeather',
    );
  });
  test('widget: sphere ∩ cube − 3 cylinders matches the ray-cast reference', () => {
    assert.equal(
      checkProduct('widget', widgetScene(), views.overview(), { algorithm: 'goldfeather' }).reports[0]!.algorithm,
      'goldfeather',
    );
  });
});

describe('renderCSG leaves the context as it found it', () => {
  const cam = views.overview();
  const glParameters = (gl: WebGL2RenderingContext): Record<string, unknown> => {
    const names = [
      'DEPTH_TEST',
      'DEPTH_FUNC',
      'DEPTH_WRITEMASK',
      'DEPTH_RANGE',
      'STENCIL_TEST',
      'STENCIL_FUNC',
      'STENCIL_REF',
      'STENCIL_VALUE_MASK',
      'STENCIL_FAIL',
      'STENCIL_PASS_DEPTH_FAIL',
      'STENCIL_PASS_DEPTH_PASS',
      'STENCIL_BACK_FUNC',
      'STENCIL_BACK_REF',
      'STENCIL_BACK_VALUE_MASK',
      'STENCIL_BACK_FAIL',
      'STENCIL_BACK_PASS_DEPTH_FAIL',
      'STENCIL_BACK_PASS_DEPTH_PASS',
      'STENCIL_WRITEMASK',
      'STENCIL_BACK_WRITEMASK',
      'COLOR_WRITEMASK',
      'BLEND',
      'BLEND_EQUATION_RGB',
      'BLEND_EQUATION_ALPHA',
      'BLEND_SRC_RGB',
      'BLEND_DST_RGB',
      'BLEND_SRC_ALPHA',
      'BLEND_DST_ALPHA',
      'BLEND_COLOR',
      'CULL_FACE',
      'CULL_FACE_MODE',
      'FRONT_FACE',
      'POLYGON_OFFSET_FILL',
      'POLYGON_OFFSET_FACTOR',
      'POLYGON_OFFSET_UNITS',
      'SCISSOR_TEST',
      'SCISSOR_BOX',
      'VIEWPORT',
      'FRAMEBUFFER_BINDING',
      'READ_FRAMEBUFFER_BINDING',
      'CURRENT_PROGRAM',
      'VERTEX_ARRAY_BINDING',
      'ARRAY_BUFFER_BINDING',
      'RENDERBUFFER_BINDING',
      'ACTIVE_TEXTURE',
      'TEXTURE_BINDING_2D',
      'COLOR_CLEAR_VALUE',
      'DEPTH_CLEAR_VALUE',
      'STENCIL_CLEAR_VALUE',
      'UNPACK_ALIGNMENT',
      'PACK_ALIGNMENT',
      'PACK_ROW_LENGTH',
      'PACK_SKIP_ROWS',
      'PACK_SKIP_PIXELS',
    ] as const;
    const out: Record<string, unknown> = {};
    for (const n of names) {
      const v = gl.getParameter(gl[n]) as unknown;
      out[n] = ArrayBuffer.isView(v) || Array.isArray(v) ? Array.from(v as ArrayLike<unknown>) : v;
    }
    for (const unit of [0, 1]) {
      gl.activeTexture(gl.TEXTURE0 + unit);
      out[`TEXTURE${unit}_BINDING_2D`] = gl.getParameter(gl.TEXTURE_BINDING_2D);
    }
    gl.activeTexture(out.ACTIVE_TEXTURE as number);
    return out;
  };

  for (const [algorithm, depthComplexity] of [
    ['goldfeather', 'none'],
    ['scs', 'none'],
    ['goldfeather', 'stencil'],
    ['scs', 'occlusion-query'],
  ] as const) {
    test(`${algorithm} + ${depthComplexity} depth complexity: every GL parameter is restored, and colour and stencil are untouched (bare context)`, () => {
      const { gl } = device;
      const primitives = gpuPrimitives(device, widgetScene(), cam);
      // A caller's own, non-default state, set behind the library's back on a bare context.
      const userProgram = compileProgram(gl, depthEncodingShaders.vertex, depthEncodingShaders.fragment);
      gl.useProgram(userProgram);
      gl.uniformMatrix4fv(gl.getUniformLocation(userProgram, 'uTransform'), false, identity);
      const userVao = gl.createVertexArray();
      const userTexture = gl.createTexture();
      gl.clearColor(0.2, 0.4, 0.6, 1);
      gl.clearStencil(0x5a);
      gl.clearDepth(1);
      gl.depthMask(true);
      gl.colorMask(true, true, true, true);
      gl.stencilMask(0xff);
      gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT | gl.STENCIL_BUFFER_BIT);
      gl.useProgram(userProgram);
      gl.bindVertexArray(userVao);
      gl.activeTexture(gl.TEXTURE1);
      gl.bindTexture(gl.TEXTURE_2D, userTexture);
      gl.activeTexture(gl.TEXTURE3);
      gl.bindTexture(gl.TEXTURE_2D, userTexture);
      gl.enable(gl.BLEND);
      gl.blendFunc(gl.SRC_ALPHA, gl.ONE_MINUS_SRC_ALPHA);
      gl.enable(gl.CULL_FACE);
      gl.cullFace(gl.FRONT);
      gl.enable(gl.DEPTH_TEST);
      gl.depthFunc(gl.LEQUAL);
      gl.stencilFunc(gl.GEQUAL, 3, 0x0f);
      gl.stencilMask(0x3c);
      gl.clearColor(0.9, 0.1, 0.3, 0.5);
      gl.clearDepth(0.25);
      gl.clearStencil(7);
      gl.pixelStorei(gl.UNPACK_ALIGNMENT, 8);
      // The library's readbacks (an odd-width ID rectangle) must not run under the caller's pack alignment.
      gl.pixelStorei(gl.PACK_ALIGNMENT, 8);
      const before = glParameters(gl);
      const colourBefore = device.readPixels();
      const report = renderCSG(gl, primitives, { algorithm, depthComplexity });
      const afterward = glParameters(gl);
      const colourAfter = device.readPixels();
      assert.equal(gl.getError(), gl.NO_ERROR, 'no GL error');
      // headless-gl reports the VAO binding as a raw id that cannot be bound again (documented limit).
      assert.equal(
        afterward.VERTEX_ARRAY_BINDING,
        typeof before.VERTEX_ARRAY_BINDING === 'number' ? 0 : before.VERTEX_ARRAY_BINDING,
      );
      delete afterward.VERTEX_ARRAY_BINDING;
      delete before.VERTEX_ARRAY_BINDING;
      assert.deepEqual(afterward, before);
      assert.ok(report.draws > 0);
      assert.deepEqual(colourAfter, colourBefore, 'colour untouched');
      // Stencil untouched: count pixels with stencil == 0x5a by a stencil-tested draw.
      gl.disable(gl.BLEND);
      gl.disable(gl.CULL_FACE);
      gl.disable(gl.DEPTH_TEST);
      gl.enable(gl.STENCIL_TEST);
      gl.stencilFunc(gl.EQUAL, 0x5a, 0xff);
      gl.stencilMask(0);
      gl.clearColor(0, 0, 0, 0);
      gl.clear(gl.COLOR_BUFFER_BIT);
      gl.useProgram(userProgram);
      const quadVao = gl.createVertexArray();
      gl.bindVertexArray(quadVao);
      const buf = gl.createBuffer();
      gl.bindBuffer(gl.ARRAY_BUFFER, buf);
      gl.bufferData(gl.ARRAY_BUFFER, new Float32Array([-1, -1, 0, 3, -1, 0, -1, 3, 0]), gl.STATIC_DRAW);
      gl.enableVertexAttribArray(0);
      gl.vertexAttribPointer(0, 3, gl.FLOAT, false, 0, 0);
      gl.drawArrays(gl.TRIANGLES, 0, 3);
      const stencilProbe = device.readPixels();
      let kept = 0;
      for (let i = 3; i < stencilProbe.length; i += 4) if (stencilProbe[i]! > 0) kept++;
      console.log(`${algorithm}: ${kept} of ${size * size} pixels kept stencil 0x5a; ${report.draws} draws`);
      assert.equal(kept, size * size, 'stencil untouched');
      // Back to the device's known state for the other tests.
      gl.disable(gl.STENCIL_TEST);
      gl.stencilFunc(gl.ALWAYS, 0, 0xff);
      gl.stencilMask(0xff);
      gl.cullFace(gl.BACK);
      gl.depthFunc(gl.LESS);
      gl.blendFunc(gl.ONE, gl.ZERO);
      gl.pixelStorei(gl.UNPACK_ALIGNMENT, 4);
      gl.pixelStorei(gl.PACK_ALIGNMENT, 4);
      gl.clearDepth(1);
      gl.clearStencil(0);
      gl.bindVertexArray(null);
      for (const unit of [3, 1]) {
        gl.activeTexture(gl.TEXTURE0 + unit);
        gl.bindTexture(gl.TEXTURE_2D, null);
      }
      gl.activeTexture(gl.TEXTURE0);
    });
  }
});

describe('renderCSG keeps its offscreen targets bounded', () => {
  test('layered Goldfeather through growing viewports: the side targets are resized, not leaked', () => {
    const own = createHeadlessDevice(64, 64);
    const counts: { size: number; framebuffers: number; textures: number }[] = [];
    try {
      for (const size of [64, 96, 128, 160, 192]) {
        own.resize(size, size);
        const primitives = gpuPrimitives(own, concaveScene(), views.overview());
        for (let frame = 0; frame < 2; frame++)
          renderCSG(own, primitives, { algorithm: 'goldfeather', goldfeatherVariant: 'layered' });
        counts.push({
          size,
          framebuffers: own.resources.count('framebuffer'),
          textures: own.resources.count('texture'),
        });
      }
    } finally {
      own.dispose();
    }
    console.log(counts.map((c) => `${c.size}²: ${c.framebuffers} framebuffers, ${c.textures} textures`).join('\n'));
    const first = counts[0]!;
    for (const c of counts) {
      assert.equal(c.framebuffers, first.framebuffers, `framebuffers at ${c.size}²`);
      assert.equal(c.textures, first.textures, `textures at ${c.size}²`);
    }
  });
});
