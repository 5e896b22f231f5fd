/** The part of the draco3d package (which has no types of its own) the glTF importer uses. */
declare module 'draco3d' {
  /** Instantiates the Draco decoder (WebAssembly) as @gltf-transform/extensions expects it. */
  export function createDecoderModule(options?: object): Promise<unknown>;
}
