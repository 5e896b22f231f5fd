/**
 * Logical highlighting (the HTML/CSS analogy): a `Highlight` says what a shape
 * *is* ("selected", "planned"), a `HighlightStyles` sheet on the scene says how that
 * looks, as physical highlight attributes (Silhouette, Halo, TextureEdges). Changing
 * the sheet restyles the scene without touching the scene graph.
 *
 * A Highlight is poly: one shape can be selected and planned at once. Where the
 * evaluation meets a Highlight, its style's physical attributes take effect as if they
 * were declared there, so a physical attribute of the same type met later (closer to
 * the shape) overrides the style's, and of two styles the later one wins per type.
 */
import { Attribute } from './attribute.js';
import { dependents } from './change-tracking.js';
import { HighlightStyleError } from './errors.js';
import { Halo } from './halo.js';
import { SceneNode, type NodeOptions } from './node.js';
import { Silhouette } from './silhouette.js';
import { TextureEdges } from './texture-edges.js';
import { invalid, knownOptions, stringValue } from './validation.js';

/** The attribute types a style may set: the physical highlights. */
export const physicalHighlightTypes: readonly string[] = ['silhouette', 'halo', 'texture-edges'];

/** A physical highlight attribute. */
export type PhysicalHighlight = Silhouette | Halo | TextureEdges;

/** Options of a logical highlight. */
export interface HighlightOptions extends NodeOptions {
  /** The logical style, e.g. `selected`, `emphasised`, `planned`, or any name the scene's sheet defines. */
  style: string;
}

/** A logical highlight of the shapes that follow (poly: several styles accumulate). */
export class Highlight extends Attribute {
  /** @inheritdoc */
  readonly multiplicity = 'poly';
  /** @inheritdoc */
  readonly category = 'abstract';
  /** @inheritdoc */
  readonly attributeType = 'highlight';
  #style: string;

  constructor(options: HighlightOptions) {
    super(options);
    if (typeof options !== 'object' || options === null)
      invalid('Highlight', 'options', '{ style: "selected" | "emphasised" | "planned" | … }', options);
    knownOptions(this, options, ['name', 'style'], { type: 'use "style"' });
    this.#style = styleName(this, options.style);
  }

  /** @inheritdoc */
  get kind(): string {
    return 'Highlight';
  }

  /** The logical style. */
  get style(): string {
    return this.#style;
  }

  set style(value: string) {
    this.#style = styleName(this, value);
    this.touch();
  }
}

function styleName(subject: SceneNode | string, value: unknown): string {
  const style = stringValue(subject, 'style', value);
  if (style.trim() === '') invalid(subject, 'style', 'a non-empty style name', value);
  return style;
}

/** Options of a style sheet. */
export interface HighlightStylesOptions extends NodeOptions {}

/**
 * Maps logical highlight styles to physical highlight attributes. Every style lists at
 * most one attribute per type. Editing the sheet, or an attribute in it, counts as a
 * change of every scene that uses the sheet.
 */
export class HighlightStyles extends SceneNode {
  readonly #styles = new Map<string, readonly PhysicalHighlight[]>();

  /** `styles` maps each style name to its physical attributes. */
  constructor(
    styles: Readonly<Record<string, readonly PhysicalHighlight[]>> = {},
    options: HighlightStylesOptions = {},
  ) {
    super(options);
    knownOptions(this, options, ['name']);
    if (typeof styles !== 'object' || styles === null || Array.isArray(styles))
      invalid(this, 'styles', 'an object of style name → attributes', styles);
    for (const [style, attributes] of Object.entries(styles)) this.#set(style, attributes);
  }

  /**
   * The default sheet: `selected` an orange outline with a warm halo, `emphasised` a
   * yellow halo, `planned` dashed blue edges.
   */
  static defaults(): HighlightStyles {
    return new HighlightStyles(
      {
        selected: [
          new Silhouette({ color: [1, 0.55, 0], width: 3 }),
          new Halo({ color: [1, 0.75, 0.3], width: 10, opacity: 0.45 }),
        ],
        emphasised: [new Halo({ color: [1, 0.9, 0.4], width: 14, opacity: 0.6 })],
        planned: [new TextureEdges({ stroke: 'dashed', color: [0.1, 0.35, 0.9], width: 2.5, period: 12 })],
      },
      { name: 'default styles' },
    );
  }

  /** @inheritdoc */
  get kind(): string {
    return 'HighlightStyles';
  }

  /** The style names, in the order defined. */
  get styles(): readonly string[] {
    return [...this.#styles.keys()];
  }

  /** The physical attributes of a style, or undefined if the sheet does not define it. */
  get(style: string): readonly PhysicalHighlight[] | undefined {
    return this.#styles.get(style);
  }

  /** Defines or redefines a style. */
  set(style: string, attributes: readonly PhysicalHighlight[]): this {
    this.#set(style, attributes);
    this.touch();
    return this;
  }

  /** Removes a style; returns whether it was defined. */
  delete(style: string): boolean {
    const old = this.#styles.get(style);
    if (!old) return false;
    for (const a of old) a[dependents].delete(this);
    this.#styles.delete(style);
    this.touch();
    return true;
  }

  /**
   * The attributes of `highlight`'s style. Throws `HighlightStyleError` naming the
   * Highlight and the style when the sheet does not define it.
   */
  resolve(highlight: Highlight): readonly PhysicalHighlight[] {
    const found = this.#styles.get(highlight.style);
    if (found) return found;
    const known = this.styles.map((s) => JSON.stringify(s)).join(', ') || 'none';
    throw new HighlightStyleError(
      `${highlight.label()} has style ${JSON.stringify(highlight.style)}, which ${this.label()} does not define (styles: ${known}); define it with styles.set(${JSON.stringify(highlight.style)}, [...]) or use a defined style`,
      highlight.style,
    );
  }

  #set(style: string, attributes: unknown): void {
    const name = styleName(this, style);
    const property = `styles.${name}`;
    if (!Array.isArray(attributes))
      invalid(this, property, 'an array of Silhouette, Halo or TextureEdges attributes', attributes);
    const types = new Set<string>();
    attributes.forEach((a, i) => {
      if (!(a instanceof Attribute) || !physicalHighlightTypes.includes(a.attributeType)) {
        invalid(
          this,
          `${property}[${i}]`,
          'a Silhouette, Halo or TextureEdges (a style maps to physical highlights)',
          a instanceof SceneNode ? a.label() : a,
        );
      }
      if (types.has(a.attributeType))
        invalid(
          this,
          `${property}[${i}]`,
          `at most one ${a.kind} per style (the second would hide the first)`,
          a.label(),
        );
      types.add(a.attributeType);
    });
    for (const a of this.#styles.get(name) ?? []) a[dependents].delete(this);
    const list = Object.freeze([...(attributes as PhysicalHighlight[])]);
    this.#styles.set(name, list);
    for (const a of list) a[dependents].add(this);
  }
}
