/**
 * Edge instances expanded into screen-space quads (TextureEdges, Halo). Each
 * instance is one mesh edge with both face normals; from them the vertex stage decides
 * per frame whether the edge is shown (a crease, an open border, or a silhouette: one
 * face towards the eye, one away) and otherwise collapses the quad. `uAcross` and
 * `uAlong` are the quad's half extents in pixels across the edge and past its ends.
 * The caller's main() calls `edgeQuad()`.
 */
export const edgeQuadChunk = /* glsl */ `
layout(location = 0) in vec3 aFrom;
layout(location = 1) in vec3 aTo;
layout(location = 2) in vec3 aNormal1;
// Zero for an open border: the edge has one face.
layout(location = 3) in vec3 aNormal2;
uniform mat4 uModelView;
uniform mat3 uNormalMatrix;
uniform mat4 uProjection;
uniform bool uOrthographic;
uniform vec2 uViewport;
uniform float uAcross;
uniform float uAlong;
// cos of the crease angle: faces meeting at a smaller cosine make a crease.
uniform float uCreaseCos;
uniform bool uCreases;
uniform bool uSilhouettes;
// Pixels the edge is pulled towards the eye, so it wins the depth test against its own faces.
uniform float uDepthBias;

// Window coordinates of the edge's ends: fragments measure themselves against them in
// pixels (ES 3.00 has no noperspective varyings, and perspective-correct ones would stretch).
flat out vec2 vFrom;
flat out vec2 vTo;
#ifdef SOLID_SURFACE
// The edge's own view depth, unbiased: compared with a CSG solid's depth image.
out float vEdgeDepth;
#endif

bool facesEye(vec3 n, vec3 point) {
  vec3 toEye = uOrthographic ? vec3(0.0, 0.0, 1.0) : -point;
  return dot(n, toEye) > 0.0;
}

// Pulls a view-space point towards the eye by uDepthBias pixels' worth of distance.
vec3 biased(vec3 p) {
  float pixel = 2.0 / (uProjection[1][1] * uViewport.y) * (uOrthographic ? 1.0 : max(-p.z, 0.0));
  vec3 toEye = uOrthographic ? vec3(0.0, 0.0, 1.0) : -normalize(p);
  return p + toEye * pixel * uDepthBias;
}

void edgeQuad() {
  vec3 a = (uModelView * vec4(aFrom, 1.0)).xyz;
  vec3 b = (uModelView * vec4(aTo, 1.0)).xyz;
  vec3 mid = 0.5 * (a + b);
  bool open = dot(aNormal2, aNormal2) < 0.25;
  vec3 n1 = uNormalMatrix * aNormal1;
  vec3 n2 = uNormalMatrix * aNormal2;
  bool silhouette = !open && facesEye(n1, mid) != facesEye(n2, mid);
  bool crease = !open && dot(normalize(n1), normalize(n2)) < uCreaseCos;
  bool shown = open || (uCreases && crease) || (uSilhouettes && silhouette);
  vec4 ca = uProjection * vec4(biased(a), 1.0);
  vec4 cb = uProjection * vec4(biased(b), 1.0);
  // An end behind the eye is moved along the edge to just in front of it.
  const float nearW = 1e-5;
  if (ca.w < nearW && cb.w < nearW) shown = false;
  else if (ca.w < nearW) ca = mix(ca, cb, (nearW - ca.w) / (cb.w - ca.w));
  else if (cb.w < nearW) cb = mix(cb, ca, (nearW - cb.w) / (ca.w - cb.w));
  if (!shown) {
    gl_Position = vec4(2.0, 2.0, 2.0, 1.0);
    return;
  }
  vec2 sa = ca.xy / ca.w * 0.5 * uViewport;
  vec2 sb = cb.xy / cb.w * 0.5 * uViewport;
  vec2 d = sb - sa;
  float len = length(d);
  vec2 dir = len > 1e-4 ? d / len : vec2(1.0, 0.0);
  vec2 side = vec2(-dir.y, dir.x);
  // Two triangles over the corners (end, side): (0,-) (1,-) (0,+), (0,+) (1,-) (1,+).
  int corner = gl_VertexID == 0 ? 0 : gl_VertexID == 1 || gl_VertexID == 4 ? 1 : gl_VertexID == 5 ? 3 : 2;
  bool atTo = (corner & 1) == 1;
  float s = (corner & 2) == 2 ? 1.0 : -1.0;
  vec4 clip = atTo ? cb : ca;
  vec2 pixel = (atTo ? sb : sa) + side * s * uAcross + dir * (atTo ? uAlong : -uAlong);
  vFrom = sa + 0.5 * uViewport;
  vTo = sb + 0.5 * uViewport;
#ifdef SOLID_SURFACE
  vEdgeDepth = -(atTo ? b.z : a.z);
#endif
  gl_Position = vec4(pixel / (0.5 * uViewport) * clip.w, clip.z, clip.w);
}
`;

/** Where a fragment is relative to its edge, in pixels. */
export const edgeFragmentChunk = /* glsl */ `
flat in vec2 vFrom;
flat in vec2 vTo;

struct EdgePoint {
  float along;
  float across;
  float length;
  // Distance to the edge as a segment (round beyond its ends).
  float distance;
};

EdgePoint edgePoint() {
  vec2 p = gl_FragCoord.xy;
  vec2 d = vTo - vFrom;
  float len = length(d);
  vec2 dir = len > 1e-4 ? d / len : vec2(1.0, 0.0);
  EdgePoint e;
  e.along = dot(p - vFrom, dir);
  e.across = dot(p - vFrom, vec2(-dir.y, dir.x));
  e.length = len;
  e.distance = length(p - (vFrom + dir * clamp(e.along, 0.0, len)));
  return e;
}
`;
