#pragma once
// Closed surfaces the procedural humanoid is assembled from: generalized cylinders (rings swept
// along a path, capped at both ends) and ellipsoids. Every part is a closed, consistently
// oriented 2-manifold of its own (outward-facing, counter-clockwise front faces), so the whole
// mesh is watertight part by part; parts may interpenetrate where limbs join the torso.
#include <cstdint>
#include <span>

#include <glm/glm.hpp>

#include "anim/humanoid_rig.h"
#include "anim/skinned_mesh.h"

namespace crowdsynth {

// One cross-section of a swept tube: a superellipse in the plane spanned by the unit vectors u and
// v (perpendicular to each other and to the sweep direction), half-axes half_u and half_v.
struct SweepRing {
  glm::vec3 centre{0.0f};
  glm::vec3 u{1, 0, 0}, v{0, 1, 0};
  float half_u = 0.0f, half_v = 0.0f;
  float exponent = 2.0f;  // 2 = ellipse; larger values give a boxier section (shoes)
  JointWeights weights;
  glm::vec4 color{1.0f};
};

// A frame for a ring whose sweep direction is `t`: u is `reference` made perpendicular to t
// (or `fallback` when reference is nearly parallel to t); v = t x u.
void ring_frame(glm::vec3 t, glm::vec3 reference, glm::vec3 fallback, glm::vec3& u, glm::vec3& v);

// Appends a tube through `rings` (at least 2) with `segments` vertices per ring, closed by a
// fan to `start_apex` before the first ring and to `end_apex` after the last (the apexes take
// the weights and colour of their ring). Returns the index of the part's first triangle.
size_t append_tube(SkinnedMesh& mesh, std::span<const SweepRing> rings, int segments,
                   glm::vec3 start_apex, glm::vec3 end_apex);

// Appends an ellipsoid (a UV sphere with `segments` vertices per latitude ring, `stacks` bands
// from pole to pole, poles along axis[1]) bound rigidly to one joint. Returns its first vertex.
size_t append_ellipsoid(SkinnedMesh& mesh, glm::vec3 centre, const glm::vec3 (&axis)[3],
                        glm::vec3 radii, int segments, int stacks, uint16_t joint, glm::vec4 color);

// Smooth, area-weighted vertex normals from the triangles (vertices are shared only within a
// part, so no normal is averaged across parts).
void compute_vertex_normals(SkinnedMesh& mesh);

}  // namespace crowdsynth
