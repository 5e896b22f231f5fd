/**
 * The inner depth layers of a transparent CSG union whose partial products overlap
 * (transparent CSG by depth peeling). A layer of the union is a surface of its boundary: where a product's surface
 * lies inside another product it is no layer. Per pixel, behind the previous layer's
 * depth s, each product Q gives its nearest entering surface E_Q and its nearest leaving
 * one L_Q (`renderCSG` behind s, entering or leaving faces); the point behind s is
 * inside Q when L_Q comes before E_Q. Outside every product, the next layer is the
 * nearest E_Q (the ray enters the union there). Inside some, the ray leaves the union
 * no sooner than the farthest L_Q of those it is in; from there the test repeats until
 * it is inside none: that depth is the layer. Each step is a full-screen pass over depth
 * images (src/shaders/csg-union-layer-program.ts). A depth read from a texture and
 * written back does not always equal the rasterised one (the shading's depth EQUAL
 * needs that), so the layer itself is rasterised last: the products' nearest surfaces
 * behind a depth just in front of it, into the bound target where they are nearer than
 * what is there, as the products' own layers are.
 */
import { renderCSG, type LayerSurfaces, type Primitive } from '../../csg/index.js';
import type { DepthFormat, RenderTarget } from '../../gl/framebuffer.js';
import { composeCSGUnionLayerProgram, csgUnionLayerProgramKey } from '../../shaders/csg-union-layer-program.js';
import type { FrameServices } from '../core/frame-services.js';

const EXIT = 0;
const COPY = 1;
const ADVANCE = 2;
const ACCEPT = 3;
const BEFORE = 4;

/**
 * Writes the union's layer behind `previous` (a depth texture) into the bound target, of
 * `width` × `height` and depth format `depthFormat`. `products` are the union's products
 * as the CSG library's primitives. Each step leaves at least one of a product's intervals
 * along the ray, and a product has at most as many intervals as the convexities of its
 * primitives add up to (a ray crosses each primitive at most twice its convexity times):
 * the search takes that sum over all products, plus one, steps at most. `synchronous`:
 * occlusion queries answer at once, so it stops as soon as no pixel is inside a product
 * any more. Returns the steps taken.
 */
