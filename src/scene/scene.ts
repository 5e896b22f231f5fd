/** Scene: the root group, with what the renderer needs that no node describes. */
import { dependents } from './change-tracking.js';
import { color4, type Color4 } from './color.js';
import { GlobalEffect } from './global-effects.js';
import { Group } from './group.js';
import { HighlightStyles } from './highlight.js';
import type { NodeOptions, SceneNode } from './node.js';
import { invalid, knownOptions } from './validation.js';
import { transparencySettings, type TransparencySettings } from './transparency-settings.js';

/** Options of a scene. */
export interface SceneOptions extends NodeOptions {
  /** sRGB clear colour with alpha; default opaque black. */
  background?: Color4;
  /** Global effects in evaluation order (post-processing filters, …). */
  effects?: readonly GlobalEffect[];
  /** How shapes with material alpha < 1 are drawn; default sorted. */
  transparency?: Partial<TransparencySettings>;
  /** How logical `Highlight` styles look; default `HighlightStyles.defaults()`. */
  highlightStyles?: HighlightStyles;
}

/** The root of a scene graph. */
export class Scene extends Group {
  #background: Color4;
  #effects: readonly GlobalEffect[] = [];
  #transparency: TransparencySettings;
  #highlightStyles: HighlightStyles | undefined;

  constructor(children: readonly SceneNode[] = [], options: SceneOptions = {}) {
    super(children, options);
    knownOptions(this, options, ['name', 'background', 'effects', 'transparency', 'highlightStyles'], {
      useOrderIndependentTransparency: 'use transparency: { technique: "depth-peeling" }',
    });
    this.#background = color4(this, 'background', options.background ?? [0, 0, 0, 1]);
    this.#setEffects(options.effects ?? []);
    this.#transparency = transparencySettings(this, options.transparency);
    if (options.highlightStyles !== undefined) this.#setHighlightStyles(options.highlightStyles);
  }

  /** How shapes with material alpha < 1 are drawn: sorted (default) or depth peeling. */
  get transparency(): TransparencySettings {
    return this.#transparency;
  }

  /** Takes a partial settings object; what it leaves out keeps its current value (like `light.shadow`). */
  set transparency(value: Partial<TransparencySettings>) {
    this.#transparency = transparencySettings(this, value, this.#transparency);
    this.touch();
  }
  /**
   * The style sheet of the scene's logical highlights; replacing it restyles the scene.
   * Until one is given, `HighlightStyles.defaults()`, made when first asked for.
   */
  get highlightStyles(): HighlightStyles {
    if (!this.#highlightStyles) this.#setHighlightStyles(HighlightStyles.defaults());
    return this.#highlightStyles!;
  }

  /** The sheet this scene was given, or undefined while it uses the defaults (reading `highlightStyles` makes them). */
  get givenHighlightStyles(): HighlightStyles | undefined {
    return this.#highlightStyles;
  }

  set highlightStyles(sheet: HighlightStyles) {
    this.#setHighlightStyles(sheet);
    this.touch();
  }

  #setHighlightStyles(sheet: HighlightStyles): void {
    if (!(sheet instanceof HighlightStyles)) invalid(this, 'highlightStyles', 'a HighlightStyles sheet', sheet);
    this.#highlightStyles?.[dependents].delete(this);
    this.#highlightStyles = sheet;
    sheet[dependents].add(this);
  }

  /** Global effects in order: the first works on the rendered scene, each later one on the result before it. */
  get effects(): readonly GlobalEffect[] {
    return this.#effects;
  }

  set effects(list: readonly GlobalEffect[]) {
    this.#setEffects(list);
    this.touch();
  }

  #setEffects(list: readonly GlobalEffect[]): void {
    if (!Array.isArray(list)) invalid(this, 'effects', 'an array of global effects', list);
    list.forEach((e, i) => {
      if (!(e instanceof GlobalEffect)) invalid(this, `effects[${i}]`, 'a global effect (e.g. GreyscaleFilter)', e);
    });
    for (const e of this.#effects) e[dependents].delete(this);
    this.#effects = [...list];
    for (const e of this.#effects) e[dependents].add(this);
  }

  /** @inheritdoc */
  override get kind(): string {
    return 'Scene';
  }

  /** sRGB clear colour with alpha. */
  get background(): Color4 {
    return this.#background;
  }

  set background(value: Color4) {
    this.#background = color4(this, 'background', value);
    this.touch();
  }
}
