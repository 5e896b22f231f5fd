/**
 * Browser side of test/skinning-browser.test.ts: id buffers of deforming meshes (GPU
 * skinning and morph targets) and of their CPU-posed twins, rendered in Chromium and
 * handed back as coverage masks and view depths; and frames of a shadowed skinned bar
 * posed once a frame (transform feedback) and skinned per draw.
 */
import type { GLDevice } from '../../src/extend.js';
import { Renderer } from '../../src/renderer.js';
import { loadGLTF } from '../../src/gltf.js';
import { renderIdBuffer } from '../../src/techniques/picking/id-pass.js';
import {
  barCase,
  barCaseNames,
  coverageOf,
  type DeformedCase,
  sampleCase,
  shadowedBarCase,
} from '../../test/helpers/deformed-scenes.js';

/** A coverage mask and view depths as they cross the puppeteer boundary (base64 of the bytes). */
export interface HarnessCoverage {
  width: number;
  height: number;
  covered: string;
  viewDepth: string;
}

/** The GPU-deformed scene's coverage and its CPU-posed twin's, both rendered here. */
export interface HarnessDeformation {
  gpu: HarnessCoverage;
  cpu: HarnessCoverage;
}

/** RGBA8 frames of the shadowed bar (bottom row first) and what explain() said of its deformation. */
export interface HarnessPosedFrames {
  /** Its second frame, in a new pose: posed once for the main pass and the shadow map. */
  posedOnce: string;
  /** The same pose as a renderer's first frame: skinned in each program. */
  perDraw: string;
  /** The same pose posed on the CPU. */
  cpu: string;
  /** The rest pose (the control). */
  rest: string;
  notes: { posedOnce: string; perDraw: string };
}

declare global {
  interface Window {
    /** The shadowed bar's frames, `width` × `height`. */
    posedFrames(width: number, height: number, outlined?: boolean): HarnessPosedFrames;
    /** One of the skinned bar cases of test/helpers/deformed-scenes.ts. */
    deformedBar(name: string, width: number, height: number): HarnessDeformation;
    /** A Khronos sample from the animation page's models, played to `time`. */
    deformedSample(file: string, time: number, width: number, height: number): Promise<HarnessDeformation>;
  }
}

function base64(bytes: Uint8Array): string {
  let binary = '';
  for (let i = 0; i < bytes.length; i += 0x8000) binary += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return btoa(binary);
}

function render(device: GLDevice, subject: DeformedCase, width: number, height: number): HarnessDeformation {
  const one = (scene: DeformedCase['gpu']): HarnessCoverage => {
    const c = coverageOf(renderIdBuffer(device, scene, subject.camera, { width, height }));
    return {
      width,
      height,
      covered: base64(c.covered),
      viewDepth: base64(new Uint8Array(c.viewDepth.buffer, c.viewDepth.byteOffset, c.viewDepth.byteLength)),
    };
  };
  return { gpu: one(subject.gpu), cpu: one(subject.cpu) };
}

async function fetchBytes(name: string): Promise<Uint8Array> {
  const response = await fetch(new URL(`/animation/models/${name}`, location.href));
  if (!response.ok) throw new Error(`/animation/models/${name}: HTTP ${response.status}`);
  return new Uint8Array(await response.arrayBuffer());
}

function posedFrames(device: GLDevice, width: number, height: number, outlined: boolean): HarnessPosedFrames {
  const subject = shadowedBarCase(outlined);
  device.resize(width, height);
  const note = (r: Renderer) => /note: (\d+ deforming .*)/.exec(r.explain())?.[1] ?? '';
  const frame = (r: Renderer, scene: DeformedCase['gpu']) => {
    r.render(scene, subject.camera);
    return base64(device.readPixels(0, 0, width, height));
  };
  const first = new Renderer(device);
  const second = new Renderer(device);
  try {
    subject.pose(0.35);
    frame(first, subject.scene);
    subject.pose(0.2);
    const posedOnce = frame(first, subject.scene);
    const perDraw = frame(second, subject.scene);
    const perDrawNote = note(second);
    return {
      posedOnce,
      perDraw,
      cpu: frame(second, subject.cpu()),
      rest: frame(second, subject.rest()),
      notes: { posedOnce: note(first), perDraw: perDrawNote },
    };
  } finally {
    first.dispose();
    second.dispose();
  }
}

/** Registers the window functions above, drawing on `device`. */
export function installDeformationChecks(device: GLDevice): void {
  window.posedFrames = (width, height, outlined = false) => posedFrames(device, width, height, outlined);
  window.deformedBar = (name, width, height) => {
    const known = barCaseNames.find((n) => n === name);
    if (!known) throw new Error(`unknown bar case "${name}"; expected one of ${barCaseNames.join(', ')}`);
    return render(device, barCase(known), width, height);
  };
  window.deformedSample = async (file, time, width, height) => {
    const bytes = await fetchBytes(file);
    const json = JSON.parse(new TextDecoder().decode(bytes)) as { buffers?: { uri?: string }[] };
    const resources: Record<string, Uint8Array> = {};
    for (const { uri } of json.buffers ?? [])
      if (uri && !uri.startsWith('data:')) resources[uri] = await fetchBytes(uri);
    const model = await loadGLTF(bytes, { resources });
    if (model.warnings.length > 0) throw new Error(`${file}: ${model.warnings.join('; ')}`);
    return render(device, sampleCase(file, model, time), width, height);
  };
}
