/**
 * Environment mirrors: per reflector instance (or per CSG solid that reflects, whose
 * shapes share one) a dynamic cube map is
 * rendered from the centre of its bounds — six full-shading passes, one per face, each
 * with its own 90° view, the reflector itself left out and only shapes `Mirrored` in
 * its mirror drawn — and the shading passes then reflect the view ray about the
 * surface normal and look the colour up in the cube. Lights, merged shadow maps and
 * surface shading apply in the cube's passes as in any other. A cube is reused while
 * the scene is unchanged (its deep version), however the camera moves.
 */
import { vec3, type ReadonlyMat4 } from 'gl-matrix';
import { cubeFaces } from '../../gl/cube-depth-target.js';
import type { CubeColorTarget } from '../../gl/cube-color-target.js';
import type { Color4 } from '../../scene/color.js';
import type { Bounds } from '../../scene/mesh.js';
import type { EnvironmentMirror, Mirrored } from '../../scene/mirror.js';
import type { Scene } from '../../scene/scene.js';
import type { Shape } from '../../scene/shape.js';
import type { Engine } from '../core/engine.js';
import type { FrameServices } from '../core/frame-services.js';
import { transformBounds, type Inspection } from '../core/inspection.js';
import { texture, type PassResource } from '../core/pass-declaration.js';
import { passView, premultipliedColor } from '../core/pass-view.js';
import { cubeFaceCameras, farthestCorner } from '../resources/cube-views.js';
import { isPlacedAt } from './reflected-view.js';
import { Technique, type ActivePass, type TechniqueFrame } from '../core/technique.js';

/** One reflector instance under an EnvironmentMirror. */
export interface EnvironmentReflector {
  /** The EnvironmentMirror in effect. */
  readonly attribute: EnvironmentMirror;
  /** The shape that reflects. */
  readonly shape: Shape;
  /** Its object → world, float64. */
  readonly worldMatrix: ReadonlyMat4;
  /**
   * The CSG solid the shape is a primitive of: the solid's shapes share one cube,
   * rendered from the centre of the solid's bounds, and none of them is drawn in it.
   */
  readonly solid?: {
    /** The same object for every shape of one solid instance. */
    readonly key: object;
    /** The solid's world bounds (where its products can be). */
    readonly bounds: Bounds;
  };
}

/** The reflectors that share one cube: a shape alone, or the shapes of a CSG solid. */
interface CubeOwner {
  /** The first reflector, which names the cube. */
  readonly reflector: EnvironmentReflector;
  readonly members: EnvironmentReflector[];
  readonly bounds: Bounds;
}

function cubeOwners(reflectors: readonly EnvironmentReflector[]): CubeOwner[] {
  const owners: CubeOwner[] = [];
  const bySolid = new Map<object, CubeOwner>();
  for (const reflector of reflectors) {
    const owner = reflector.solid && bySolid.get(reflector.solid.key);
    if (owner) {
      owner.members.push(reflector);
      continue;
    }
    const bounds = reflector.solid?.bounds ?? transformBounds(reflector.shape.geometry.bounds, reflector.worldMatrix);
    const created = { reflector, members: [reflector], bounds };
    owners.push(created);
    if (reflector.solid) bySolid.set(reflector.solid.key, created);
  }
  return owners;
}

function instanceKey(worldMatrix: ReadonlyMat4): string {
  return Array.prototype.join.call(worldMatrix, ',');
}

/** The texture a reflector's cube is declared as. */
function environmentTexture(reflector: EnvironmentReflector, index: number): PassResource {
  return texture(`environment-map:${reflector.shape.label()}#${index + 1}`);
}

/** The textures of the frame's cubes, one per reflector or per CSG solid that reflects. */
export function environmentTextures(reflectors: readonly EnvironmentReflector[]): PassResource[] {
  return cubeOwners(reflectors).map((owner, i) => environmentTexture(owner.reflector, i));
}

/** Renders and provides the frame's environment maps. */
export class EnvironmentMirrorTechnique extends Technique {
  private readonly faces = new Map<
    string,
    {
      reflector: EnvironmentReflector;
      members: readonly EnvironmentReflector[];
      face: number;
      target: CubeColorTarget;
      signature: unknown[];
      current: boolean;
      last: boolean;
      unseen: boolean;
    }
  >();
  private restore: WebGLFramebuffer | null = null;
  private pushed = false;

  constructor(
    private readonly services: FrameServices,
    private readonly reflectors: readonly EnvironmentReflector[],
    private readonly scene: Scene,
    private readonly inspection: Inspection,
    private readonly background: Color4,
  ) {
    super();
  }

  /** @inheritdoc */
  get label(): string {
    return 'EnvironmentMirrorTechnique for EnvironmentMirror';
  }

