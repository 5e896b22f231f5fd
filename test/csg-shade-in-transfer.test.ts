/**
 * renderCSG's `shade` option on OpenCSG's exact scenes: shading each product during its
 * visibility transfer, with no EQUAL pass after it, gives the very depth-encoded image of
 * the EQUAL pass (shadeCSG) and shows the primitive the ray tracer sees at each pixel;
 * the caller's colour mask and stencil hold in the pass; a program without the
 * visibility test is refused by name and leaves the context usable; the texture units the
 * test samples from are given back.
 */
import assert from 'node:assert/strict';
import { describe, test } from 'node:test';
import { csgVisibilityUnits, renderCSG, CSGError, type Primitive } from '../src/csg/index.js';
import { reference, rig } from './csg-check.js';
import { csgSettings, gpuPrimitives, opencsgCases, releasePrimitives } from './csg-fixtures.js';
import { compare, compareIds } from './csg-reference.js';
import { GpuProgram } from '../src/gl/program.js';
import { compileProgram, depthEncodingShaders, withVisibility } from './csg-harness.js';
import { exactCases } from './opencsg-exact-matrix.js';
import { differingPixels } from './helpers/image-compare.js';

const settings = new Set(['auto', 'SCS', 'SCS+OQ', 'GF', 'GF layered', 'GF layered+OQ']);

describe("shading during the transfer, on OpenCSG's exact scenes", () => {
  for (const c of exactCases()) {
    const chosen = c.settings.filter((s) => settings.has(s.label));
    if (chosen.length === 0) continue;
    test(`${c.scene} ${c.camera}, ${c.size}²: ${chosen.map((s) => s.label).join(', ')}: the EQUAL pass's image, ≤ 0.1 % against the ray tracer`, () => {
      const { device, harness } = rig(c.size);
      const ref = reference(c.products, c.view, c.size);
      const gpu = c.products.map((p) => gpuPrimitives(device, p, c.view));
      try {
        for (const s of chosen) {
          harness.render(gpu, s.options);
          const equal = harness.render(gpu, s.options);
          harness.renderShadingInTransfer(gpu, s.options);
          const fused = harness.renderShadingInTransfer(gpu, s.options);
          const shaded = differingPixels(equal.shaded, fused.shaded, { alpha: true });
          const error = compare(fused.shaded, ref);
          const idError = compareIds(fused.ids, ref);
          console.log(
            `${c.scene} ${c.camera} ${s.label}: ${shaded} px of the shaded image differ from the EQUAL pass's; mismatch ${(error.mismatch * 100).toFixed(3)} %, ID mismatch ${(idError.mismatch * 100).toFixed(3)} % (EQUAL pass: ${(compareIds(equal.ids, ref).mismatch * 100).toFixed(3)} %); ran ${fused.reports[0]!.algorithm}`,
          );
          assert.equal(shaded, 0, 'shaded image differs from the EQUAL pass');
          assert.ok(error.mismatch <= 0.001, `mismatch ${error.mismatch}`);
          assert.ok(idError.mismatch <= 0.001, `ID mismatch ${idError.mismatch}`);
        }
      } finally {
        for (const p of gpu) releasePrimitives(device.gl, p);
      }
    });
  }
});

describe('shading during the transfer where the near plane cuts the solid', () => {
  // Widget cut by the near plane: the transfer's exact pass is shaded, its clamped pass writes the caps' depth only.
  const size = 128;
  test(`Widget cut by the near plane, ${size}²: every setting gives the EQUAL pass's image and IDs`, () => {
    const c = opencsgCases['near cut'];
    const { device, harness } = rig(size);
    const products = c.products();
    const view = c.camera();
    const ref = reference(products, view, size);
    const gpu = products.map((p) => gpuPrimitives(device, p, view));
    try {
      for (const s of csgSettings.filter((x) => settings.has(x.label))) {
        const equal = harness.render(gpu, s.options);
        const fused = harness.renderShadingInTransfer(gpu, s.options);
        const shaded = differingPixels(equal.shaded, fused.shaded, { alpha: true });
        const ids = differingPixels(equal.ids, fused.ids, { alpha: true });
        const error = compare(fused.shaded, ref);
        console.log(
          `near cut ${s.label}: ${shaded} px of the shaded and ${ids} px of the ID image differ from the EQUAL pass's; mismatch ${(error.mismatch * 100).toFixed(3)} %, depth clamp ${fused.reports[0]!.depthClamp}`,
        );
        assert.notEqual(fused.reports[0]!.depthClamp, 'off');
        assert.equal(shaded, 0);
        assert.equal(ids, 0);
      }
    } finally {
      for (const p of gpu) releasePrimitives(device.gl, p);
    }
  });
});

