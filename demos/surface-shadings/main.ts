/**
 * Surface shadings side by side: the same column model under each
 * surface-shading attribute — none (standard Blinn-Phong), Bumpmap (fluted), ToonShading,
 * GoochShading, HatchingShading, EdgeEnhancement. Each column's shading is one entry of `columns`;
 * the row is laid out from that list. A checkbox takes every shading out, to compare
 * each column with the standard shading at the same place.
 */
import { installPageChrome } from '../shared/page-chrome.js';
import {
  AmbientLight,
  Bumpmap,
  DirectionalLight,
  EdgeEnhancement,
  GoochShading,
  Group,
  HatchingShading,
  Scene,
  Shape,
  Texture,
  ToonShading,
  Transform,
  box,
  cylinder,
  plane,
} from '../../src/index.js';
import type { SurfaceShading } from '../../src/extend.js';
import { onToggle, runEffectDemo } from '../shared/effect-demo.js';

installPageChrome();

/** One column of the row: its label and its surface shading (null for the standard one). */
interface Column {
  readonly label: string;
  readonly shading: SurfaceShading | null;
}

/** Twelve vertical flutes around the shaft (u runs around it): the normal tilts across each flute. */
function flutes(): Texture {
  const width = 96,
    height = 4,
    data = new Uint8Array(width * height * 4);
  for (let i = 0; i < width; i++) {
    const tilt = 0.55 * Math.sin((2 * Math.PI * 12 * (i + 0.5)) / width);
    const l = Math.hypot(tilt, 1);
    for (let j = 0; j < height; j++)
      data.set([Math.round((tilt / l + 1) * 127.5), 128, Math.round((1 / l + 1) * 127.5), 255], (j * width + i) * 4);
  }
  return new Texture({ width, height, data }, { name: 'flutes', colorSpace: 'linear' });
}

const columns: readonly Column[] = [
  { label: 'Blinn-Phong', shading: null },
  { label: 'bump mapping', shading: new Bumpmap({ normalMap: flutes() }) },
  { label: 'toon', shading: new ToonShading({ bands: 3 }) },
  { label: 'Gooch', shading: new GoochShading() },
  { label: 'hatching', shading: new HatchingShading({ spacing: 5 }) },
  { label: 'edge enhancement', shading: new EdgeEnhancement({ width: 2 }) },
];

/** The column model's proportions: a square plinth, a round shaft and a square capital. */
const model = { spacing: 1.8, plinth: 0.25, shaftRadius: 0.34, shaftHeight: 2, capital: 0.22 } as const;
const stone = { diffuse: [0.86, 0.74, 0.56], specular: [0.25, 0.25, 0.25], shininess: 24 } as const;
const plinth = box({ width: 1, height: model.plinth, depth: 1 });
const shaft = cylinder({ radius: model.shaftRadius, height: model.shaftHeight, radialSegments: 48 });
const capital = box({ width: 0.9, height: model.capital, depth: 0.9 });

function columnAt(x: number, shading: SurfaceShading | null): Group {
  return new Group([
    Transform.translate(x, 0, 0),
    ...(shading ? [shading] : []),
    new Group([Transform.translate(0, model.plinth / 2, 0), new Shape(plinth, { name: 'plinth', material: stone })]),
    new Group([
      Transform.translate(0, model.plinth + model.shaftHeight / 2, 0),
      new Shape(shaft, { name: 'shaft', material: stone }),
    ]),
    new Group([
      Transform.translate(0, model.plinth + model.shaftHeight + model.capital / 2, 0),
      new Shape(capital, { name: 'capital', material: stone }),
    ]),
  ]);
}

const xs = columns.map((_, i) => (i - (columns.length - 1) / 2) * model.spacing);
const scene = new Scene(
  [
    new AmbientLight({ intensity: 0.2 }),
    // Directional light only, so every column is lit alike wherever it stands; from the
    // side, so part of each shaft faces away from it.
    new DirectionalLight({ name: 'sun', intensity: 0.95, direction: [-0.9, -0.45, 0.1] }),
    new Group([
      Transform.rotate(-Math.PI / 2, [1, 0, 0]),
      new Shape(plane({ width: 24, height: 24 }), {
        name: 'floor',
        material: { diffuse: [0.62, 0.63, 0.66], specular: [0.05, 0.05, 0.05] },
      }),
    ]),
  ],
  { name: 'surface-shadings', background: [0.86, 0.87, 0.89, 1] },
);
const groups = columns.map((c, i) => columnAt(xs[i]!, c.shading));
scene.add(...groups);

// Off: every column shows the standard shading; the attribute follows the column's transform.
onToggle('shadings', (on) => {
  columns.forEach((c, i) => {
    if (!c.shading) return;
    groups[i]!.remove(c.shading);
    if (on) groups[i]!.insert(1, c.shading);
  });
});

document.getElementById('columns')!.textContent = columns.map((c) => c.label).join(' · ');
const target: [number, number, number] = [0, 1.3, 0];
runEffectDemo({ scene, target, distance: 1.6 * columns.length });
// A frontal view of the row, as in the figure.
const { orbit } = window.effectgraphDemo!;
orbit.azimuth = 0;
orbit.elevation = 0.15;

declare global {
  interface Window {
    /** This page's columns, for tests: label, x of the axis, shaft radius and height range. */
    effectgraphSurfaceShadingsDemo?: {
      columns: { label: string; x: number; shaftRadius: number; shaftBottom: number; shaftTop: number }[];
    };
  }
}

window.effectgraphSurfaceShadingsDemo = {
  columns: columns.map((c, i) => ({
    label: c.label,
    x: xs[i]!,
    shaftRadius: model.shaftRadius,
    shaftBottom: model.plinth,
    shaftTop: model.plinth + model.shaftHeight,
  })),
};
