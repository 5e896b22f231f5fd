/**
 * Beyond OpenCSG's limits (§7.1.3): primitives cut by the near plane render with a
 * cap at the near plane, and a camera inside primitives sees the product, on
 * headless-gl (depth clamping emulated: no EXT_depth_clamp there). The depth
 * attachment is compared directly, since no shading pass reaches the caps.
 */
import assert from 'node:assert/strict';
import { describe, test } from 'node:test';
import { checkProduct, rig } from './csg-check.js';
import { views, widgetScene } from './csg-fixtures.js';

const { device } = rig(160);

describe('primitives cut by the near plane, camera inside primitives (§7.1.3)', () => {
  const clamp = device.capabilities.depthClamp ? 'native' : 'emulated';
  for (const algorithm of ['goldfeather', 'scs'] as const) {
    for (const depthComplexity of ['none', 'stencil', 'occlusion-query'] as const) {
      test(`${algorithm} + ${depthComplexity}: the near plane slicing the widget leaves a cap at the near plane, as the ray caster sees it`, () => {
        const r = checkProduct('near cut', widgetScene(), views.nearCut(), { algorithm, depthComplexity });
        assert.equal(r.reports[0]!.depthClamp, clamp);
        assert.ok(r.ref.caps > 500, 'the view has a sizeable cap');
      });
    }
    test(`${algorithm} + stencil at 512²: the bore walls graze the near plane, where the clamped and the exact pass disagree most`, () => {
      // Layered Goldfeather matched the layer's depth within 2^-20 only: 115 px outside the band showed the farther wall (error 0.45).
      checkProduct(
        'near cut 512',
        widgetScene(),
        views.nearCut(),
        { algorithm, depthComplexity: 'stencil' },
        { size: 512 },
      );
    });
    test(`${algorithm}: camera inside the sphere and a subtracted cylinder looks down the hole`, () => {
      const r = checkProduct('inside', widgetScene(), views.inside(), { algorithm });
      assert.equal(r.reports[0]!.depthClamp, clamp);
    });
  }
});
