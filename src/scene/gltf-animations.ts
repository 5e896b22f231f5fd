/**
 * glTF animations as `AnimationClip`s, one per glTF animation, bound to the imported
 * scene: translation, rotation and scale channels drive the Transform that heads each
 * node's group; weights channels drive the node's shapes (one per primitive) when they
 * take morph weights; KHR_animation_pointer channels drive what their pointer names
 * (gltf-animation-pointer.ts). What cannot be bound is left out with a warning:
 * channels of nodes outside the imported scene, pointers to properties that are not
 * animated, and weights of shapes without morph targets.
 */
import type { Document, Node as GLTFNode, Accessor as GLTFAccessor } from '@gltf-transform/core';
import { type AnimationChannel, AnimationClip, AnimationError } from './animation-clip.js';
import type { Interpolation } from './animation-sampler.js';
import { type PointerScene, type PointerTarget, resolvePointer } from './gltf-animation-pointer.js';
import { GLTFImportError } from './gltf-errors.js';
import { isObject, type Json, list, subjectOf } from './gltf-file.js';
import type { Shape } from './shape.js';
import type { Transform } from './transform.js';

/** What the import made of each glTF node, by node index: its Transform and its shapes. */
export interface ImportedNodes {
  /** The node's Transform; undefined for a node outside the imported scene. */
  readonly transforms: readonly (Transform | undefined)[];
  /** The node's shapes (one per primitive of its mesh), if it has a mesh. */
  readonly shapes: readonly (readonly Shape[] | undefined)[];
}

/** Every glTF animation of `document` as a clip on the imported nodes. */
export function importAnimations(
  document: Document,
  nodeIndex: ReadonlyMap<GLTFNode, number>,
  imported: ImportedNodes,
  pointers: PointerScene & { readonly json: Json },
  warn: (message: string) => void,
): AnimationClip[] {
  const rawAnimations = list(pointers.json, 'animations');
  const resolved = new Map<string, PointerTarget>();
  return document
    .getRoot()
    .listAnimations()
    .map((animation, a) => {
      const subject = subjectOf('animations', a, animation.getName());
      const channels: AnimationChannel[] = [];
      // The glTF channel each clip channel came from (a weights channel gives one per primitive).
      const origin: number[] = [];
      const skipped = new Map<string, number>();
      const skip = (why: string): void => {
        skipped.set(why, (skipped.get(why) ?? 0) + 1);
      };
      for (const [c, channel] of animation.listChannels().entries()) {
        const node = channel.getTargetNode();
        const path = channel.getTargetPath();
        const sampler = channel.getSampler();
        const input = sampler?.getInput();
        const output = sampler?.getOutput();
        let index = node ? (nodeIndex.get(node) ?? -1) : -1;
        let property: string = path ?? '';
        if (!node) {
          const pointer = pointerOf(rawAnimations[a], c);
          if (pointer === undefined) {
            skip('the target has neither a node nor a KHR_animation_pointer');
            continue;
          }
          // One target per pointer, so that clips animating the same property blend on one binding.
          const target = resolved.get(pointer) ?? resolvePointer(pointer, pointers);
          resolved.set(pointer, target);
          if (target.kind === 'skip') {
            skip(target.why);
            continue;
          }
          if (!sampler || !input || !output)
            throw new GLTFImportError(`${subject} channels[${c}]`, 'has no sampler with input and output accessors');
          if (target.kind === 'values') {
            if (target.note) warn(`${subject} channels[${c}]: ${target.note}`);
            const keys = {
              times: readAccessor(input),
              values: readAccessor(output),
              interpolation: sampler.getInterpolation() as Interpolation,
            };
            for (const value of target.values) {
              channels.push({ target: value, path: 'value', sampler: keys });
              origin.push(c);
            }
            continue;
          }
          index = target.node;
          property = target.path;
        }
        if (!sampler || !input || !output)
          throw new GLTFImportError(`${subject} channels[${c}]`, 'has no sampler with input and output accessors');
        const transform = imported.transforms[index];
        if (!transform) {
          skip('the target node is not in the imported scene');
          continue;
        }
        const keys = {
          times: readAccessor(input),
          values: readAccessor(output),
          interpolation: sampler.getInterpolation() as Interpolation,
        };
        if (property === 'weights') {
          const shapes = (imported.shapes[index] ?? []).filter((shape) => shape.morphWeights.length > 0);
          if (shapes.length === 0) {
            skip('morph weights of a node whose shapes have no morph targets');
            continue;
          }
          for (const shape of shapes) {
            channels.push({ target: shape, path: 'weights', sampler: keys });
            origin.push(c);
          }
          continue;
        }
        if (property !== 'translation' && property !== 'rotation' && property !== 'scale') {
          skip(`the path ${JSON.stringify(property)} is unknown`);
          continue;
        }
        channels.push({ target: transform, path: property, sampler: keys });
        origin.push(c);
      }
      for (const [why, count] of skipped)
        warn(`${subject}: ${count} channel${count === 1 ? '' : 's'} not imported: ${why}`);
      try {
        return new AnimationClip(channels, { name: animation.getName() || `animations[${a}]` });
      } catch (error) {
        if (!(error instanceof AnimationError)) throw error;
        const at = error.channel >= 0 ? ` channels[${origin[error.channel]}]` : '';
        throw new GLTFImportError(`${subject}${at}`, error.detail);
      }
    });
}

/** The KHR_animation_pointer pointer of channel `c` of a raw animation, if it has one. */
function pointerOf(animation: Json | undefined, c: number): string | undefined {
  const channel = animation && Array.isArray(animation.channels) ? animation.channels[c] : undefined;
  const target = isObject(channel) && isObject(channel.target) ? channel.target : undefined;
  const extension = target && isObject(target.extensions) ? target.extensions.KHR_animation_pointer : undefined;
  return isObject(extension) && typeof extension.pointer === 'string' ? extension.pointer : undefined;
}

/** An accessor's elements as floats, normalised integers decoded (glTF allows them for rotations and weights). */
function readAccessor(accessor: GLTFAccessor): number[] {
  const size = accessor.getElementSize();
  const count = accessor.getCount();
  const out = new Array<number>(size * count);
  const element: number[] = [];
  for (let i = 0; i < count; i++) {
    accessor.getElement(i, element);
    for (let j = 0; j < size; j++) out[i * size + j] = element[j]!;
  }
  return out;
}