  /** @inheritdoc */
  override start(frame: TechniqueFrame): void {
    const { resources, view } = this.services;
    const sceneBounds = this.inspection.bounds;
    const version = this.scene.deepVersion();
    // A cube is looked up by every view that shows its reflector: it may be skipped only where the camera's is the only view.
    const owners = cubeOwners(this.reflectors);
    const onlyView = this.services.reflectionPasses.length === 0 && owners.length === 1;
    // One bounce: every reflector is a plain surface in every cube face, whose order would otherwise decide what it shows.
    const facePasses = new Set<string>();
    owners.forEach(({ reflector, members, bounds }, index) => {
      const unseen = onlyView && !this.services.culling.sees(bounds);
      const centre = vec3.lerp(vec3.create(), bounds.min, bounds.max, 0.5);
      const radius = 0.5 * vec3.distance(bounds.min, bounds.max);
      let far = farthestCorner(centre, sceneBounds, radius * 2);
      far *= 1.01;
      // The reflector is left out of its own cube, so near may reach into it.
      const near = Math.max(radius * 0.25, far * 1e-4);
      const { size, brightness } = reflector.attribute;
      const signature = [version, ...centre, size, near, far, ...this.background];
      const { target, current } = resources.environmentMaps.acquire(
        reflector.shape,
        instanceKey(reflector.worldMatrix),
        size,
        view.convention.depthFormat,
        signature,
      );
      for (const member of members) {
        let lookups = this.services.reflections.get(member.shape);
        if (!lookups) this.services.reflections.set(member.shape, (lookups = []));
        lookups.push({
          worldMatrix: member.worldMatrix,
          lookup: { kind: 'cube', texture: target.handle, brightness, tint: reflector.attribute.linearColor() },
          plainIn: facePasses,
        });
      }
      const declared = environmentTexture(reflector, index);
      const cameras = cubeFaceCameras(reflector.shape.label(), centre, near, far);
      cubeFaces.forEach((face, f) => {
        const camera = cameras[f]!;
        const faceView = passView(camera, view.convention, size, size, 'linear');
        const name = `${declared.kind === 'texture' ? declared.name : ''}:${face}`;
        this.faces.set(name, { reflector, members, face: f, target, signature, current, last: f === 5, unseen });
        facePasses.add(name);
        if (!unseen) this.services.reflectionPasses.push(name);
        frame.requestPass({
          name,
          type: 'full-shading',
          view: faceView,
          reads: [...this.services.reflectionReads],
          writes: [declared],
          reason: current
            ? 'reused: the scene is unchanged since the cube was rendered'
            : `renders the shapes Mirrored in ${reflector.attribute.label()} into a ${size}² cube face seen from the reflector's centre`,
        });
      });
    });
  }

  /** @inheritdoc */
  override preparePass(pass: ActivePass): boolean {
    const entry = this.faces.get(pass.name);
    if (!entry) return false;
    if (entry.current) return false;
    if (entry.unseen) {
      // Not rendered, and not recorded as rendered: the cube is rendered once its reflector comes into view.
      pass.skip("the reflector lies outside the camera's view, and no other view shows it");
      return false;
    }
    const { resources } = this.services;
    const { gl } = resources.device;
    this.restore = gl.getParameter(gl.FRAMEBUFFER_BINDING) as WebGLFramebuffer | null;
    gl.bindFramebuffer(gl.FRAMEBUFFER, entry.target.faces[entry.face]!);
    resources.device.state.push({
      viewport: [0, 0, entry.target.size, entry.target.size],
      scissor: { enabled: false },
      stencil: { test: false },
    });
    this.pushed = true;
    // Linear light, as these passes write; the frame's clear colour is set again at the start of every frame.
    gl.clearColor(...premultipliedColor(this.background, 'linear'));
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
    return true;
  }

  /** Only shapes Mirrored in the reflector's mirror, never the reflector itself. */
  override prepareEval(pass: ActivePass, shape: Shape, engine: Engine): boolean {
    const entry = this.faces.get(pass.name);
    if (!entry) return true;
    if (entry.members.some((m) => isPlacedAt(m, shape, engine.worldMatrix))) return false;
    return engine.poly('mirrored').some((a) => (a.attribute as Mirrored).mirror === entry.reflector.attribute);
  }

  /** @inheritdoc */
  override finishPass(pass: ActivePass): void {
    const entry = this.faces.get(pass.name);
    if (!entry || !this.pushed) return;
    this.pushed = false;
    const { resources } = this.services;
    resources.device.state.pop();
    resources.device.gl.bindFramebuffer(resources.device.gl.FRAMEBUFFER, this.restore);
    if (entry.last)
      resources.environmentMaps.rendered(
        entry.reflector.shape,
        instanceKey(entry.reflector.worldMatrix),
        entry.signature,
      );
  }
}
