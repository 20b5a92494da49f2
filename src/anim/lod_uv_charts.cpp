#include "anim/lod_uv_charts.h"

#include <algorithm>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <unordered_map>

namespace crowdsynth {
namespace {

uint32_t find(std::vector<uint32_t>& parent, uint32_t v) {
  while (parent[v] != v) v = parent[v] = parent[parent[v]];
  return v;
}

// Squared distance from p to triangle abc (closest point by Voronoi regions, Ericson,
// "Real-Time Collision Detection" 5.1.5).
float distance2_to_triangle(glm::vec3 p, glm::vec3 a, glm::vec3 b, glm::vec3 c) {
  const glm::vec3 ab = b - a, ac = c - a, ap = p - a;
  const float d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  auto d2to = [&](glm::vec3 q) { return glm::dot(p - q, p - q); };
  if (d1 <= 0.0f && d2 <= 0.0f) return d2to(a);
  const glm::vec3 bp = p - b;
  const float d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3 >= 0.0f && d4 <= d3) return d2to(b);
  const float vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0f && d1 >= 0.0f && d3 <= 0.0f) return d2to(a + ab * (d1 / (d1 - d3)));
  const glm::vec3 cp = p - c;
  const float d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0.0f && d5 <= d6) return d2to(c);
  const float vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0f && d2 >= 0.0f && d6 <= 0.0f) return d2to(a + ac * (d2 / (d2 - d6)));
  const float va = d3 * d6 - d5 * d4;
  if (va <= 0.0f && d4 - d3 >= 0.0f && d5 - d6 >= 0.0f)
    return d2to(b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))));
  const float denom = va + vb + vc;
  if (!(denom > 0.0f)) return std::min({d2to(a), d2to(b), d2to(c)});  // degenerate triangle
  return d2to(a + ab * (vb / denom) + ac * (vc / denom));
}

glm::vec3 face_normal(const SkinnedMesh& m, const uint32_t* t) {
  return glm::cross(m.positions[t[1]] - m.positions[t[0]], m.positions[t[2]] - m.positions[t[0]]);
}

}  // namespace

std::vector<uint32_t> uv_charts(const SkinnedMesh& mesh) {
  std::vector<uint32_t> parent(mesh.vertex_count());
  std::iota(parent.begin(), parent.end(), 0u);
  for (size_t i = 0; i + 2 < mesh.indices.size(); i += 3)
    for (int k = 1; k < 3; ++k) {
      const uint32_t a = find(parent, mesh.indices[i]), b = find(parent, mesh.indices[i + k]);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  std::vector<uint32_t> chart(mesh.vertex_count());
  std::unordered_map<uint32_t, uint32_t> id;
  for (uint32_t v = 0; v < chart.size(); ++v) {
    const uint32_t root = find(parent, v);
    chart[v] = id.emplace(root, static_cast<uint32_t>(id.size())).first->second;
  }
  return chart;
}

SkinnedMesh assign_chart_uvs(const SkinnedMesh& source, std::vector<uint32_t>& coarse) {
  if (coarse.size() % 3 != 0) throw std::invalid_argument("coarse indices are not a triangle list");
  for (uint32_t i : coarse)
    if (i >= source.vertex_count()) throw std::invalid_argument("coarse index out of range");
  SkinnedMesh out = source;
  if (source.uvs.empty()) return out;
  const std::vector<uint32_t> chart = uv_charts(source);
  const size_t n_coarse = coarse.size() / 3, n_source = source.triangle_count();
  std::vector<uint8_t> straddles(n_coarse);
  bool any = false;
  for (size_t t = 0; t < n_coarse; ++t) {
    const uint32_t* c = &coarse[3 * t];
    straddles[t] = chart[c[0]] != chart[c[1]] || chart[c[0]] != chart[c[2]];
    any = any || straddles[t];
  }
  if (!any) return out;
  std::vector<glm::vec3> coarse_normal(n_coarse);
  for (size_t t = 0; t < n_coarse; ++t) coarse_normal[t] = face_normal(source, &coarse[3 * t]);
  // Per straddling coarse triangle: area per chart and the largest source triangle per chart.
  struct Share {
    double area = 0.0, largest = -1.0;
    glm::vec2 uv{0.0f};
  };
  std::vector<std::unordered_map<uint32_t, Share>> shares(n_coarse);
  for (size_t s = 0; s < n_source; ++s) {
    const uint32_t* v = &source.indices[3 * s];
    const glm::vec3 centroid =
        (source.positions[v[0]] + source.positions[v[1]] + source.positions[v[2]]) / 3.0f;
    const glm::vec3 n = face_normal(source, v);
    const double area = 0.5 * glm::length(n);
    if (!(area > 0.0)) continue;
    size_t best = n_coarse, best_any = n_coarse;
    float best_d = std::numeric_limits<float>::infinity(), best_any_d = best_d;
    for (size_t t = 0; t < n_coarse; ++t) {
      const uint32_t* c = &coarse[3 * t];
      const float d = distance2_to_triangle(centroid, source.positions[c[0]],
                                            source.positions[c[1]], source.positions[c[2]]);
      if (d < best_any_d) best_any_d = d, best_any = t;
      if (d < best_d && glm::dot(n, coarse_normal[t]) > 0.0f) best_d = d, best = t;
    }
    if (best == n_coarse) best = best_any;
    if (best == n_coarse || !straddles[best]) continue;
    Share& sh = shares[best][chart[v[0]]];
    sh.area += area;
    if (area > sh.largest) {
      sh.largest = area;
      sh.uv = (source.uvs[v[0]] + source.uvs[v[1]] + source.uvs[v[2]]) / 3.0f;
    }
  }
  for (size_t t = 0; t < n_coarse; ++t) {
    if (!straddles[t]) continue;
    uint32_t* c = &coarse[3 * t];
    glm::vec2 uv = source.uvs[c[0]];
    double most = -1.0;
    uint32_t most_id = 0;
    for (const auto& [id, sh] : shares[t])  // ties: the lower chart id, for determinism
      if (sh.area > most || (sh.area == most && id < most_id))
        most = sh.area, most_id = id, uv = sh.uv;
    for (int k = 0; k < 3; ++k) {
      const uint32_t from = c[k];
      c[k] = static_cast<uint32_t>(out.positions.size());
      out.positions.push_back(source.positions[from]);
      out.normals.push_back(source.normals[from]);
      out.joints.push_back(source.joints[from]);
      out.weights.push_back(source.weights[from]);
      if (!source.colors.empty()) out.colors.push_back(source.colors[from]);
      out.uvs.push_back(uv);
    }
  }
  return out;
}

}  // namespace crowdsynth