export function unionLayerBehind(
  services: FrameServices,
  products: readonly (readonly Primitive[])[],
  previous: WebGLTexture,
  size: { readonly width: number; readonly height: number; readonly depthFormat: DepthFormat },
  synchronous: boolean,
): number {
  const { resources, targets } = services;
  const { device } = resources;
  const { gl } = device;
  const into = gl.getParameter(gl.FRAMEBUFFER_BINDING) as WebGLFramebuffer | null;
  const depthTarget = () =>
    targets.acquire(size.width, size.height, size.depthFormat, { color: [], sampledDepth: true });
  const entering = depthTarget();
  const leaving = depthTarget();
  const exit = depthTarget();
  const nearestEntry = depthTarget();
  const layer = depthTarget();
  const before = depthTarget();
  const search = [depthTarget(), depthTarget()];
  const program = resources.programs.get(csgUnionLayerProgramKey, composeCSGUnionLayerProgram);
  const texture = (t: RenderTarget) => t.depthTexture!.handle;
  const clear = (t: RenderTarget, depth: number) => {
    gl.bindFramebuffer(gl.FRAMEBUFFER, t.handle);
    if (size.depthFormat.endsWith('stencil8')) gl.clearBufferfi(gl.DEPTH_STENCIL, 0, depth, 0);
    else gl.clearBufferfv(gl.DEPTH, 0, new Float32Array([depth]));
  };
  /** One full-screen step into the bound target with depth test `func`. */
  const step = (mode: number, a: WebGLTexture, b: WebGLTexture, func: 'less' | 'greater' | 'always') => {
    device.state.push({ depth: { test: true, write: true, func } });
    try {
      program.use();
      program.set({ uMode: mode });
      program.setTexture('uA', a);
      program.setTexture('uB', b);
      gl.bindVertexArray(null);
      gl.drawArrays(gl.TRIANGLES, 0, 3);
      resources.countDraw(1);
    } finally {
      device.state.pop();
    }
  };
  /** The nearest `surfaces` of `product` behind `behind` into `target`, cleared first. */
  const nearest = (
    target: RenderTarget,
    product: readonly Primitive[],
    behind: WebGLTexture,
    surfaces: LayerSurfaces,
  ) => {
    clear(target, 1);
    draw(product, behind, surfaces);
  };
  const draw = (product: readonly Primitive[], behind: WebGLTexture, surfaces: LayerSurfaces) => {
    device.state.push({ depth: { test: true, write: true, func: 'less' } });
    try {
      renderCSG(device, product, { behind: { depth: behind, surfaces } });
    } finally {
      device.state.pop();
    }
  };
  device.state.push({
    scissor: { enabled: false },
    stencil: { test: false },
    blend: { enabled: false },
    cull: { enabled: false },
    colorMask: [false, false, false, false],
    depth: { test: true, write: true, func: 'less' },
  });
  let steps = 0;
  try {
    const limit = 1 + products.reduce((sum, product) => sum + product.reduce((n, p) => n + p.convexity, 0), 0);
    clear(layer, 1);
    let current = previous;
    for (let i = 0; i < limit; i++) {
      steps++;
      clear(exit, 0);
      if (i === 0) clear(nearestEntry, 1);
      // One query per product: the CSG library runs queries of its own between them.
      const queries: WebGLQuery[] = [];
      for (const product of products) {
        nearest(entering, product, current, 'entering');
        nearest(leaving, product, current, 'leaving');
        // The farthest exit of the products the point behind `current` is inside.
        gl.bindFramebuffer(gl.FRAMEBUFFER, exit.handle);
        const query = synchronous ? gl.createQuery() : null;
        if (query) gl.beginQuery(gl.ANY_SAMPLES_PASSED, query);
        step(EXIT, texture(entering), texture(leaving), 'greater');
        if (query) {
          gl.endQuery(gl.ANY_SAMPLES_PASSED);
          queries.push(query);
        }
        if (i === 0) {
          gl.bindFramebuffer(gl.FRAMEBUFFER, nearestEntry.handle);
          step(COPY, texture(entering), texture(entering), 'less');
        }
      }
      // Inside no product: the layer is the nearest entry (first step) or where the search stands.
      gl.bindFramebuffer(gl.FRAMEBUFFER, layer.handle);
      step(ACCEPT, texture(exit), i === 0 ? texture(nearestEntry) : current, 'less');
      const answers = queries.map((q) => anySamples(gl, q));
      const inside = !synchronous || answers.some(Boolean);
      if (!inside) break;
      const next = search[i % 2]!;
      gl.bindFramebuffer(gl.FRAMEBUFFER, next.handle);
      step(ADVANCE, texture(exit), texture(exit), 'always');
      current = texture(next);
    }
    // A depth read from a texture and written back need not equal the rasterised one, which the
    // shading's depth EQUAL needs: the products' surfaces just behind a depth in front of the layer are rasterised instead.
    gl.bindFramebuffer(gl.FRAMEBUFFER, before.handle);
    step(BEFORE, texture(layer), texture(layer), 'always');
    gl.bindFramebuffer(gl.FRAMEBUFFER, into);
    for (const product of products) draw(product, texture(before), 'all');
  } finally {
    device.state.pop();
    gl.bindFramebuffer(gl.FRAMEBUFFER, into);
    for (const t of [entering, leaving, exit, nearestEntry, layer, before, ...search]) targets.release(t);
  }
  return steps;
}

function anySamples(gl: WebGL2RenderingContext, query: WebGLQuery): boolean {
  if (!gl.getQueryParameter(query, gl.QUERY_RESULT_AVAILABLE)) gl.finish();
  const ready = Boolean(gl.getQueryParameter(query, gl.QUERY_RESULT_AVAILABLE));
  const passed = ready ? Boolean(gl.getQueryParameter(query, gl.QUERY_RESULT)) : true;
  gl.deleteQuery(query);
  return passed;
}
