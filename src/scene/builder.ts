/**
 * A typed builder so that code reads like the scene file:
 * `scene(directionalLight({ direction: [0, -1, -1] }), translate(0, 1, 0), shape(box(), { material: { diffuse: [1, 0, 0] } }))`.
 * Thin functions over the constructors; everything they make can be changed later.
 */
import type { Vector3 } from './validation.js';
import {
  AmbientLight,
  DirectionalLight,
  PointLight,
  SpotLight,
  type DirectionalLightOptions,
  type LightOptions,
  type PointLightOptions,
  type SpotLightOptions,
} from './light.js';
import {
  OrthographicCamera,
  PerspectiveCamera,
  type OrthographicCameraOptions,
  type PerspectiveCameraOptions,
} from './camera.js';
import { Group } from './group.js';
import { Material, type MaterialOptions } from './material.js';
import type { Mesh } from './mesh.js';
import type { SceneNode } from './node.js';
import { Scene } from './scene.js';
import { Shape, type ShapeOptions } from './shape.js';
import { Switch } from './switch.js';
import { Texture, type TextureOptions, type TextureSource } from './texture.js';
import { Transform } from './transform.js';

/** A root with these children (set `background` on the result). */
export function scene(...children: SceneNode[]): Scene {
  return new Scene(children);
}

/** A group of these children, in order. */
export function group(...children: SceneNode[]): Group {
  return new Group(children);
}

/** A switch showing `children[active]` (-1 = none). */
export function switchNode(active: number, ...children: SceneNode[]): Switch {
  return new Switch(children, { active });
}

/** Gives a node a name and returns it: `named('sun', directionalLight())`. */
export function named<T extends SceneNode>(name: string, node: T): T {
  node.name = name;
  return node;
}

/** A shape drawing `mesh`. */
export function shape(mesh: Mesh, options?: ShapeOptions): Shape {
  return new Shape(mesh, options);
}

/** A material for what follows. */
export function material(options?: MaterialOptions): Material {
  return new Material(options);
}

/** A texture for what follows. */
export function texture(source: TextureSource, options?: TextureOptions): Texture {
  return new Texture(source, options);
}

/** A translation for what follows. */
export function translate(x: number, y: number, z: number): Transform {
  return Transform.translate(x, y, z);
}

/** A rotation by `angle` radians about `axis` for what follows. */
export function rotate(angle: number, axis: Vector3): Transform {
  return Transform.rotate(angle, axis);
}

/** A scale for what follows; one argument scales uniformly. */
export function scale(x: number, y: number = x, z: number = x): Transform {
  return Transform.scale(x, y, z);
}

/** A general matrix transform for what follows (16 numbers, column-major). */
export function transform(matrix: readonly number[]): Transform {
  return new Transform(matrix);
}

/** An ambient light for what follows. */
export function ambientLight(options?: LightOptions): AmbientLight {
  return new AmbientLight(options);
}

/** A directional light for what follows. */
export function directionalLight(options?: DirectionalLightOptions): DirectionalLight {
  return new DirectionalLight(options);
}

/** A point light for what follows. */
export function pointLight(options?: PointLightOptions): PointLight {
  return new PointLight(options);
}

/** A spot light for what follows. */
export function spotLight(options?: SpotLightOptions): SpotLight {
  return new SpotLight(options);
}

/** A perspective camera. */
export function perspectiveCamera(options?: PerspectiveCameraOptions): PerspectiveCamera {
  return new PerspectiveCamera(options);
}

/** An orthographic camera. */
export function orthographicCamera(options?: OrthographicCameraOptions): OrthographicCamera {
  return new OrthographicCamera(options);
}
