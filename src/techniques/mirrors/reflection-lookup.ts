/**
 * What the shading of a mirror's surface reads of its reflection. It lives apart from the
 * mirror techniques so the shading options and frame services can name it without them.
 */
/** What a shading pass needs to mix a mirror's reflection into its colour. */
export interface ReflectionLookup {
  /**
   * `cube`: along the reflected ray (environment mirrors); `screen`: at the fragment's
   * screen position (texture mirrors); `screen-srgb`: likewise, from sRGB-encoded values
   * (a stencil mirror's reflection copied from the canvas).
   */
  readonly kind: 'cube' | 'screen' | 'screen-srgb';
  /** The reflection image. */
  readonly texture: WebGLTexture;
  /** Share of the reflection in the mirror's colour. */
  readonly brightness: number;
  /** Linear tint the reflection is multiplied by. */
  readonly tint: readonly [number, number, number];
}
