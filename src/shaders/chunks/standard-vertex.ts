/** Transforms positions and normals to world space; the fragment stage lights in world space. */
export const standardVertexChunk = /* glsl */ `
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
#ifdef USE_UV
layout(location = 2) in vec2 uv;
out vec2 vUv;
#endif
uniform mat4 uModel;
uniform mat3 uNormalMatrix;
uniform mat4 uViewProjection;
out vec3 vWorldPosition;
out vec3 vWorldNormal;

void main() {
  vec4 world = uModel * vec4(position, 1.0);
  vWorldPosition = world.xyz;
  vWorldNormal = uNormalMatrix * normal;
#ifdef USE_UV
  vUv = uv;
#endif
  gl_Position = uViewProjection * world;
}
`;
