import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { mkdirSync, readdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, test } from 'node:test';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { Renderer } from '../src/renderer.js';
import { SceneFileError } from '../src/scene/errors.js';
import { sceneFileReference } from '../src/scene/scene-file-reference.js';
import { sceneFileSchema } from '../src/scene/scene-file-schema.js';
import { loadScene } from '../src/scene/scene-file.js';
import { compareImages, expectMatchesGolden, outputDir, readPng } from './helpers/image-compare.js';
import { validate } from './helpers/json-schema-subset.js';

// The scene file's JSON Schema and reference page are generated from the loader's
// vocabulary; the loader is the oracle: the schema must accept the files it loads and
// reject broken ones it rejects.

const root = join(import.meta.dirname, '..');
const schemaPath = join(root, 'schema', 'effectgraph-scene.schema.json');
const schema = JSON.parse(readFileSync(schemaPath, 'utf8')) as Record<string, unknown>;
const scenesDir = join(root, 'demos', 'scenes');
const examples = readdirSync(scenesDir).filter((f) => f.endsWith('.json'));
const read = (file: string): Record<string, unknown> => JSON.parse(readFileSync(join(scenesDir, file), 'utf8'));

/** The loader's verdict: undefined when it loads, else its error message. */
function loaderError(json: unknown): string | undefined {
  try {
    loadScene(json);
    return undefined;
  } catch (error) {
    assert.ok(error instanceof SceneFileError, `a SceneFileError, got ${String(error)}`);
    return error.message;
  }
}

describe('the scene-file JSON Schema', () => {
  test('schema/ and docs/scene-files.md are what the loader vocabulary generates (run scripts/scene-file-schema.mjs)', () => {
    const generated = sceneFileSchema();
    assert.deepEqual(schema, JSON.parse(JSON.stringify(generated)), 'schema/effectgraph-scene.schema.json is stale');
    assert.equal(
      readFileSync(join(root, 'docs', 'scene-files.md'), 'utf8'),
      sceneFileReference(generated),
      'docs/scene-files.md is stale',
    );
    assert.equal(schema.$schema, 'https://json-schema.org/draft/2020-12/schema');
  });

  test('the package ships the schema', () => {
    const pkg = JSON.parse(readFileSync(join(root, 'package.json'), 'utf8')) as { files: string[] };
    assert.ok(pkg.files.includes('schema'), `package.json files: ${pkg.files.join(', ')}`);
  });

  test('every example scene file validates and loads', () => {
    assert.ok(examples.length >= 5, `examples: ${examples.join(', ')}`);
    for (const file of examples) {
      const json = read(file);
      const errors = validate(schema, json);
      console.log(`${file}: ${errors.length} schema errors`);
      assert.deepEqual(errors, [], file);
      assert.equal(loaderError(json), undefined, file);
    }
  });

  /** Broken variants of effects.json: each must be rejected by both the schema and the loader. */
  // biome-ignore lint/suspicious/noExplicitAny: each case edits the parsed JSON at a path it knows
  const broken: [string, (scene: any) => void, RegExp][] = [
    ['an unknown key in a material', (s) => (s.children[6].children[2].material.colour = [1, 0, 0]), /colour/],
    ['a string where a number goes', (s) => (s.children[1].intensity = 'bright'), /intensity/],
    ['an unknown node type', (s) => (s.children[0].type = 'ambient'), /type/],
    ['a node without a type', (s) => delete s.children[0].type, /type/],
    ['a colour with two components', (s) => (s.children[1].color = [1, 1]), /color/],
    ['a colour component above 1', (s) => (s.children[1].color = [1, 2, 1]), /color/],
    ['an unknown shadow technique', (s) => (s.children[1].shadow.technique = 'raytraced'), /technique/],
    ['a shadow map size that is no power of two', (s) => (s.children[1].shadow.mapSize = 1000), /mapSize/],
    ['a material alpha above 1', (s) => (s.children[6].children[2].material.alpha = 1.5), /alpha/],
    ['a rotation without an axis', (s) => delete s.children[3].children[0].rotate.axis, /rotate/],
    ['an unknown geometry type', (s) => (s.children[6].children[2].geometry.type = 'cube'), /type/],
    ['a sphere with a negative radius', (s) => (s.children[7].children[1].geometry.radius = -1), /radius/],
    ['an unknown global effect', (s) => (s.effects = [{ type: 'bloom' }]), /type/],
    ['an unknown camera type', (s) => (s.camera.type = 'fisheye'), /type/],
    ['a typo at the top level', (s) => (s.backgroud = [0, 0, 0, 1]), /backgroud/],
    ['a mirror technique that does not exist', (s) => (s.children[8].children[1].technique = 'ray'), /technique/],
    ['toon shading with one band', (s) => s.children[6].children.unshift({ type: 'toon-shading', bands: 1 }), /bands/],
  ];
  for (const [what, breakIt, where] of broken) {
    test(`rejects ${what}, as the loader does`, () => {
      const json = structuredClone(read('effects.json'));
      breakIt(json);
      const errors = validate(schema, json);
      const loader = loaderError(json);
      console.log(`${what}: schema "${errors[0]}" · loader "${loader}"`);
      assert.ok(errors.length > 0, 'the schema rejects it');
      assert.ok(
        errors.some((e) => where.test(e)),
        `a schema error names the key: ${errors.join('; ')}`,
      );
      assert.ok(loader, 'the loader rejects it');
    });
  }

  test('every choice the schema offers, the loader accepts, and a wrong one it refuses', () => {
    // biome-ignore lint/suspicious/noExplicitAny: each case edits the parsed JSON at a path it knows
    const cases: [string, (s: any, v: unknown) => void, string][] = [
      ['shadow-settings', (s, v) => (s.children[1].shadow.technique = v), 'technique'],
      ['shadow-settings', (s, v) => (s.children[1].shadow.filterTaps = v), 'filterTaps'],
      ['shadow-settings', (s, v) => (s.children[1].shadow.mapSize = v), 'mapSize'],
      ['node-planar-mirror', (s, v) => (s.children[8].children[1].technique = v), 'technique'],
      ['transparency-settings', (s, v) => (s.transparency = { technique: v }), 'technique'],
      ['effect-tone-mapping', (s, v) => (s.effects = [{ type: 'tone-mapping', operator: v }]), 'operator'],
      ['effect-stereo', (s, v) => (s.effects = [{ type: 'stereo', mode: v }]), 'mode'],
      ['effect-depth-of-field', (s, v) => (s.effects = [{ type: 'depth-of-field', mode: v }]), 'mode'],
      ['effect-motion-blur', (s, v) => (s.effects = [{ type: 'motion-blur', mode: v }]), 'mode'],
      ['node-csg-complement', (s, v) => s.children.push({ type: 'csg-complement', operation: v }), 'operation'],
    ];
    const defs = schema.$defs as Record<string, { properties: Record<string, { enum: unknown[] }> }>;
    let checked = 0;
    for (const [def, set, key] of cases) {
      const choices = defs[def]!.properties[key]!.enum;
      for (const value of [...choices, 'no-such-choice']) {
        const json = structuredClone(read('effects.json'));
        set(json, value);
        const schemaOk = validate(schema, json).length === 0;
        const loaderOk = loaderError(json) === undefined;
        assert.equal(
          schemaOk,
          loaderOk,
          `${def}.${key} = ${JSON.stringify(value)}: schema ${schemaOk}, loader ${loaderOk}`,
        );
        assert.equal(loaderOk, value !== 'no-such-choice', `${def}.${key} = ${JSON.stringify(value)}`);
        checked++;
      }
    }
    console.log(`${checked} choices: schema and loader agree on every one`);
  });
});

