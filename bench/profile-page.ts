/**
 * Browser side of the A/B profile (bench/profile-variants.ts): the raw variants on one
 * canvas with depth and stencil, effectgraph on another, in one Chromium session.
 * Driven by bench/profile-bench.ts through `window.profileBench`.
 */
import { createBrowserDevice } from '../src/gl/browser-context.js';
import { timeProfile, type ProfileRequest, type ProfileTiming } from './profile-variants.js';
import { canvas, toBase64, webglRenderer } from './page-helpers.js';

declare global {
  interface Window {
    profileBench: { info(): string; time(request: ProfileRequest): ProfileTiming[] };
  }
}

window.profileBench = {
  info: webglRenderer,
  time: (request) => {
    // The context effectgraph's device asks for: depth and stencil, no multisampling.
    const raw = canvas(request.width, request.height).getContext('webgl2', {
      antialias: false,
      depth: true,
      stencil: true,
      premultipliedAlpha: true,
    });
    // The canvas three.js and the standard bench's raw loop get: depth, no stencil.
    const rawWithoutStencil = canvas(request.width, request.height).getContext('webgl2', {
      antialias: false,
      depth: true,
      stencil: false,
      premultipliedAlpha: true,
    });
    if (!raw || !rawWithoutStencil) throw new Error('this Chromium offers no WebGL2 context');
    const device = createBrowserDevice(canvas(request.width, request.height), { antialias: false });
    try {
      return timeProfile(raw, device, request, toBase64, rawWithoutStencil);
    } finally {
      device.dispose();
      raw.getExtension('WEBGL_lose_context')?.loseContext();
      rawWithoutStencil.getExtension('WEBGL_lose_context')?.loseContext();
    }
  },
};
