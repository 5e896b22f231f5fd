/**
 * The program of shadow-volume passes: homogeneous object-space positions (w = 0 at
 * infinity), no colour. Depth follows the frame's convention exactly, because the
 * front caps lie on the casters' lit faces and must compare equal to the depth the
 * main pass stored there. For triangles reaching infinity gl_FragCoord.w is not
 * 1 / distance — the rasteriser interpolates the homogeneous vertices as given — so
 * the object-space w is interpolated alongside and corrects it.
 */
import { fragmentDepthChunk } from './chunks/fragment-depth.js';
import { composeProgram, type ComposedProgram } from './composer.js';

/** What the fragment stage writes to gl_FragDepth under the frame's depth convention. */
type FragmentDepth = 'none' | 'linear-in-w' | 'logarithmic';

const vertex = /* glsl */ `
layout(location = 0) in vec4 position;
uniform mat4 uModelView;
uniform mat4 uProjection;
out float vObjectW;
invariant gl_Position;

void main() {
  vObjectW = position.w;
  gl_Position = uProjection * (uModelView * position);
}
`;

const fragment = /* glsl */ `
in float vObjectW;

void main() {
  writeFragmentDepthAt(gl_FragCoord.w * vObjectW);
}
`;

/** The cache key for a fragment-depth mode. */
export function shadowVolumeProgramKey(fragmentDepth: FragmentDepth): string {
  return `shadow-volume:fd-${fragmentDepth}`;
}

/** Composes the shadow-volume program. */
export function composeShadowVolumeProgram(fragmentDepth: FragmentDepth): ComposedProgram {
  const defines = {
    FRAGMENT_DEPTH_LINEAR_IN_W: fragmentDepth === 'linear-in-w',
    FRAGMENT_DEPTH_LOGARITHMIC: fragmentDepth === 'logarithmic',
  };
  return composeProgram(
    shadowVolumeProgramKey(fragmentDepth),
    { chunks: [{ name: 'shadow-volume-vertex', source: vertex }] },
    {
      defines,
      chunks: [
        { name: 'fragment-depth', source: fragmentDepthChunk },
        { name: 'shadow-volume-fragment', source: fragment },
      ],
    },
  );
}
