/**
 * The PBR benchmark's scene as plain data, built alike by effectgraph (here, for
 * headless-gl and Chromium) and three.js (bench/pbr-page.ts): a 5 × 5 grid of spheres
 * filling most of a 512² frame, metallic rising across and roughness up the grid,
 * lit by a sun and a point light (no ambient light: three.js's `AmbientLight` lights
 * the diffuse part only, ours the split-sum integral, so the images would differ for
 * a reason that is not the BRDF) and, in the environment cases, by an analytic sky.
 * Both libraries draw the same vertex arrays and the same sky, sampled into each
 * library's equirectangular layout.
 */
import {
  DirectionalLight,
  EnvironmentLight,
  Group,
  Mesh,
  PBRShading,
  PerspectiveCamera,
  PointLight,
  Scene,
  Shape,
  sphere,
  Transform,
} from '../src/index.js';

/** Which shading the effectgraph scene uses. */
export type PbrShadingKind = 'blinn-phong' | 'pbr';

/** Spheres per side of the grid. */
export const GRID = 5;
/** The sun (effectgraph units: three.js's intensity is π times this). */
export const SUN = { direction: [-0.4, -0.7, -0.6] as [number, number, number], intensity: 1.2 };
/** The point light (decay 2 in both libraries). */
export const POINT = { position: [2.5, 2, 4] as [number, number, number], intensity: 6 };
/** Camera and frame. */
export const VIEW = { position: [0, 0, 8] as [number, number, number], fovY: 0.8, near: 1, far: 30 };
/** The environment image's size. */
export const SKY_SIZE = { width: 256, height: 128 } as const;

const COLORS: readonly [number, number, number][] = [
  [0.9, 0.2, 0.15],
  [0.95, 0.75, 0.35],
  [0.3, 0.6, 0.9],
  [0.85, 0.85, 0.85],
  [0.35, 0.8, 0.35],
];

/** One sphere of the grid: where it is, its sRGB base colour, metallic and roughness. */
export interface PbrBall {
  readonly x: number;
  readonly y: number;
  readonly color: readonly [number, number, number];
  readonly metallic: number;
  readonly roughness: number;
}

/** The grid's spheres, row by row from the bottom. */
export function pbrBalls(): PbrBall[] {
  const balls: PbrBall[] = [];
  for (let row = 0; row < GRID; row++)
    for (let col = 0; col < GRID; col++)
      balls.push({
        x: (col - (GRID - 1) / 2) * 1.05,
        y: (row - (GRID - 1) / 2) * 1.05,
        color: COLORS[(row + col) % COLORS.length]!,
        metallic: col / (GRID - 1),
        roughness: 0.1 + (0.8 * row) / (GRID - 1),
      });
  return balls;
}

/** The sphere both libraries draw (≈ 2.3k triangles; 25 of them ≈ 58k). */
export function ballArrays(): { positions: Float32Array; normals: Float32Array; indices: Uint32Array } {
  const mesh = sphere({ radius: 0.48, widthSegments: 48, heightSegments: 24 });
  return { positions: mesh.positions, normals: mesh.normals!, indices: Uint32Array.from(mesh.indices!) };
}

type V3 = [number, number, number];

/** The sky's linear radiance toward unit direction `d`: a blue gradient, a warm sun lobe, a brown ground. */
export function skyRadiance(d: V3): V3 {
  if (d[1] < 0) return [0.25, 0.2, 0.15];
  const lobe = 12 * Math.max(0, 0.37 * d[0] + 0.6 * d[1] + 0.71 * d[2]) ** 48;
  const up = 0.4 + 0.6 * d[1];
  return [0.3 * up + lobe, 0.45 * up + 0.9 * lobe, 0.85 * up + 0.7 * lobe];
}

/** The sky in effectgraph's layout: rows top (+Y) down, centre column along −Z, turning toward +X. RGB floats. */
export function effectgraphSky(): Float32Array {
  const { width, height } = SKY_SIZE;
  const data = new Float32Array(width * height * 3);
  for (let y = 0; y < height; y++) {
    const theta = (Math.PI * (y + 0.5)) / height;
    for (let x = 0; x < width; x++) {
      const azimuth = 2 * Math.PI * ((x + 0.5) / width - 0.5);
      const d: V3 = [Math.sin(theta) * Math.sin(azimuth), Math.cos(theta), -Math.sin(theta) * Math.cos(azimuth)];
      data.set(skyRadiance(d), (y * width + x) * 3);
    }
  }
  return data;
}

/**
 * The sky in three.js's equirectangular layout (its shaders' `equirectUv`: u from
 * atan(z, x), v from asin(y), first row at v = 0, the bottom), RGBA floats.
 */
export function threeSky(): Float32Array {
  const { width, height } = SKY_SIZE;
  const data = new Float32Array(width * height * 4);
  for (let row = 0; row < height; row++) {
    const elevation = Math.PI * ((row + 0.5) / height - 0.5);
    for (let col = 0; col < width; col++) {
      const phi = 2 * Math.PI * ((col + 0.5) / width - 0.5);
      const d: V3 = [Math.cos(elevation) * Math.cos(phi), Math.sin(elevation), Math.cos(elevation) * Math.sin(phi)];
      data.set([...skyRadiance(d), 1], (row * width + col) * 4);
    }
  }
  return data;
}

/** The effectgraph scene and camera, for any device. */
export function effectgraphPbrScene(
  shading: PbrShadingKind,
  environment: boolean,
): { scene: Scene; camera: PerspectiveCamera } {
  const mesh = new Mesh(ballArrays());
  const balls = pbrBalls().map(
    (b) =>
      new Group([
        Transform.translate(b.x, b.y, 0),
        ...(shading === 'pbr' ? [new PBRShading({ metallic: b.metallic, roughness: b.roughness })] : []),
        new Shape(mesh, { material: { diffuse: [...b.color] } }),
      ]),
  );
  const lights = [
    new DirectionalLight({ direction: SUN.direction, intensity: SUN.intensity }),
    new PointLight({ position: POINT.position, intensity: POINT.intensity }),
    ...(environment ? [new EnvironmentLight({ equirectangular: { ...SKY_SIZE, data: effectgraphSky() } })] : []),
  ];
  const scene = new Scene([...lights, ...balls], { background: [0.05, 0.05, 0.05, 1] });
  const camera = new PerspectiveCamera({ ...VIEW, target: [0, 0, 0] });
  return { scene, camera };
}
