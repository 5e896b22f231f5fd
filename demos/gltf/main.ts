/**
 * glTF import in the browser: the sample GLB (the Stanford bunny on a textured plinth,
 * written at demo-build time from the `bunny` package) or a file the user drops or
 * picks is read by `loadGLTF` from the `effectgraph/gltf` entry, scaled to stand 1.6
 * units tall on the floor, and shown with a shadowed sun (ShadowCasting / Shadowed) and
 * a PlanarMirror floor (Mirrored). Whatever the file has, its meshes cast and receive
 * the shadow and appear in the mirror; an open mesh gets a shadow map, a closed one
 * may get shadow volumes (the `auto` choice, see the explain panel).
 */
import { installPageChrome } from '../shared/page-chrome.js';
import {
  AmbientLight,
  DirectionalLight,
  Group,
  Mirrored,
  PlanarMirror,
  Scene,
  ShadowCasting,
  Shadowed,
  Shape,
  Transform,
  plane,
} from '../../src/index.js';
import { inspect, type SceneNode } from '../../src/extend.js';
import { GLTFImportError, loadGLTF, type GLTFImport } from '../../src/gltf.js';
import { onToggle, runEffectDemo } from '../shared/effect-demo.js';

installPageChrome();

/** Height the model is scaled to. */
const MODEL_HEIGHT = 1.6;

const sun = new DirectionalLight({
  name: 'sun',
  color: [1, 0.95, 0.86],
  intensity: 0.95,
  direction: [-0.75, -1, 0.4],
  shadow: { mapSize: 2048 },
});
const floorMirror = new PlanarMirror({ name: 'floor mirror', brightness: 0.3 });
const receives = new Shadowed({ name: "receives the sun's shadow", light: sun });
const floor = new Shape(plane({ width: 14, height: 14 }), {
  name: 'floor',
  material: { diffuse: [0.55, 0.58, 0.62], specular: [0.1, 0.1, 0.1], shininess: 60 },
});
const floorGroup = new Group([Transform.rotate(-Math.PI / 2, [1, 0, 0]), floorMirror, floor], { name: 'mirror floor' });
/** Holds the fitting transform and the imported root; replaced when a file is loaded. */
const slot = new Group([], { name: 'model' });
const modelGroup = new Group([new ShadowCasting({ light: sun }), new Mirrored({ mirror: floorMirror }), slot], {
  name: 'model in shadow and mirror',
});
const scene = new Scene(
  [
    new AmbientLight({ color: [0.62, 0.68, 0.8], intensity: 0.22 }),
    sun,
    new DirectionalLight({ name: 'fill', color: [0.8, 0.86, 1], intensity: 0.3, direction: [-0.6, -0.5, -0.7] }),
    receives,
    floorGroup,
    modelGroup,
  ],
  { name: 'gltf', background: [0.08, 0.09, 0.11, 1] },
);

const info = document.getElementById('model-info')!;
const errorBox = document.getElementById('model-error')!;
const warningsBox = document.getElementById('warnings-box') as HTMLDetailsElement;
const warningsList = document.getElementById('warnings')!;

/** What the page shows now, for tests: the model's world bounds after fitting, its figures, the last error. */
interface LoadedModel {
  readonly name: string;
  readonly shapes: number;
  readonly triangles: number;
  readonly textures: number;
  readonly warnings: readonly string[];
  readonly bounds: { readonly min: number[]; readonly max: number[] };
}

declare global {
  interface Window {
    /** The glTF page's state, for tests. */
    effectgraphGltfDemo?: {
      loads: number;
      model: LoadedModel | undefined;
      error: string | undefined;
      readonly sunDirection: readonly number[];
    };
  }
}
const state: NonNullable<Window['effectgraphGltfDemo']> = {
  loads: 0,
  model: undefined,
  error: undefined,
  sunDirection: sun.direction,
};
window.effectgraphGltfDemo = state;

/** Scales and moves the import so it stands MODEL_HEIGHT tall, centred, on y = 0. */
function fit(model: GLTFImport): { node: Group; min: number[]; max: number[] } {
  const bounds = inspect(model.root).bounds;
  if (!bounds) return { node: new Group([model.root]), min: [0, 0, 0], max: [0, 0, 0] };
  const { min, max } = bounds;
  const s = MODEL_HEIGHT / Math.max(max[1]! - min[1]!, 1e-9);
  const t: [number, number, number] = [(-s * (min[0]! + max[0]!)) / 2, -s * min[1]!, (-s * (min[2]! + max[2]!)) / 2];
  const matrix = Transform.compose({ translation: t, scale: s }, { name: 'fit to the floor' });
  const corner = (p: ArrayLike<number>) => [0, 1, 2].map((k) => s * p[k]! + t[k]!);
  return { node: new Group([matrix, model.root]), min: corner(min), max: corner(max) };
}

