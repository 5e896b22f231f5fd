/**
 * Open meshes from glTF (issue 11): real models often have holes and single-sided
 * parts. Shadow maps render their shadows — checked against the ray-traced hard-shadow
 * mask with the acceptance figure of test/shadows.test.ts (≤ 2 % of compared floor
 * pixels at 2048²) — and shadow volumes, which need a closed caster, are refused with
 * the ShadowTechniqueError naming the shape by its glTF node's name.
 *
 * Images: test/output/shadows/gltf-open-*.png (see test/shadows.test.ts for the colours).
 */
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { after, test } from 'node:test';
import { Document, WebIO } from '@gltf-transform/core';
import { loadGLTF } from '../src/gltf-node.js';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { plane } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import { DirectionalLight } from '../src/scene/light.js';
import { Scene } from '../src/scene/scene.js';
import { ShadowCasting, Shadowed } from '../src/scene/shadow.js';
import type { ShadowSettings } from '../src/scene/shadow-settings.js';
import { Shape } from '../src/scene/shape.js';
import { Transform } from '../src/scene/transform.js';
import { Renderer } from '../src/renderer.js';
import { ShadowTechniqueError } from '../src/techniques/shadows/technique-choice.js';
import { bunnyModel } from '../demos/shared/bunny-model.js';
import {
  compareShadowMasks,
  formatMaskComparison,
  glShadowMask,
  referenceMasks,
  renderLinear,
  shadowOutputDir,
  writeLinearPng,
  writeMaskImages,
} from './helpers/shadow-masks.js';
import { ReferenceRayTracer } from './reference/ray-tracer.js';

const size = 320;
const device = createHeadlessDevice(64, 64);
after(() => device.dispose());

/**
 * A GLB with two open meshes: the bunny with its lower fifth cut away (a hole where
 * its feet were), lifted off the floor, and a single-sided square awning.
 */
async function openModel(): Promise<Uint8Array> {
  const bunny = bunnyModel(1);
  const p = bunny.positions;
  const kept: number[] = [];
  for (let t = 0; t < bunny.triangleCount; t++) {
    const corners = [0, 1, 2].map((k) => bunny.vertexIndex(3 * t + k));
    if (corners.some((v) => p[3 * v + 1]! > 0.2)) kept.push(...corners);
  }
  const doc = new Document();
  const buffer = doc.createBuffer();
  const accessor = (type: 'VEC3' | 'SCALAR', array: Float32Array | Uint32Array) =>
    doc.createAccessor().setType(type).setBuffer(buffer).setArray(array);
  const fur = doc.createMaterial('fur').setBaseColorFactor([1, 1, 1, 1]).setMetallicFactor(0).setDoubleSided(true);
  const bunnyMesh = doc.createMesh('cut bunny').addPrimitive(
    doc
      .createPrimitive()
      .setAttribute('POSITION', accessor('VEC3', bunny.positions))
      .setAttribute('NORMAL', accessor('VEC3', bunny.normals!))
      .setIndices(accessor('SCALAR', Uint32Array.from(kept)))
      .setMaterial(fur),
  );
  const awningMesh = doc.createMesh('awning').addPrimitive(
    doc
      .createPrimitive()
      .setAttribute(
        'POSITION',
        accessor('VEC3', new Float32Array([-0.4, 0, -0.4, -0.4, 0, 0.4, 0.4, 0, 0.4, 0.4, 0, -0.4])),
      )
      .setAttribute('NORMAL', accessor('VEC3', new Float32Array([0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0])))
      .setIndices(accessor('SCALAR', new Uint32Array([0, 1, 2, 0, 2, 3])))
      .setMaterial(fur),
  );
  const scene = doc.createScene('open models');
  scene.addChild(doc.createNode('bunny').setTranslation([-0.5, 0.1, 0]).setMesh(bunnyMesh));
  scene.addChild(
    doc
      .createNode('awning')
      .setTranslation([0.5, 0.8, -0.6])
      .setRotation([0, 0, Math.sin(0.15), Math.cos(0.15)])
      .setMesh(awningMesh),
  );
  return new WebIO().writeBinary(doc);
}

const camera = new PerspectiveCamera({
  fovY: 0.8,
  position: [0.6, 2.6, 3.4],
  target: [0.1, 0.2, 0],
  near: 0.1,
  far: 20,
});
const floorMesh = plane({ width: 5, height: 5 });

