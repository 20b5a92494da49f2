#include "anim/humanoid_sweep.h"

#include <cmath>
#include <utility>
#include <vector>

namespace crowdsynth {
namespace {

constexpr float kTwoPi = 6.28318530717958647f;

uint32_t add_vertex(SkinnedMesh& mesh, glm::vec3 p, const JointWeights& w, glm::vec4 color) {
  mesh.positions.push_back(p);
  mesh.normals.push_back(glm::vec3(0.0f));
  mesh.joints.push_back(w.joints);
  mesh.weights.push_back(w.weights);
  mesh.colors.push_back(color);
  return static_cast<uint32_t>(mesh.positions.size() - 1);
}

void add_triangle(SkinnedMesh& mesh, uint32_t a, uint32_t b, uint32_t c) {
  mesh.indices.insert(mesh.indices.end(), {a, b, c});
}

// |c|^(2/e) with the sign of c: the superellipse parametrisation.
float signed_power(float c, float exponent) {
  return std::copysign(std::pow(std::abs(c), 2.0f / exponent), c);
}

// Flips the triangles appended since `first_triangle` when they enclose a negative volume, so
// the closed part faces outward.
void orient_outward(SkinnedMesh& mesh, size_t first_triangle) {
  const glm::vec3 origin = mesh.positions[mesh.indices[first_triangle * 3]];
  double volume = 0.0;
  for (size_t i = first_triangle * 3; i < mesh.indices.size(); i += 3) {
    glm::vec3 a = mesh.positions[mesh.indices[i]] - origin;
    glm::vec3 b = mesh.positions[mesh.indices[i + 1]] - origin;
    glm::vec3 c = mesh.positions[mesh.indices[i + 2]] - origin;
    volume += glm::dot(a, glm::cross(b, c));
  }
  if (volume >= 0.0) return;
  for (size_t i = first_triangle * 3; i < mesh.indices.size(); i += 3)
    std::swap(mesh.indices[i + 1], mesh.indices[i + 2]);
}

}  // namespace

void ring_frame(glm::vec3 t, glm::vec3 reference, glm::vec3 fallback, glm::vec3& u, glm::vec3& v) {
  t = glm::normalize(t);
  glm::vec3 r = reference - t * glm::dot(reference, t);
  if (glm::length(r) < 0.3f * glm::length(reference)) r = fallback - t * glm::dot(fallback, t);
  if (glm::length(r) < 1e-6f) {
    // Both references parallel to t: any perpendicular will do.
    r = std::abs(t.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
    r -= t * glm::dot(r, t);
  }
  u = glm::normalize(r);
  v = glm::cross(t, u);
}

size_t append_tube(SkinnedMesh& mesh, std::span<const SweepRing> rings, int segments,
                   glm::vec3 start_apex, glm::vec3 end_apex) {
  const size_t first_triangle = mesh.indices.size() / 3;
  const uint32_t n = static_cast<uint32_t>(segments);
  std::vector<uint32_t> starts;
  for (const SweepRing& r : rings) {
    starts.push_back(static_cast<uint32_t>(mesh.positions.size()));
    for (uint32_t i = 0; i < n; ++i) {
      const float angle = kTwoPi * static_cast<float>(i) / static_cast<float>(n);
      const glm::vec3 p = r.centre + r.u * (r.half_u * signed_power(std::cos(angle), r.exponent)) +
                          r.v * (r.half_v * signed_power(std::sin(angle), r.exponent));
      add_vertex(mesh, p, r.weights, r.color);
    }
  }
  for (size_t k = 0; k + 1 < rings.size(); ++k) {
    const uint32_t a0 = starts[k], b0 = starts[k + 1];
    for (uint32_t i = 0; i < n; ++i) {
      const uint32_t j = (i + 1) % n;
      add_triangle(mesh, a0 + i, a0 + j, b0 + j);
      add_triangle(mesh, a0 + i, b0 + j, b0 + i);
    }
  }
  const uint32_t s = add_vertex(mesh, start_apex, rings.front().weights, rings.front().color);
  const uint32_t e = add_vertex(mesh, end_apex, rings.back().weights, rings.back().color);
  const uint32_t a0 = starts.front(), b0 = starts.back();
  for (uint32_t i = 0; i < n; ++i) {
    const uint32_t j = (i + 1) % n;
    add_triangle(mesh, s, a0 + j, a0 + i);
    add_triangle(mesh, b0 + i, b0 + j, e);
  }
  orient_outward(mesh, first_triangle);
  return first_triangle;
}

size_t append_ellipsoid(SkinnedMesh& mesh, glm::vec3 centre, const glm::vec3 (&axis)[3],
                        glm::vec3 radii, int segments, int stacks, uint16_t joint,
                        glm::vec4 color) {
  const size_t first_triangle = mesh.indices.size() / 3;
  const uint32_t first_vertex = static_cast<uint32_t>(mesh.positions.size());
  JointWeights w;
  w.joints = glm::u16vec4(joint, 0, 0, 0);
  w.weights = glm::vec4(1, 0, 0, 0);
  const uint32_t n = static_cast<uint32_t>(segments);
  auto point = [&](float polar, float azimuth) {
    return centre + axis[0] * (radii.x * std::sin(polar) * std::cos(azimuth)) +
           axis[1] * (radii.y * std::cos(polar)) +
           axis[2] * (radii.z * std::sin(polar) * std::sin(azimuth));
  };
  const uint32_t top = add_vertex(mesh, point(0.0f, 0.0f), w, color);
  for (int s = 1; s < stacks; ++s) {
    const float polar = 0.5f * kTwoPi * static_cast<float>(s) / static_cast<float>(stacks);
    for (uint32_t i = 0; i < n; ++i)
      add_vertex(mesh, point(polar, kTwoPi * static_cast<float>(i) / static_cast<float>(n)), w,
                 color);
  }
  const uint32_t bottom = add_vertex(mesh, point(0.5f * kTwoPi, 0.0f), w, color);
  auto ring = [&](int s) { return top + 1 + static_cast<uint32_t>(s - 1) * n; };
  for (uint32_t i = 0; i < n; ++i) {
    const uint32_t j = (i + 1) % n;
    add_triangle(mesh, top, ring(1) + j, ring(1) + i);
    for (int s = 1; s + 1 < stacks; ++s) {
      add_triangle(mesh, ring(s) + i, ring(s) + j, ring(s + 1) + j);
      add_triangle(mesh, ring(s) + i, ring(s + 1) + j, ring(s + 1) + i);
    }
    add_triangle(mesh, ring(stacks - 1) + i, ring(stacks - 1) + j, bottom);
  }
  orient_outward(mesh, first_triangle);
  return first_vertex;
}

void compute_vertex_normals(SkinnedMesh& mesh) {
  mesh.normals.assign(mesh.positions.size(), glm::vec3(0.0f));
  for (size_t i = 0; i + 2 < mesh.indices.size(); i += 3) {
    const uint32_t a = mesh.indices[i], b = mesh.indices[i + 1], c = mesh.indices[i + 2];
    // The cross product's length is twice the area: area weighting for free.
    const glm::vec3 n =
        glm::cross(mesh.positions[b] - mesh.positions[a], mesh.positions[c] - mesh.positions[a]);
    mesh.normals[a] += n;
    mesh.normals[b] += n;
    mesh.normals[c] += n;
  }
  for (glm::vec3& n : mesh.normals) {
    const float len = glm::length(n);
    n = len > 0.0f ? n / len : glm::vec3(0, 1, 0);
  }
}

}  // namespace crowdsynth