/** Imports `bytes` (plus the files a .gltf refers to) and puts it on the floor; a refused file leaves the current model. */
async function show(bytes: Uint8Array, name: string, resources: Record<string, Uint8Array> = {}): Promise<void> {
  info.textContent = `loading ${name}…`;
  try {
    const model = await loadGLTF(bytes, { resources });
    const placed = fit(model);
    slot.clear();
    slot.add(placed.node);
    const triangles = model.shapes.reduce((n, s) => n + s.geometry.triangleCount, 0);
    const textures = new Set(model.shapes.flatMap((s) => s.attributes.filter((a) => a.attributeType === 'texture')))
      .size;
    state.model = {
      name,
      shapes: model.shapes.length,
      triangles,
      textures,
      warnings: model.warnings,
      bounds: { min: placed.min, max: placed.max },
    };
    state.error = undefined;
    errorBox.textContent = '';
    info.textContent =
      `${name}: ${model.nodes.filter(Boolean).length} nodes, ${model.shapes.length} shapes, ${triangles} triangles, ${model.materials.length} materials, ${textures} textures` +
      (model.cameras.length ? `, ${model.cameras.length} cameras` : '') +
      (model.lights.length ? `, ${model.lights.length} lights` : '');
    warningsList.replaceChildren(
      ...model.warnings.map((w) => Object.assign(document.createElement('li'), { textContent: w })),
    );
    warningsBox.hidden = model.warnings.length === 0;
  } catch (error) {
    state.error = `${(error as Error).name}: ${(error as Error).message}`;
    errorBox.textContent = error instanceof GLTFImportError ? `${name} was refused — ${error.message}` : state.error;
    info.textContent = state.model ? `showing ${state.model.name}` : 'no model';
  }
  state.loads++;
}

/** A dropped or picked set of files: the .glb or .gltf is the model, the others its resources by name. */
async function showFiles(files: readonly File[]): Promise<void> {
  const main = files.find((f) => /\.(glb|gltf)$/i.test(f.name));
  if (!main) {
    errorBox.textContent = 'drop a .glb, or a .gltf together with the files it refers to';
    return;
  }
  const resources: Record<string, Uint8Array> = {};
  for (const f of files) if (f !== main) resources[f.name] = new Uint8Array(await f.arrayBuffer());
  await show(new Uint8Array(await main.arrayBuffer()), main.name, resources);
}

const input = document.getElementById('file') as HTMLInputElement;
input.addEventListener('change', () => void showFiles(Array.from(input.files ?? [])));
window.addEventListener('dragover', (event) => {
  event.preventDefault();
  document.body.classList.add('dragging');
});
window.addEventListener('dragleave', () => document.body.classList.remove('dragging'));
window.addEventListener('drop', (event) => {
  event.preventDefault();
  document.body.classList.remove('dragging');
  void showFiles(Array.from(event.dataTransfer?.files ?? []));
});

/** Puts `node` at `index` in `group` when `on`, takes it out otherwise. */
function present(group: Group, node: SceneNode, on: boolean, index: number): void {
  const there = group.children.includes(node);
  if (on && !there) group.insert(index, node);
  if (!on && there) group.remove(node);
}
onToggle('model', (on) => present(scene, modelGroup, on, scene.children.length));
onToggle('shadows', (on) => present(scene, receives, on, 3));
onToggle('mirror', (on) => present(floorGroup, floorMirror, on, 1));

runEffectDemo({ scene, target: [0, 0.6, 0], distance: 6.5 });
const { orbit } = window.effectgraphDemo!;
orbit.azimuth = 0.35;
orbit.elevation = 0.42;

const sample = new URL('../dist/models/bunny.glb', location.href);
const requested = new URLSearchParams(location.search).get('src');
const source = requested ? new URL(requested, location.href) : sample;
fetch(source)
  .then(async (response) => {
    if (!response.ok) throw new Error(`${source.pathname}: HTTP ${response.status}`);
    await show(new Uint8Array(await response.arrayBuffer()), source.pathname.split('/').pop() ?? 'model');
  })
  .catch((error: Error) => {
    errorBox.textContent = error.message;
    state.error = error.message;
    state.loads++;
  });
