/**
 * CSG in the scene graph shaded during renderCSG's visibility transfer: a carved block
 * under PBR shading, shaded in the transfer, against the same block whose PBR material
 * has an alpha cutoff of 0 (it discards nothing, but a program that may discard is shaded
 * with depth EQUAL after renderCSG): the two images are the same but for pixels where
 * two faces lie at exactly the same depth; and a textured block lit by four lights with
 * merged soft shadow lookups, whose program would need more texture units with the
 * visibility test than many browsers have, is shaded after renderCSG and drawn whole.
 */
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { after, describe, test } from 'node:test';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { renderCSGSceneFile } from './helpers/csg-scene-file.js';
import { differingPixels } from './helpers/image-compare.js';

const size = 192;
const device = createHeadlessDevice(size, size);
after(() => device.dispose());

const camera = {
  type: 'perspective',
  fovY: 0.8,
  near: 0.1,
  far: 100,
  position: [3, 3.2, 4.5],
  target: [0, 0.5, 0],
};
const floor = {
  type: 'group',
  children: [
    { type: 'transform', rotate: { angle: -Math.PI / 2, axis: [1, 0, 0] } },
    {
      type: 'shape',
      name: 'floor',
      geometry: { type: 'plane', width: 8, height: 8 },
      material: { diffuse: [0.75, 0.74, 0.7] },
    },
  ],
};
const block = {
  type: 'csg-subtraction',
  name: 'carved block',
  left: { type: 'csg-primitive', name: 'block', children: [{ type: 'shape', geometry: { type: 'box', size: 1.4 } }] },
  right: {
    type: 'csg-union',
    left: {
      type: 'csg-primitive',
      name: 'ball',
      children: [
        { type: 'transform', translate: [0.45, 0.45, 0.45] },
        { type: 'shape', geometry: { type: 'sphere', radius: 0.75, widthSegments: 48, heightSegments: 24 } },
      ],
    },
    right: {
      type: 'csg-primitive',
      name: 'drill',
      children: [{ type: 'shape', geometry: { type: 'cylinder', radius: 0.3, height: 2, radialSegments: 40 } }],
    },
  },
};

function render(name: string, lights: object[], blockAttributes: object[]) {
  const file = {
    name,
    background: [0.1, 0.11, 0.14, 1],
    camera,
    children: [
      { type: 'ambient-light', intensity: 0.12 },
      ...lights,
      floor,
      {
        type: 'group',
        children: [
          ...blockAttributes,
          { type: 'material', diffuse: [0.9, 0.6, 0.2], specular: [0.4, 0.4, 0.4], shininess: 40 },
          { type: 'transform', translate: [0, 0.8, 0] },
          block,
        ],
      },
    ],
  };
  return renderCSGSceneFile(device, file, join('csg-scene-shade-in-transfer', `${name}.png`));
}

describe('CSG in the scene graph shaded during the transfer', () => {
  const sun = { type: 'directional-light', id: 'sun', direction: [-0.5, -1, -0.3], intensity: 1 };

  test('a PBR block in the transfer gives the image of the EQUAL pass (alpha cutoff 0)', () => {
    const fused = render('pbr-in-transfer', [sun], [{ type: 'pbr-shading', metallic: 0.3, roughness: 0.4 }]);
    const equal = render(
      'pbr-equal-pass',
      [sun],
      [{ type: 'pbr-shading', metallic: 0.3, roughness: 0.4, alphaCutoff: 0 }],
    );
    const differ = differingPixels(fused.pixels, equal.pixels, { alpha: true });
    let solid = 0;
    for (let i = 0; i < fused.pixels.length; i += 4) if (fused.pixels[i]! > 120 && fused.pixels[i + 2]! < 90) solid++;
    console.log(`${differ} px differ; the block's orange covers ${solid} px; ${fused.note}`);
    assert.equal(fused.inTransfer, 1, 'the product shaded during the transfer');
    assert.equal(equal.inTransfer, 0, 'with an alpha cutoff, shaded after renderCSG');
    assert.ok(solid > 2000, `the block shows (${solid} px)`);
    assert.ok(differ <= 8, `${differ} px differ`);
  });

  test('four merged soft shadow lookups and a texture: shaded after renderCSG, the block drawn whole', () => {
    const spot = (id: string, x: number, z: number) => ({
      type: 'spot-light',
      id,
      position: [x, 5, z],
      direction: [-x, -5, -z],
      angle: 0.6,
      intensity: 0.5,
      shadow: { technique: 'soft-shadow-map', mapSize: 256 },
    });
    const ids = ['l0', 'l1', 'l2', 'l3'];
    const spots = [spot('l0', 3, 3), spot('l1', -3, 3), spot('l2', 3, -3), spot('l3', -3, -3)];
    const texel = [255, 255, 255, 255];
    const texture = { type: 'texture', width: 2, height: 2, data: [...texel, ...texel, ...texel, ...texel] };
    const lights = [
      ...spots,
      ...ids.flatMap((light) => [
        { type: 'shadowed', light },
        { type: 'shadow-casting', light },
      ]),
    ];
    const textured = render('soft4-textured', lights, [texture]);
    const plain = render('soft4-untextured', lights, []);
    const differ = differingPixels(textured.pixels, plain.pixels, { alpha: true });
    console.log(`a white texture against none: ${differ} px differ; ${textured.note}`);
    assert.equal(textured.inTransfer, 0, 'four merged shadow lookups: shaded after renderCSG');
    assert.ok(differ <= 8, `${differ} px differ: the textured block is drawn as the untextured one`);
  });
});
