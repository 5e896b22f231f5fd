/**
 * Shadow mapping (§3.4.2, §6.3.1): the light is taken out of the main pass; the
 * casters' depth as the light sees them is rendered into a depth texture (a cube for
 * point lights, one pass per face), and a single-light pass adds the light's
 * contribution, which the standard shading multiplies by the percentage-closer
 * filtered comparison for shapes that are `Shadowed` by the light — other shapes in
 * the light get it unshadowed. Depth passes send positions only; the map is reused
 * while the light, its frustum and its casters are unchanged.
 */
import { mat3, mat4, vec3 } from 'gl-matrix';
import { cubeFaces, CubeDepthTarget } from '../gl/cube-depth-target.js';
import type { RenderTarget } from '../gl/framebuffer.js';
import type { Light } from '../scene/light.js';
import type { ShadowRole } from '../scene/shadow.js';
import type { Shape } from '../scene/shape.js';
import { composeShadowDepthProgram, shadowDepthProgramKey } from '../shaders/shadow-depth-program.js';
import type { Engine } from './engine.js';
import type { FrameServices } from './frame-services.js';
import { fitLightFrustum, lightModelViewProjection, type LightFrustum } from './light-frustum.js';
import { color, depth, texture } from './pass-declaration.js';
import type { PassView } from './pass-view.js';
import type { ShadowedLight } from './shadow-declarations.js';
import type { ShadowMapLookup } from './shadow-lookup.js';
import type { ShadowMapStorage } from './shadow-map-cache.js';
import { Technique, type ActivePass, type TechniqueFrame } from './technique.js';

/** Texture coordinates and window depth from clip space: ×½ + ½ on every axis. */
const clipToTexture = mat4.fromValues(0.5, 0, 0, 0, 0, 0.5, 0, 0, 0, 0, 0.5, 0, 0.5, 0.5, 0.5, 1);

/** Draws one light's shadow with a shadow map. */
export class ShadowMapTechnique extends Technique {
  private frustum: LightFrustum | null = null;
  private storage: ShadowMapStorage | null = null;
  private current = false;
  private signature: unknown[] = [];
  private readonly mapPasses = new Map<string, number>();
  private lightPass = '';
  private restore: { framebuffer: WebGLFramebuffer | null; clearDepth: number } | null = null;
  private pushed = false;

  /** `why` says why this technique was chosen for the light, for `explain()`. */
  constructor(private readonly services: FrameServices, private readonly shadow: ShadowedLight, private readonly why: string) {
    super();
  }

  /** @inheritdoc */
  get label(): string {
    return `ShadowMapTechnique for ${this.shadow.light.label()}`;
  }

  /** The light this technique shadows. */
  get light(): Light {
    return this.shadow.light;
  }

  /** @inheritdoc */
  override start(frame: TechniqueFrame): void {
    const { light, casters, receivers, instance } = this.shadow;
    const { mapSize, filterTaps, slopeBias } = light.shadow;
    const tapsPerSide = Math.sqrt(filterTaps);
    const frustum = fitLightFrustum(instance, casters.map((c) => c.bounds), receivers.map((r) => r.bounds), mapSize, tapsPerSide);
    // No receiver lies where a caster could shadow it: the light stays in the main pass.
    if (!frustum) return;
    this.frustum = frustum;
    this.signature = [
      frustum.kind, mapSize, slopeBias, ...(frustum.kind === 'cube' ? [...frustum.position, frustum.near, frustum.far] : [...frustum.view, ...frustum.projection]),
      ...casters.flatMap((c) => [c.shape.geometry, c.shape.geometry.version, ...c.worldMatrix]),
    ];
    const acquired = this.services.resources.shadowMaps.acquire(light, frustum.kind, mapSize, this.signature);
    this.storage = acquired.storage;
    this.current = acquired.current;
    this.services.claimedLights.add(light);
    this.services.shadowLookups.set(light, this.lookup(frustum, tapsPerSide));

    const name = light.label();
    const map = texture(`shadow-map:${name}`);
    const casterCount = `${casters.length} caster instance${casters.length === 1 ? '' : 's'}`;
    const faces = frustum.kind === 'cube' ? cubeFaces.map((f) => `:${f}`) : [''];
    faces.forEach((face, index) => {
      const passName = `shadow-map:${name}${face}`;
      this.mapPasses.set(passName, index);
      frame.requestPass({
        name: passName, type: 'geometry-only', writes: [map],
        reason: this.current
          ? 'reused: the light, its frustum and its casters are unchanged since the map was rendered'
          : `renders the depth of ${casterCount} into a ${mapSize}² ${frustum.kind === 'cube' ? 'cube face' : 'map'} (${describeFrustum(frustum)})`,
      });
    });
    this.lightPass = `shadow-light:${name}`;
    frame.requestPass({
      name: this.lightPass, type: 'single-light', light, reads: [depth(), map], writes: [color('add')],
      reason: `adds ${name}, shadowed on ${receivers.length} receiver instance${receivers.length === 1 ? '' : 's'} by ${casterCount} (${filterTaps}-tap PCF; ${this.why})`,
    });
  }

