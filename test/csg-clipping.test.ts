import assert from 'node:assert/strict';
import { after, describe, test } from 'node:test';
import { renderCSG, type CSGOptions } from '../src/csg/render-csg.js';
import { shadeCSG, shadeNearCaps } from '../src/csg/shading-pass.js';
import { RenderTarget } from '../src/gl/framebuffer.js';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { GpuProgram } from '../src/gl/program.js';
import { camera, compare, depthEncodingShaders, gpuPrimitives, referenceDepth, widgetScene, type Camera, type ScenePrimitive } from './csg-fixtures.js';

/** A device of one size with the two read-back programs and a target with a sampled depth attachment, made on first use. */
function makeRig(size: number) {
  const device = createHeadlessDevice(size, size);
  const shading = new GpuProgram(device, depthEncodingShaders.vertex, depthEncodingShaders.fragment, 'test depth encoding');
  // Reads the depth attachment directly, so near-plane caps (which no shading pass can reach) are seen too.
  const depthCopy = new GpuProgram(device, `#version 300 es
void main() { gl_Position = vec4(vec2(float((gl_VertexID & 1) << 2), float((gl_VertexID & 2) << 1)) - 1.0, 0.0, 1.0); }`, `#version 300 es
precision highp float;
uniform highp sampler2D uDepth;
out vec4 fragColor;
void main() {
  float z = texelFetch(uDepth, ivec2(gl_FragCoord.xy), 0).r;
  uint d = uint(z * 16777215.0 + 0.5);
  fragColor = vec4(float((d >> 16) & 255u), float((d >> 8) & 255u), float(d & 255u), z < 1.0 ? 255.0 : 0.0) / 255.0;
}`, 'test depth copy');
  const target = new RenderTarget(device, { width: size, height: size, color: ['rgba8'], depth: { format: 'depth24-stencil8', sampled: true } });
  return { size, device, shading, depthCopy, target };
}
const rigs = new Map<number, ReturnType<typeof makeRig>>();
const rig = (size: number) => rigs.get(size) ?? rigs.set(size, makeRig(size)).get(size)!;
after(() => { for (const r of rigs.values()) r.device.dispose(); });

function check(name: string, scene: ScenePrimitive[], cam: Camera, options: CSGOptions, size = 160) {
  const { device, shading, depthCopy, target } = rig(size);
  const { gl } = device;
  const primitives = gpuPrimitives(device, scene, cam);
  const ref = referenceDepth(scene, cam, size, size);
  gl.bindFramebuffer(gl.FRAMEBUFFER, target.handle);
  device.state.push({ depth: { write: true }, colorMask: [true, true, true, true], stencil: { writeMask: 0xff } });
  gl.clearColor(0, 0, 0, 0);
  gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT | gl.STENCIL_BUFFER_BIT);
  device.state.pop();
  const report = renderCSG(device, primitives, options);
  assert.equal(gl.getParameter(gl.FRAMEBUFFER_BINDING), target.handle, 'the caller\'s framebuffer stays bound');
  shadeCSG(device, () => {
    shading.use();
    for (const p of primitives) { shading.set({ uTransform: p.transform }); p.draw(gl); }
  });
  shadeNearCaps(device, [0, 0, 0, 1]);
  const shaded = device.readPixels();
  gl.bindFramebuffer(gl.FRAMEBUFFER, null);
  depthCopy.use();
  depthCopy.setTexture('uDepth', target.depthTexture!.handle);
  gl.drawArrays(gl.TRIANGLES, 0, 3);
  const depth = device.readPixels();
  const c = compare(depth, ref);
  let caps = 0, unshaded = 0, capsShaded = 0;
  for (let i = 0; i < size * size; i++) {
    if (ref.depth[i] === 0) { caps++; if (shaded[i * 4 + 3]! > 0) capsShaded++; }
    else if (!Number.isNaN(ref.depth[i]!) && depth[i * 4 + 3]! > 0 && shaded[i * 4 + 3] === 0) unshaded++;
  }
  console.log(`${name} [${report.algorithm}${report.variant ? `/${report.variant}` : ''}, ${report.depthComplexity}, clamp ${report.depthClamp}]: mismatch ${(c.mismatch * 100).toFixed(3)} % (${c.mismatchPixels} px of ${c.covered} covered, ${caps} cap px), ` +
    `depth error max ${c.maxDepthError.toExponential(2)} rms ${c.rmsDepthError.toExponential(2)}; EQUAL shading missed ${unshaded} non-cap px, shadeNearCaps filled ${capsShaded} of ${caps} cap px`);
  assert.equal(report.depthClamp, device.capabilities.depthClamp ? 'native' : 'emulated');
  assert.ok(c.mismatch <= 0.005, `coverage mismatch ${(c.mismatch * 100).toFixed(3)} %`);
  assert.ok(c.maxDepthError < 1e-4, `max depth error ${c.maxDepthError}`);
  assert.ok(unshaded <= c.covered * 0.002, `${unshaded} pixels fail the EQUAL shading pass`);
  assert.ok(caps - capsShaded <= caps * 0.02, `${caps - capsShaded} cap pixels left unshaded`);
  return { caps };
}

describe('primitives cut by the near plane, camera inside primitives (§7.1.3)', () => {
  for (const algorithm of ['goldfeather', 'scs'] as const) {
    for (const depthComplexity of ['none', 'stencil', 'occlusion-query'] as const) {
      test(`${algorithm} + ${depthComplexity}: the near plane slicing the widget leaves a cap at the near plane, as the ray caster sees it`, () => {
        const { caps } = check('near cut', widgetScene(), camera([0.4, 0.3, 3.2], 1, 2.3, 10), { algorithm, depthComplexity });
        assert.ok(caps > 500, 'the view has a sizeable cap');
      });
    }
    test(`${algorithm} + stencil at 512²: the bore walls graze the near plane, where the clamped and the exact pass disagree most`, () => {
      // Layered Goldfeather matched the layer's depth within 2^-20 only: 115 px outside the band showed the farther wall (error 0.45).
      check('near cut 512', widgetScene(), camera([0.4, 0.3, 3.2], 1, 2.3, 10), { algorithm, depthComplexity: 'stencil' }, 512);
    });
    test(`${algorithm}: camera inside the sphere and a subtracted cylinder looks down the hole`, () => {
      check('inside', widgetScene(), camera([0.05, 0.02, 1.2], 1, 0.05, 10, [0.3, 0.2, 0]), { algorithm });
    });
  }
});
