/**
 * Transforms positions and normals to view space. The model-view matrix arrives
 * camera-relative (computed in float64 on the CPU), so nothing large is ever rounded
 * to float32 here; instanced draws take it per instance from an
 * attribute stream instead. Deformation (chunks/deform-vertex.ts) comes first. Bump-mapped surfaces also carry the tangent frame. `invariant` makes every program that shares this chunk
 * produce bit-identical depth, which later depth-EQUAL passes rely on.
 */
export const standardVertexChunk = /* glsl */ `
layout(location = 0) in vec3 position;
#ifdef USE_NORMALS
layout(location = 1) in vec3 normal;
#endif
#ifdef USE_UV
#ifdef USE_UV1
// The second uv set rides in the same stream (zw): every other location is taken.
layout(location = 2) in vec4 uv;
out vec2 vUv1;
#else
layout(location = 2) in vec2 uv;
#endif
out vec2 vUv;
#endif
#ifdef USE_NORMAL_MAP
// xyz along increasing u, w the handedness of the bitangent w * (n x t).
layout(location = 3) in vec4 tangent;
out vec4 vViewTangent;
#endif
#ifdef USE_VERTEX_COLOR
layout(location = 15) in vec4 vertexColor;
out vec4 vVertexColor;
#endif
#ifdef INSTANCED
// Instancing: each instance's matrices arrive as attributes (locations 4-7 and 8-10).
layout(location = 4) in mat4 aInstanceModelView;
layout(location = 8) in mat3 aInstanceNormalMatrix;
#define MODEL_VIEW aInstanceModelView
#define NORMAL_MATRIX aInstanceNormalMatrix
#else
uniform mat4 uModelView;
uniform mat3 uNormalMatrix;
#define MODEL_VIEW uModelView
#define NORMAL_MATRIX uNormalMatrix
#endif
uniform mat4 uProjection;
#ifdef CLIP_FROM_OBJECT
uniform mat4 uClipFromObject;
#endif
out vec3 vViewPosition;
#ifdef USE_NORMALS
out vec3 vViewNormal;
#endif
invariant gl_Position;

void main() {
  beginDeform();
  vec3 objectPosition = deformPosition(position);
  vec4 view = MODEL_VIEW * vec4(objectPosition, 1.0);
  vViewPosition = view.xyz;
#ifdef USE_NORMALS
  vViewNormal = NORMAL_MATRIX * deformNormal(normal);
#endif
#ifdef USE_UV
  vUv = uv.xy;
#ifdef USE_UV1
  vUv1 = uv.zw;
#endif
#endif
#ifdef USE_VERTEX_COLOR
  vVertexColor = vertexColor;
#endif
#ifdef USE_NORMAL_MAP
  // A tangent follows the surface like a position difference: the model-view matrix, not the normal matrix.
  vViewTangent = vec4(mat3(MODEL_VIEW) * deformTangent(tangent.xyz), tangent.w);
#endif
#ifdef CLIP_FROM_OBJECT
  gl_Position = uClipFromObject * vec4(objectPosition, 1.0);
#else
  gl_Position = uProjection * view;
#endif
}
`;