  /** @inheritdoc */
  override preparePass(pass: ActivePass): boolean {
    const { device } = this.services.resources;
    const { gl } = device;
    const face = this.mapPasses.get(pass.name);
    if (face !== undefined) {
      if (this.current) return false;
      const storage = this.storage!;
      const size = storage instanceof CubeDepthTarget ? storage.size : storage.width;
      this.restore = { framebuffer: gl.getParameter(gl.FRAMEBUFFER_BINDING) as WebGLFramebuffer | null, clearDepth: gl.getParameter(gl.DEPTH_CLEAR_VALUE) as number };
      gl.bindFramebuffer(gl.FRAMEBUFFER, storage instanceof CubeDepthTarget ? storage.faces[face]! : (storage as RenderTarget).handle);
      device.state.push({
        viewport: [0, 0, size, size], scissor: { enabled: false },
        depth: { test: true, write: true, func: 'less', clip: 'negative-one-to-one' },
        colorMask: [false, false, false, false], blend: { enabled: false }, stencil: { test: false },
        // Both faces: open meshes and single planes cast too. The slope-scaled offset keeps receivers from shadowing themselves.
        cull: { enabled: false },
        polygonOffset: { enabled: true, factor: this.shadow.light.shadow.slopeBias, units: 2 },
      });
      this.pushed = true;
      gl.clearDepth(1);
      gl.clear(gl.DEPTH_BUFFER_BIT);
      return true;
    }
    if (pass.name === this.lightPass) {
      device.state.push({
        depth: { func: 'equal', write: false },
        blend: { enabled: true, equation: ['add', 'add'], func: ['one', 'one', 'zero', 'one'] },
      });
      this.pushed = true;
      return true;
    }
    return false;
  }

  /** Map passes draw the light's casters; the light pass draws what the light reaches. */
  override prepareEval(pass: ActivePass, _shape: Shape, engine: Engine): boolean {
    const { light } = this.shadow;
    if (this.mapPasses.has(pass.name)) return engine.poly('shadow-casting').some((a) => (a.attribute as ShadowRole).light === light);
    if (pass.name === this.lightPass) return engine.poly('light').some((a) => a.attribute === light);
    return true;
  }

  /** @inheritdoc */
  override render(pass: ActivePass, shape: Shape, engine: Engine): boolean {
    const face = this.mapPasses.get(pass.name);
    if (face === undefined) return false;
    const { resources } = this.services;
    const frustum = this.frustum!;
    const program = resources.programs.get(shadowDepthProgramKey, composeShadowDepthProgram);
    program.use();
    const view = frustum.kind === 'cube' ? frustum.faceViews[face]! : frustum.view;
    program.set({ uLightModelViewProjection: Float32Array.from(lightModelViewProjection(frustum, view, engine.worldMatrix)) });
    resources.meshes.draw(shape.geometry);
    resources.countDraw(shape.geometry.triangleCount);
    return true;
  }

  /** @inheritdoc */
  override finishPass(pass: ActivePass): void {
    if (!this.pushed) return;
    this.pushed = false;
    const { device } = this.services.resources;
    device.state.pop();
    const face = this.mapPasses.get(pass.name);
    if (face === undefined || !this.restore) return;
    device.gl.bindFramebuffer(device.gl.FRAMEBUFFER, this.restore.framebuffer);
    device.gl.clearDepth(this.restore.clearDepth);
    this.restore = null;
    if (face === this.mapPasses.size - 1) this.services.resources.shadowMaps.rendered(this.shadow.light, this.signature);
  }

  private lookup(frustum: LightFrustum, tapsPerSide: number): ShadowMapLookup {
    const { light } = this.shadow;
    const { mapSize, normalBias } = light.shadow;
    const storage = this.storage!;
    const handle = storage instanceof CubeDepthTarget ? storage.handle : storage.depthTexture!.handle;
    const cache = new WeakMap<PassView, ReturnType<ShadowMapLookup['uniforms']>>();
    return {
      kind: frustum.kind,
      texture: handle,
      tapsPerSide,
      uniforms(view) {
        const cached = cache.get(view);
        if (cached) return cached;
        const viewToWorld = mat4.invert(new Float64Array(16) as unknown as mat4, view.view)!;
        const lightPosition = frustum.position ? vec3.transformMat4(vec3.create(), frustum.position, view.view) : vec3.create();
        const common = {
          uShadowTexel: frustum.texelPerUnit, uShadowPerspective: frustum.kind === 'cube' || frustum.perspective,
          uShadowNormalOffset: normalBias, uShadowLightPosition: Float32Array.from(lightPosition), uShadowMapSize: mapSize,
        };
        let uniforms;
        if (frustum.kind === 'cube') {
          const { near: n, far: f } = frustum;
          uniforms = {
            ...common,
            uShadowViewToCube: Float32Array.from(mat3.fromMat4(new Float64Array(9) as unknown as mat3, viewToWorld)),
            uShadowDepthFromDistance: [f / (f - n), (f * n) / (f - n)],
          };
        } else {
          const m = mat4.multiply(new Float64Array(16) as unknown as mat4, frustum.view, viewToWorld);
          mat4.multiply(m, frustum.projection, m);
          mat4.multiply(m, clipToTexture, m);
          uniforms = { ...common, uShadowMatrix: Float32Array.from(m) };
        }
        cache.set(view, uniforms);
        return uniforms;
      },
    };
  }
}

function describeFrustum(frustum: LightFrustum): string {
  if (frustum.kind === 'cube') return `90° faces, near ${frustum.near.toPrecision(3)}, far ${frustum.far.toPrecision(3)}`;
  return frustum.perspective ? 'perspective, fitted to the casters within the cone' : 'orthographic, fitted to the casters\' footprint';
}
