import { detectCapabilities, type Capabilities } from '../gl/capabilities.js';
import type { GLDevice } from '../gl/device.js';
import { ResourceRegistry, type ResourceOwner } from '../gl/resources.js';
import { StateCache } from '../gl/state-cache.js';
import { readRenderState } from './gl-state-snapshot.js';

/** Where renderCSG draws: an effectgraph device, or any bare WebGL2 context. */
export type CSGTarget = GLDevice | WebGL2RenderingContext;

/** The context as the library sees it for one call. */
export interface ResolvedContext {
  readonly owner: ResourceOwner;
  readonly state: StateCache;
  readonly capabilities: Capabilities;
}

interface BareOwner extends ResourceOwner {
  epoch: number;
  capabilities: Capabilities;
}

const bareOwners = new WeakMap<WebGL2RenderingContext, BareOwner>();

function isDevice(target: CSGTarget): target is GLDevice {
  return typeof (target as GLDevice).state === 'object' && (target as GLDevice).resources instanceof ResourceRegistry;
}

/**
 * A device is used as it is. A bare context gets a resource owner of its own and,
 * per call, a state cache seeded from what GL holds, so pushes and pops on it return
 * the context exactly to the caller's state. Null while the context is lost.
 */
export function resolveContext(target: CSGTarget): ResolvedContext | null {
  if (isDevice(target)) {
    return target.lost ? null : { owner: target, state: target.state, capabilities: target.capabilities };
  }
  const gl = target;
  let owner = bareOwners.get(gl);
  if (!owner) {
    owner = { gl, resources: new ResourceRegistry(), epoch: 0, capabilities: detectCapabilities(gl) };
    bareOwners.set(gl, owner);
  }
  if (gl.isContextLost()) {
    // Handles die with the context; a new epoch makes the library recreate them after restore.
    owner.resources.forgetAll();
    owner.epoch++;
    return null;
  }
  const snapshot = readRenderState(gl);
  const state = new StateCache(gl, snapshot.viewport[2], snapshot.viewport[3]);
  state.push(snapshot);
  return { owner, state, capabilities: owner.capabilities };
}
