/**
 * Transparent CSG in a reflected view (a stencil or texture mirror's virtual scene, a
 * cube face): peeled layer by layer in that view as the camera's depth-peeling layers
 * peel it (§7.5), so a mirror shows the solid's inner surfaces where the camera's view
 * of its reflection would. Each layer starts from the reflected view's opaque depth
 * (copied from the target the pass draws into), gets its depth from `renderCSG`
 * behind the previous layer and its colour from the primitives shaded with depth EQUAL;
 * the layers are under-blended front to back into an accumulator, which goes over the
 * reflection under the pass's own stencil and scissor (a stencil mirror's region).
 * Before a layer is composited, the overlays the camera's layers get (EdgeEnhancement's
 * lines) draw onto it in the reflected view, so the reflection shows each layer's lines
 * dimmed by the layers in front, as the camera's view of the reflected solid would.
 */
import { renderCSG, shadeCSG } from '../../csg/index.js';
import type { RenderTarget } from '../../gl/framebuffer.js';
import type { TransparencySettings } from '../../scene/transparency-settings.js';
import { composePresentProgram, presentProgramKey } from '../../shaders/present-program.js';
import type { DrawItem } from '../core/draw-item.js';
import type { FrameServices } from '../core/frame-services.js';
import type { ColorOutput, PassView } from '../core/pass-view.js';
import { reflectionOf } from '../core/shape-drawing.js';
import type { ActivePass } from '../core/technique.js';
import type { PeeledLayerOverlay, PeeledShape } from '../transparency/depth-peeling-technique.js';
import { clipFromObject, csgPrimitive, type CSGPrimitiveGroup } from './solids.js';
import { unionLayerBehind } from './union-layers.js';

/**
 * Peels `groups` (transparent partial products Mirrored in the view, the overlapping
 * products of a union in one group, see `peelGroups`) in `pass`'s
 * reflected `view` and blends them over what the pass drew; returns the layers peeled.
 * Fixed `layers` are all peeled; `adaptive` stops at the first empty layer where
 * occlusion queries answer at once, and peels `maxLayers` elsewhere. `overlays` draw
 * onto each non-empty layer before it is composited.
 */
export function peelInReflection(
  services: FrameServices,
  pass: ActivePass,
  view: PassView,
  groups: readonly (readonly CSGPrimitiveGroup<DrawItem>[][])[],
  settings: TransparencySettings,
  overlays: readonly PeeledLayerOverlay[] = [],
): number {
  const products = groups.flat();
  const { resources, targets } = services;
  const { device } = resources;
  const { gl } = device;
  const into = gl.getParameter(gl.FRAMEBUFFER_BINDING) as WebGLFramebuffer | null;
  const { width, height, convention } = view;
  const colorFormat = device.capabilities.floatRenderTargets ? ('rgba16f' as const) : ('srgba8' as const);
  const adaptive = settings.layers === 'adaptive' && device.capabilities.synchronousOcclusionQueries;
  const planned = settings.layers === 'adaptive' ? settings.maxLayers : settings.layers;
  // Layers are shaded in linear light, as the camera's are; the accumulator goes over the view as it is stored.
  const shading: ActivePass =
    view.output === 'linear'
      ? pass
      : { ...pass, declaration: { ...pass.declaration, view: { ...view, output: 'linear' } } };
  const clip = new Map<DrawItem, Float32Array>();
  for (const product of products)
    for (const p of product) for (const { value } of p.entries) clip.set(value, clipFromObject(view, value));
  const shapes: PeeledShape[] = [...clip].map(([item, clipFromObject]) => ({ item, clipFromObject }));
  const layers: RenderTarget[] = [0, 1].map(() =>
    targets.acquire(width, height, convention.depthFormat, { color: [colorFormat], sampledDepth: true }),
  );
  const accumulation = targets.acquire(width, height, null, { color: [colorFormat] });
  let peeled = 0;
  try {
    for (let k = 1; k <= planned; k++) {
      const layer = layers[(k - 1) % 2]!;
      const previous = k > 1 ? layers[k % 2]!.depthTexture!.handle : undefined;
      device.state.push({
        scissor: { enabled: false },
        stencil: { test: false },
        colorMask: [true, true, true, true],
        viewport: [0, 0, width, height],
      });
      let empty = false;
      try {
        // The layer's depth starts as the reflection's opaque depth: hidden surfaces fail the ordinary test.
        gl.bindFramebuffer(gl.READ_FRAMEBUFFER, into);
        gl.bindFramebuffer(gl.DRAW_FRAMEBUFFER, layer.handle);
        gl.blitFramebuffer(0, 0, width, height, 0, 0, width, height, gl.DEPTH_BUFFER_BIT, gl.NEAREST);
        gl.bindFramebuffer(gl.FRAMEBUFFER, layer.handle);
        gl.clearBufferfv(gl.COLOR, 0, new Float32Array(4));
        empty = !peelLayer(services, shading, groups, clip, k, previous, adaptive);
        // In linear light, as the layer is shaded; the lines stay inside the layer's own depth.
        if (!empty) for (const overlay of overlays) overlay.drawOnLayer(k, layer, shading.declaration.view!, shapes);
        peeled = k;
        gl.bindFramebuffer(gl.FRAMEBUFFER, accumulation.handle);
        if (k === 1) gl.clearBufferfv(gl.COLOR, 0, new Float32Array(4));
        // Under-blending: what is already accumulated lies in front of this layer.
        if (!empty) drawImage(services, layer, 'linear', ['one-minus-dst-alpha', 'one', 'one-minus-dst-alpha', 'one']);
      } finally {
        gl.bindFramebuffer(gl.FRAMEBUFFER, into);
        device.state.pop();
      }
      if (empty) break;
    }
    // Over the reflection, under the pass's stencil region and scissor; the layers were depth-tested already.
    drawImage(services, accumulation, view.output, ['one', 'one-minus-src-alpha', 'one', 'one-minus-src-alpha']);
  } finally {
    gl.bindFramebuffer(gl.FRAMEBUFFER, into);
    for (const t of layers) targets.release(t);
    targets.release(accumulation);
  }
  return peeled;
}

