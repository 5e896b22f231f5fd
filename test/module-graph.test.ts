/**
 * The shape of the code: no import cycle among the built modules (neither at run time
 * nor among the declaration files), techniques kept in folders of a readable size, and
 * entry points of a stated size.
 */
import assert from 'node:assert/strict';
import { readdirSync, readFileSync, statSync } from 'node:fs';
import { dirname, join, relative, resolve } from 'node:path';
import { describe, test } from 'node:test';
// @ts-expect-error: a plain script of the repository, without types
import { diagram, layers, roomGraph } from '../scripts/architecture-diagram.mjs';

const root = join(import.meta.dirname, '..');
const dist = join(root, 'dist');

function filesUnder(dir: string, suffix: string): string[] {
  return readdirSync(dir).flatMap((entry) => {
    const path = join(dir, entry);
    if (statSync(path).isDirectory()) return filesUnder(path, suffix);
    return path.endsWith(suffix) ? [path] : [];
  });
}

/** The relative imports and re-exports of each file, resolved to files of the same kind. */
function moduleGraph(suffix: '.js' | '.d.ts'): Map<string, string[]> {
  const graph = new Map<string, string[]>();
  const statement =
    /(?:^|\n)\s*(?:import|export)\s[^'";]*?from\s*['"](\.[^'"]+)['"]|(?:^|\n)\s*import\s*['"](\.[^'"]+)['"]/g;
  for (const file of filesUnder(dist, suffix)) {
    const text = readFileSync(file, 'utf8');
    const targets = [...text.matchAll(statement)].map((m) =>
      resolve(dirname(file), (m[1] ?? m[2])!.replace(/\.js$/, suffix)),
    );
    graph.set(file, targets);
  }
  return graph;
}

/** Strongly connected components of more than one file, or one file importing itself (Tarjan). */
function cycles(graph: Map<string, string[]>): string[][] {
  const index = new Map<string, number>();
  const low = new Map<string, number>();
  const stack: string[] = [];
  const onStack = new Set<string>();
  const found: string[][] = [];
  let next = 0;
  const visit = (v: string): void => {
    index.set(v, next);
    low.set(v, next);
    next++;
    stack.push(v);
    onStack.add(v);
    for (const w of graph.get(v) ?? []) {
      if (!graph.has(w)) continue;
      if (!index.has(w)) {
        visit(w);
        low.set(v, Math.min(low.get(v)!, low.get(w)!));
      } else if (onStack.has(w)) low.set(v, Math.min(low.get(v)!, index.get(w)!));
    }
    if (low.get(v) !== index.get(v)) return;
    const component: string[] = [];
    let w: string;
    do {
      w = stack.pop()!;
      onStack.delete(w);
      component.push(relative(dist, w));
    } while (w !== v);
    if (component.length > 1 || graph.get(v)!.includes(v)) found.push(component);
  };
  for (const v of graph.keys()) if (!index.has(v)) visit(v);
  return found;
}

describe('module graph', () => {
  for (const suffix of ['.js', '.d.ts'] as const) {
    test(`the built ${suffix} files import each other without a cycle`, () => {
      const graph = moduleGraph(suffix);
      const edges = [...graph.values()].reduce((sum, targets) => sum + targets.length, 0);
      const found = cycles(graph);
      console.log(
        `${graph.size} ${suffix} files, ${edges} relative imports, ${found.length} cycles${found.map((c) => `\n  ${c.join(' → ')}`).join('')}`,
      );
      assert.ok(edges > graph.size, 'the imports were read (the check means something)');
      assert.deepEqual(found, []);
    });
  }

  test('src/techniques holds only folders and an index, and no folder holds more than 22 files', () => {
    const techniques = join(root, 'src', 'techniques');
    const entries = readdirSync(techniques);
    const loose = entries.filter((e) => !statSync(join(techniques, e)).isDirectory() && e !== 'index.ts');
    assert.deepEqual(loose, [], 'no loose file at the top of src/techniques');
    for (const folder of entries.filter((e) => statSync(join(techniques, e)).isDirectory())) {
      const files = readdirSync(join(techniques, folder)).filter((f) => f.endsWith('.ts'));
      console.log(`src/techniques/${folder}: ${files.length} files`);
      assert.ok(files.includes('index.ts'), `${folder} has an index that says what lives there`);
      assert.ok(files.length <= 22, `${folder} holds ${files.length} files`);
    }
  });

  test('the main entry exports at most 87 runtime names; the other entries are counted', async () => {
    const counts: Record<string, number> = {};
    for (const entry of ['index', 'extend', 'builder', 'node', 'browser', 'picking']) {
      counts[entry] = Object.keys(await import(join(dist, `${entry}.js`))).length;
    }
    console.log(
      `runtime exports: effectgraph ${counts.index}, effectgraph/extend ${counts.extend}, effectgraph/builder ${counts.builder}, effectgraph/node ${counts.node}, effectgraph/browser ${counts.browser}, effectgraph/picking ${counts.picking}`,
    );
    // The page helpers need the DOM or fetch, so they live in effectgraph/browser, not in the entry Node shares.
    assert.deepEqual(Object.keys(await import(join(dist, 'browser.js'))).sort(), [
      'OrbitControls',
      'autoResize',
      'loadSceneFromURL',
      'startRenderLoop',
    ]);
    // Picking needs three.js (an optional peer dependency), so it is an entry of its own.
    assert.deepEqual(Object.keys(await import(join(dist, 'picking.js'))).sort(), ['PickQueryError', 'Picker']);
    assert.ok(counts.index! <= 87, `effectgraph exports ${counts.index} runtime names`);
    assert.equal(counts.index, 87, "a change to the main entry's size is made on purpose: update this count with it");
    const main = await import(join(dist, 'index.js'));
    for (const internal of [
      'StateCache',
      'GpuBuffer',
      'planPasses',
      'RenderTarget',
      'TechniqueProcessor',
      'Technique',
      'Engine',
    ]) {
      assert.ok(!(internal in main), `${internal} is not in the main entry`);
    }
    const extend = await import(join(dist, 'extend.js'));
    for (const name of [
      'Technique',
      'Engine',
      'Shader',
      'StandardShader',
      'passResources',
      'composeProgram',
      'Attribute',
      'SceneNode',
    ]) {
      assert.ok(name in extend, `effectgraph/extend exports ${name}`);
    }
  });

  test('docs/architecture.svg shows every room of the source in a layer, drawn from the current imports', () => {
    const { rooms } = roomGraph() as { rooms: Set<string> };
    const placed = (layers as { rooms: string[] }[]).flatMap((l) => l.rooms);
    const missing = [...rooms].filter((r) => !placed.includes(r));
    const gone = placed.filter((r) => !rooms.has(r));
    console.log(
      `${rooms.size} rooms, ${layers.length} layers; not in a layer: ${missing.join(', ') || 'none'}; in a layer but gone: ${gone.join(', ') || 'none'}`,
    );
    assert.deepEqual(missing, [], 'every room is in the picture');
    assert.deepEqual(gone, [], 'the picture shows no room that is gone');
    assert.equal(
      readFileSync(join(root, 'docs', 'architecture.svg'), 'utf8'),
      diagram(),
      'docs/architecture.svg is current (node scripts/architecture-diagram.mjs redraws it)',
    );
  });
});