describe('example scene files rendered by the CLI', () => {
  const expected: Record<string, string[]> = {
    'csg-shadow.json': ['CSG', 'ShadowMapTechnique'],
    'glass-and-highlights.json': ['DepthPeeling', 'Halo', 'Toon'],
    'chrome-and-filters.json': ['EnvironmentMirror', 'Gooch', 'DepthEdgesFilter', 'ToneMapping'],
    'pbr-spheres.json': ['PBRShading', 'ShadowMapTechnique'],
    'bump-studs.json': ['BumpShader'],
  };
  for (const [file, techniques] of Object.entries(expected)) {
    test(`${file}: the CLI's image is the reviewed golden and the library's, with ${techniques.join(', ')}`, () => {
      mkdirSync(outputDir, { recursive: true });
      const out = join(outputDir, `cli-${file.replace('.json', '')}.png`);
      const run = spawnSync(
        process.execPath,
        [join(root, 'bin', 'effectgraph.js'), 'render', join(scenesDir, file), '-o', out, '--size', '240x160'],
        { cwd: root, encoding: 'utf8' },
      );
      assert.equal(run.status, 0, run.stderr);
      console.log(`${file}: ${run.stdout.trim()}`);
      const image = readPng(out);
      const device = createHeadlessDevice(240, 160);
      const renderer = new Renderer(device);
      try {
        const { scene, camera } = loadScene(read(file));
        renderer.render(scene, camera!);
        const plan = renderer.explain();
        for (const technique of techniques) assert.match(plan, new RegExp(technique), `${file} declares ${technique}`);
        compareImages({ width: 240, height: 160, data: device.readPixels() }, image, {
          name: `cli-${file}-vs-library`,
          threshold: 0,
          includeAA: true,
          maxRmse: 0,
        });
      } finally {
        renderer.dispose();
        device.dispose();
      }
      expectMatchesGolden(image, `scene-file-${file.replace('.json', '')}`, {
        threshold: 0.1,
        maxMismatchFraction: 0.002,
        maxRmse: 2,
      });
    });
  }
});