/**
 * One layer into the bound target: every product's depth behind `previous`, then their
 * shading with depth EQUAL. Returns false when an occlusion query (`query`) saw
 * nothing shaded, true otherwise.
 */
function peelLayer(
  services: FrameServices,
  pass: ActivePass,
  groups: readonly (readonly CSGPrimitiveGroup<DrawItem>[][])[],
  clip: ReadonlyMap<DrawItem, Float32Array>,
  k: number,
  previous: WebGLTexture | undefined,
  query: boolean,
): boolean {
  const { device } = services.resources;
  const { gl } = device;
  const view = pass.declaration.view!;
  const products = groups.flat();
  // A lone product alternates between the faces where rays enter and leave it.
  const surfaces =
    products.length === 1 ? (k % 2 === 0 ? ('leaving' as const) : ('entering' as const)) : ('all' as const);
  device.state.push({
    depth: { test: true, write: true, func: view.convention.depthFunc },
    blend: { enabled: false },
  });
  let samples: WebGLQuery | null = null;
  try {
    const primitivesOf = (product: readonly CSGPrimitiveGroup<DrawItem>[]) =>
      product.map((p) => csgPrimitive(p, clip.get(p.entries[0]!.value)!, services.resources));
    for (const group of groups) {
      // The overlapping products of a union: their inner layers on the union's boundary only.
      if (previous && group.length > 1) {
        const size = { width: view.width, height: view.height, depthFormat: view.convention.depthFormat };
        unionLayerBehind(services, group.map(primitivesOf), previous, size, query);
        continue;
      }
      for (const product of group)
        renderCSG(device, primitivesOf(product), previous ? { behind: { depth: previous, surfaces } } : {});
    }
    // After the library's own queries: it runs some of its own.
    samples = query ? gl.createQuery() : null;
    if (samples) gl.beginQuery(gl.ANY_SAMPLES_PASSED, samples);
    for (const product of products) {
      shadeCSG(device, () => {
        for (const p of product)
          for (const { value: item } of p.entries) {
            const merged = services.mergedShadowsOf(item);
            const reflection = services.reflections.size > 0 ? reflectionOf(item, services, pass) : undefined;
            services.shade(item, pass, {
              opaque: false,
              csg: { clipFromObject: clip.get(item)! },
              ...(merged ? { shadowedLights: merged } : {}),
              ...(reflection ? { reflection } : {}),
            });
          }
      });
      // The library restores the program bound before it, behind the program cache's back.
      device.boundProgram = undefined;
      pass.noteDrawn(product.reduce((n, p) => n + p.entries.length, 0));
    }
  } finally {
    if (samples) gl.endQuery(gl.ANY_SAMPLES_PASSED);
    device.state.pop();
  }
  if (!samples) return true;
  if (!gl.getQueryParameter(samples, gl.QUERY_RESULT_AVAILABLE)) gl.finish();
  const ready = Boolean(gl.getQueryParameter(samples, gl.QUERY_RESULT_AVAILABLE));
  const passed = ready ? Boolean(gl.getQueryParameter(samples, gl.QUERY_RESULT)) : true;
  gl.deleteQuery(samples);
  return passed;
}

/** A full-screen copy of `source`'s premultiplied linear colour into the bound target, encoded for `output` and blended with `func`; stencil and scissor as they are. */
function drawImage(
  services: FrameServices,
  source: RenderTarget,
  output: ColorOutput,
  func: readonly [
    'one' | 'one-minus-dst-alpha',
    'one' | 'one-minus-src-alpha',
    'one' | 'one-minus-dst-alpha',
    'one' | 'one-minus-src-alpha',
  ],
): void {
  const { resources } = services;
  const { device } = resources;
  const program = resources.programs.get(presentProgramKey({ output }), () => composePresentProgram({ output }));
  device.state.push({
    depth: { test: false, write: false },
    cull: { enabled: false },
    colorMask: [true, true, true, true],
    blend: { enabled: true, equation: ['add', 'add'], func },
  });
  try {
    program.use();
    program.set({ uColorMatrix: [1, 0, 0, 0, 1, 0, 0, 0, 1], uAmount: 0 });
    program.setTexture('uSource', source.colorTextures[0]!.handle);
    device.gl.bindVertexArray(null);
    device.gl.drawArrays(device.gl.TRIANGLES, 0, 3);
    resources.countDraw(1);
  } finally {
    device.state.pop();
  }
}
