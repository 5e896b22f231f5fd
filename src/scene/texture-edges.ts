/**
 * TextureEdges (abstract): the edges of the shapes that follow are drawn
 * as textured strips of constant screen width ("stroke textures"): creases
 * whose dihedral angle exceeds a threshold, open borders, and silhouette edges, where
 * one adjacent face is turned to the camera and the other away. Only edges the camera
 * sees are drawn. Its own mono attribute type, so it combines with Silhouette and Halo.
 */
import type { RequiredModule } from './effect-module-name.js';
import { Attribute } from './attribute.js';
import { dependents } from './change-tracking.js';
import { color3, type Color3 } from './color.js';
import type { NodeOptions } from './node.js';
import { Texture } from './texture.js';
import { booleanValue, invalid, knownOptions, numberInRange, oneOf } from './validation.js';

/** Built-in procedural strokes: a solid line, a grainy pencil line, dashes, and a brush stroke tapering at both ends. */
export type StrokePattern = 'solid' | 'pencil' | 'dashed' | 'ink';

/** The built-in stroke patterns. */
export const strokePatterns: readonly StrokePattern[] = ['solid', 'pencil', 'dashed', 'ink'];

/** Options of texture edges. */
export interface TextureEdgesOptions extends NodeOptions {
  /**
   * A built-in pattern (default `pencil`), or a Texture whose alpha is the stroke: u runs
   * along the edge (one period per `period` pixels, repeating), v across it.
   */
  stroke?: StrokePattern | Texture;
  /** sRGB stroke colour (multiplies a stroke texture's colour); default near-black. */
  color?: Color3;
  /** Stroke width in pixels, 0.5–32; default 2.5. */
  width?: number;
  /** Pixels along the edge per repetition of the pattern, 1–512; default 16. */
  period?: number;
  /** Edges whose faces meet at more than this angle (degrees, 0–180) are always drawn; default 30. */
  creaseAngle?: number;
  /** Also draw silhouette edges (one face towards the camera, one away); default true. */
  silhouettes?: boolean;
}

/** Stroke-textured edges of the shapes that follow. */
export class TextureEdges extends Attribute {
  /** Texture edges are drawn by the highlighting module. */
  override get requiredModule(): RequiredModule {
    return { module: 'highlightEffects', what: 'texture edges' };
  }

  /** @inheritdoc */
  readonly multiplicity = 'mono';
  /** @inheritdoc */
  readonly category = 'abstract';
  /** @inheritdoc */
  readonly attributeType = 'texture-edges';
  #stroke: StrokePattern | Texture = 'pencil';
  #color: Color3;
  #width: number;
  #period: number;
  #creaseAngle: number;
  #silhouettes: boolean;

  constructor(options: TextureEdgesOptions = {}) {
    super(options);
    knownOptions(this, options, ['name', 'stroke', 'color', 'width', 'period', 'creaseAngle', 'silhouettes'], {
      texture: 'give the Texture as "stroke"',
      thickness: 'use "width" (pixels)',
      angle: 'use "creaseAngle" (degrees)',
    });
    this.#setStroke(options.stroke ?? 'pencil');
    this.#color = color3(this, 'color', options.color ?? [0.08, 0.06, 0.05]);
    this.#width = numberInRange(this, 'width', options.width ?? 2.5, 0.5, 32);
    this.#period = numberInRange(this, 'period', options.period ?? 16, 1, 512);
    this.#creaseAngle = numberInRange(this, 'creaseAngle', options.creaseAngle ?? 30, 0, 180);
    this.#silhouettes = booleanValue(this, 'silhouettes', options.silhouettes ?? true);
  }

  /** @inheritdoc */
  get kind(): string {
    return 'TextureEdges';
  }

  /** The stroke: a built-in pattern or a texture. */
  get stroke(): StrokePattern | Texture {
    return this.#stroke;
  }

  set stroke(value: StrokePattern | Texture) {
    this.#setStroke(value);
    this.touch();
  }

  /** sRGB stroke colour. */
  get color(): Color3 {
    return this.#color;
  }

  set color(value: Color3) {
    this.#color = color3(this, 'color', value);
    this.touch();
  }

  /** Stroke width in pixels. */
  get width(): number {
    return this.#width;
  }

  set width(value: number) {
    this.#width = numberInRange(this, 'width', value, 0.5, 32);
    this.touch();
  }

  /** Pixels per repetition of the pattern along an edge. */
  get period(): number {
    return this.#period;
  }

  set period(value: number) {
    this.#period = numberInRange(this, 'period', value, 1, 512);
    this.touch();
  }

  /** Dihedral angle in degrees beyond which an edge is a crease and always drawn. */
  get creaseAngle(): number {
    return this.#creaseAngle;
  }

  set creaseAngle(value: number) {
    this.#creaseAngle = numberInRange(this, 'creaseAngle', value, 0, 180);
    this.touch();
  }

  /** Whether silhouette edges are drawn. */
  get silhouettes(): boolean {
    return this.#silhouettes;
  }

  set silhouettes(value: boolean) {
    this.#silhouettes = booleanValue(this, 'silhouettes', value);
    this.touch();
  }

  #setStroke(value: unknown): void {
    if (!(value instanceof Texture) && typeof value !== 'string')
      invalid(this, 'stroke', `one of ${strokePatterns.map((s) => JSON.stringify(s)).join(', ')} or a Texture`, value);
    const stroke = value instanceof Texture ? value : oneOf(this, 'stroke', value, strokePatterns);
    // A stroke texture edited in place restyles the edges: its changes reach this attribute.
    if (this.#stroke instanceof Texture) this.#stroke[dependents].delete(this);
    this.#stroke = stroke;
    if (stroke instanceof Texture) stroke[dependents].add(this);
  }
}