describe('the shading pass inside renderCSG', () => {
  const basic = () => exactCases().find((x) => x.scene === 'Basic' && x.camera === 'outside_rot0')!;

  test("honours the caller's colour mask, refuses a stencil test, gives back the visibility test's texture units, the active unit and the device's program cache", () => {
    const c = basic();
    const { device, harness } = rig(c.size);
    const { gl } = device;
    const gpu = c.products.map((p) => gpuPrimitives(device, p, c.view));
    const program = compileProgram(gl, depthEncodingShaders.vertex, withVisibility(depthEncodingShaders.fragment));
    let uTransform = gl.getUniformLocation(program, 'uTransform');
    const marker = gl.createTexture()!;
    const pixels = new Uint8Array(c.size * c.size * 4);
    const frame = (change: Parameters<typeof device.state.push>[0]) => {
      gl.bindFramebuffer(gl.FRAMEBUFFER, harness.framebuffer);
      device.state.push({ depth: { write: true }, colorMask: [true, true, true, true], stencil: { writeMask: 0xff } });
      gl.clearColor(0, 0, 0, 0);
      gl.clearStencil(0);
      gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT | gl.STENCIL_BUFFER_BIT);
      device.state.pop();
      device.state.push(change);
      for (const product of gpu)
        renderCSG(device, product, {
          algorithm: 'scs',
          shade: (g, p, visibility) => {
            g.useProgram(program);
            visibility.use(program);
            g.uniformMatrix4fv(uTransform, false, Float32Array.from(p.transform));
            p.draw(g);
          },
        });
      device.state.pop();
      gl.readPixels(0, 0, c.size, c.size, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
      gl.bindFramebuffer(gl.FRAMEBUFFER, null);
      return pixels.slice();
    };
    try {
      const full = frame({ colorMask: [true, true, true, true] });
      let covered = 0;
      for (let i = 3; i < full.length; i += 4) if (full[i]! > 0) covered++;
      assert.ok(covered > 1000, `${covered} px shaded`);

      const masked = frame({ colorMask: [false, false, false, false] });
      assert.equal(masked.filter((v) => v !== 0).length, 0, 'colour written under a closed colour mask');

      // Under the caller's stencil test the transfer, which writes depth whatever the stencil holds, cannot shade.
      gl.bindFramebuffer(gl.FRAMEBUFFER, harness.framebuffer);
      device.state.push({ stencil: { test: true, func: ['equal', 1, 0xff] } });
      try {
        assert.throws(
          () => renderCSG(device, gpu[0]!, { algorithm: 'scs', shade: () => {} }),
          (e: unknown) => e instanceof CSGError && /stencil test on/.test(e.message) && /shadeCSG/.test(e.message),
        );
      } finally {
        device.state.pop();
      }
      gl.bindFramebuffer(gl.FRAMEBUFFER, null);
      assert.equal(gl.getError(), gl.NO_ERROR);
      const after = frame({ colorMask: [true, true, true, true] });
      assert.equal(differingPixels(full, after, { alpha: true }), 0, 'the image after the refusal');

      for (const unit of csgVisibilityUnits) {
        gl.activeTexture(gl.TEXTURE0 + unit);
        gl.bindTexture(gl.TEXTURE_2D, marker);
      }
      gl.activeTexture(gl.TEXTURE0);
      device.boundProgram = program;
      frame({});
      assert.equal(device.boundProgram, undefined, "the device's bound-program cache is cleared");

      // A program linked again between calls has new uniform locations: the next call looks them up.
      gl.linkProgram(program);
      uTransform = gl.getUniformLocation(program, 'uTransform');
      const relinked = frame({ colorMask: [true, true, true, true] });
      assert.equal(gl.getError(), gl.NO_ERROR, 'no GL error after the relink');
      assert.equal(differingPixels(full, relinked, { alpha: true }), 0, 'the image after the relink');

      // visibility.use() leaves the active texture unit where shade put it.
      const active: number[] = [];
      gl.bindFramebuffer(gl.FRAMEBUFFER, harness.framebuffer);
      renderCSG(device, gpu[0]!, {
        algorithm: 'scs',
        shade: (g, p, visibility) => {
          g.useProgram(program);
          g.activeTexture(g.TEXTURE3);
          visibility.use(program);
          active.push(g.getParameter(g.ACTIVE_TEXTURE) as number);
          g.uniformMatrix4fv(uTransform, false, Float32Array.from(p.transform));
          p.draw(g);
        },
      });
      gl.bindFramebuffer(gl.FRAMEBUFFER, null);
      assert.ok(active.length > 0);
      assert.deepEqual(new Set(active), new Set([gl.TEXTURE3]));
      for (const unit of csgVisibilityUnits) {
        gl.activeTexture(gl.TEXTURE0 + unit);
        assert.equal(gl.getParameter(gl.TEXTURE_BINDING_2D), marker, `texture unit ${unit} given back`);
        gl.bindTexture(gl.TEXTURE_2D, null);
      }
      gl.activeTexture(gl.TEXTURE0);
    } finally {
      gl.deleteProgram(program);
      gl.deleteTexture(marker);
      for (const p of gpu) releasePrimitives(gl, p);
    }
  });

  test("a GpuProgram with 14 samplers of its own: the test's textures go to the units it gave them, not over its own", () => {
    const c = basic();
    const { device, harness } = rig(c.size);
    const { gl } = device;
    const gpu = c.products.map((p) => gpuPrimitives(device, p, c.view));
    const own = Array.from({ length: 14 }, (_, k) => `uOwn${k}`);
    // Declared after the test's samplers, so the program numbers its own from unit 2 on, through 14 and 15.
    // Sampled and scaled by a uniform 0, so every sampler stays active and the image stays the depth encoding.
    const fragment = withVisibility(depthEncodingShaders.fragment)
      .replace(
        'void main() {',
        `uniform float uZero;\n${own.map((n) => `uniform sampler2D ${n};`).join('\n')}\nvoid main() {`,
      )
      .replace(/\}\s*$/, `  fragColor.r += uZero * (${own.map((n) => `texture(${n}, vec2(0.5)).r`).join(' + ')});\n}`);
    const program = new GpuProgram(device, depthEncodingShaders.vertex, fragment, 'fourteen samplers');
    const white = gl.createTexture()!;
    gl.bindTexture(gl.TEXTURE_2D, white);
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA, 1, 1, 0, gl.RGBA, gl.UNSIGNED_BYTE, new Uint8Array([255, 255, 255, 255]));
    gl.bindTexture(gl.TEXTURE_2D, null);
    try {
      const reference = harness.render(gpu, { algorithm: 'scs' });
      gl.bindFramebuffer(gl.FRAMEBUFFER, harness.framebuffer);
      device.state.push({ depth: { write: true }, colorMask: [true, true, true, true] });
      gl.clearColor(0, 0, 0, 0);
      gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
      device.state.pop();
      for (const product of gpu)
        renderCSG(device, product, {
          algorithm: 'scs',
          shade: (g, p, visibility) => {
            program.use();
            visibility.use(program);
            // The program's own textures bound after the test's, as a shader binds its maps.
            for (const n of own) program.setTexture(n, white);
            program.set({ uTransform: p.transform, uZero: 0 });
            p.draw(g);
          },
        });
      const pixels = new Uint8Array(c.size * c.size * 4);
      gl.readPixels(0, 0, c.size, c.size, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
      gl.bindFramebuffer(gl.FRAMEBUFFER, null);
      const differ = differingPixels(pixels, reference.shaded, { alpha: true });
      console.log(`14 samplers of its own: ${differ} px differ from the EQUAL pass's image`);
      assert.equal(gl.getError(), gl.NO_ERROR);
      assert.equal(differ, 0);
    } finally {
      program.dispose();
      gl.deleteTexture(white);
      for (const p of gpu) releasePrimitives(gl, p);
    }
  });

  test('a program without the visibility test is refused by name, and the next call renders as before', () => {
    const c = basic();
    const { device, harness } = rig(c.size);
    const { gl } = device;
    const gpu = c.products.map((p) => gpuPrimitives(device, p, c.view));
    const plain = compileProgram(gl, depthEncodingShaders.vertex, depthEncodingShaders.fragment);
    try {
      const before = harness.render(gpu, { algorithm: 'scs' });
      gl.bindFramebuffer(gl.FRAMEBUFFER, harness.framebuffer);
      assert.throws(
        () =>
          renderCSG(device, gpu[0]!, {
            algorithm: 'scs',
            shade: (g, _p: Primitive, visibility) => {
              g.useProgram(plain);
              visibility.use(plain);
            },
          }),
        (e: unknown) => e instanceof CSGError && /csgIds/.test(e.message) && /csgVisibilityGLSL/.test(e.message),
      );
      gl.bindFramebuffer(gl.FRAMEBUFFER, null);
      assert.equal(gl.getError(), gl.NO_ERROR);
      const after = harness.render(gpu, { algorithm: 'scs' });
      assert.equal(differingPixels(before.shaded, after.shaded, { alpha: true }), 0, 'the image after the refusal');
      assert.throws(
        () => renderCSG(device, gpu[0]!, { shade: 'yes' as never }),
        (e: unknown) => e instanceof CSGError && /shade must be a function/.test(e.message),
      );
      const depth = gl.createTexture()!;
      assert.throws(
        () => renderCSG(device, gpu[0]!, { behind: { depth }, shade: () => {} }),
        (e: unknown) => e instanceof CSGError && /behind with shade/.test(e.message),
      );
      gl.deleteTexture(depth);
    } finally {
      gl.deleteProgram(plain);
      for (const p of gpu) releasePrimitives(gl, p);
    }
  });
});