/** The imported model casting, a floor receiving; without `Shadowed` for the unshadowed twin. */
async function build(shadow: Partial<ShadowSettings>, shadowed: boolean) {
  const model = await loadGLTF(await openModel());
  const light = new DirectionalLight({ name: 'sun', direction: [0.45, -1, 0.55], color: [1, 0, 0], shadow });
  const floor = new Shape(floorMesh, { name: 'floor', material: { diffuse: [1, 1, 1], specular: [0, 0, 0] } });
  const scene = new Scene(
    [
      light,
      new Group([new ShadowCasting({ light }), model.root]),
      new Group([...(shadowed ? [new Shadowed({ light })] : []), Transform.rotate(-Math.PI / 2, [1, 0, 0]), floor]),
    ],
    { background: [0, 0, 0, 1] },
  );
  return { scene, model, light };
}

test('the imported meshes are open: the bunny has a hole, the awning is one-sided', async () => {
  const { model } = await build({}, true);
  const [bunny, awning] = model.shapes;
  const b = bunny!.geometry.topology(),
    a = awning!.geometry.topology();
  console.log(
    `bunny: ${bunny!.geometry.triangleCount} triangles, ${b.openEdges} open edges; awning: ${a.openEdges} open edges`,
  );
  assert.equal(bunny!.name, 'bunny');
  assert.ok(!b.closed && b.openEdges >= 10);
  assert.ok(!a.closed && a.openEdges === 4);
});

test('shadow maps render the shadow of open glTF meshes, matching the ray-traced mask', async () => {
  const settings: Partial<ShadowSettings> = { technique: 'shadow-map', mapSize: 2048 };
  const declared = await build(settings, true);
  const renderer = new Renderer(device);
  try {
    const shadowedImage = renderLinear(device, renderer, declared.scene, camera, size, size);
    const explain = renderer.explain();
    assert.ok(explain.includes(`ShadowMapTechnique for ${declared.light.label()}`), explain);
    const unshadowedImage = renderLinear(device, renderer, (await build(settings, false)).scene, camera, size, size);
    const tracer = new ReferenceRayTracer(declared.scene);
    try {
      const image = tracer.render(camera, size, size);
      const name = (i: number) => tracer.triangles.instances[i]!.shape.name;
      const roles = { casts: (i: number) => name(i) !== 'floor', receives: (i: number) => name(i) === 'floor' };
      const light = { direction: [...declared.light.direction] as [number, number, number] };
      const masks = referenceMasks(tracer, image, light, roles, false);
      const c = compareShadowMasks(
        'gltf-open [shadow-map]',
        image,
        light,
        roles,
        masks,
        glShadowMask(shadowedImage, unshadowedImage, 0, { litMin: 1e-4, ratio: 0.5 }),
      );
      console.log(formatMaskComparison(c));
      const base = join(shadowOutputDir, 'gltf-open-shadow-map');
      writeLinearPng(`${base}-render.png`, shadowedImage);
      writeMaskImages(base, c);
      assert.ok(
        c.compared > 2000 && c.referenceShadowed > 800,
        `the view compares ${c.compared} pixels, ${c.referenceShadowed} shadowed: too few to tell`,
      );
      assert.ok(
        c.glShadowed > 0.5 * c.referenceShadowed,
        `GL shadows ${c.glShadowed} pixels, the reference ${c.referenceShadowed}`,
      );
      assert.ok(c.fraction <= 0.02, `${(c.fraction * 100).toFixed(3)}% of compared floor pixels differ (tolerance 2%)`);
      assert.equal(c.nonReceiverShadowed, 0);
    } finally {
      tracer.dispose();
    }
  } finally {
    renderer.dispose();
  }
});

test('shadow volumes refuse an open glTF mesh with a ShadowTechniqueError naming its node', async () => {
  const { scene } = await build({ technique: 'shadow-volume' }, true);
  const renderer = new Renderer(device);
  try {
    assert.throws(
      () => renderer.render(scene, camera),
      (error: unknown) => {
        assert.ok(error instanceof ShadowTechniqueError, String(error));
        console.log(`refused: ${error.message}`);
        assert.match(
          error.message,
          /DirectionalLight "sun" asks for shadow volumes, but caster Shape "bunny" is not a closed mesh \(\d+ open edges?/,
        );
        return true;
      },
    );
    // The scene and context stay usable: the same scene renders with shadow maps.
    const light = scene.children[0] as DirectionalLight;
    light.shadow = { technique: 'shadow-map' };
    renderer.render(scene, camera);
  } finally {
    renderer.dispose();
  }
});
