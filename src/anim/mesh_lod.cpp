#include "anim/mesh_lod.h"

#include <meshoptimizer.h>

#include <stdexcept>

#include "anim/lod_uv_charts.h"

namespace crowdsynth {
namespace {

SkinnedMesh compact(const SkinnedMesh& src, const std::vector<uint32_t>& indices) {
  std::vector<uint32_t> remap(src.vertex_count());
  const size_t unique = meshopt_optimizeVertexFetchRemap(remap.data(), indices.data(), indices.size(),
                                                         src.vertex_count());
  SkinnedMesh out;
  out.inverse_bind = src.inverse_bind;
  out.positions.resize(unique);
  out.normals.resize(unique);
  out.joints.resize(unique);
  out.weights.resize(unique);
  if (!src.colors.empty()) out.colors.resize(unique);
  if (!src.uvs.empty()) out.uvs.resize(unique);
  for (size_t v = 0; v < src.vertex_count(); ++v) {
    const uint32_t to = remap[v];
    if (to == ~0u) continue;
    out.positions[to] = src.positions[v];
    out.normals[to] = src.normals[v];
    out.joints[to] = src.joints[v];
    out.weights[to] = src.weights[v];
    if (!src.colors.empty()) out.colors[to] = src.colors[v];
    if (!src.uvs.empty()) out.uvs[to] = src.uvs[v];
  }
  out.indices.resize(indices.size());
  meshopt_remapIndexBuffer(out.indices.data(), indices.data(), indices.size(), remap.data());
  meshopt_optimizeVertexCache(out.indices.data(), out.indices.data(), out.indices.size(), unique);
  return out;
}

}  // namespace

std::vector<MeshLod> build_mesh_lods(const SkinnedMesh& mesh, std::span<const float> ratios) {
  if (mesh.indices.empty() || mesh.positions.empty()) throw std::invalid_argument("cannot simplify an empty mesh");
  std::vector<MeshLod> lods;
  lods.push_back({compact(mesh, mesh.indices), 1.0f, 0.0f});
  const float* positions = &mesh.positions[0].x;
  for (float ratio : ratios) {
    if (!(ratio > 0.0f && ratio <= 1.0f)) throw std::invalid_argument("LOD ratios must be in (0, 1]");
    const size_t target = std::max<size_t>(3, size_t(double(mesh.indices.size()) * ratio) / 3 * 3);
    std::vector<uint32_t> out(mesh.indices.size());
    float error = 0.0f;
    bool sloppy = false;
    size_t count = meshopt_simplify(out.data(), mesh.indices.data(), mesh.indices.size(), positions,
                                    mesh.vertex_count(), sizeof(glm::vec3), target, 1.0f, 0, &error);
    if (count > target + target / 4) {
      // Seams (UV, tint) and open borders stop the edge collapser: finish with the sloppy simplifier.
      std::vector<uint32_t> first(out.begin(), out.begin() + count);
      count = meshopt_simplifySloppy(out.data(), first.data(), first.size(), positions, mesh.vertex_count(),
                                     sizeof(glm::vec3), target, 1.0f, &error);
      sloppy = true;
    }
    out.resize(count);
    if (out.empty()) throw std::invalid_argument("the mesh simplified to nothing at ratio " + std::to_string(ratio));
    // The edge collapser keeps UV seams (duplicated vertices); the sloppy one does not, so its
    // triangles across charts get one UV each (a textured mesh only; see lod_uv_charts.h).
    if (sloppy && !mesh.uvs.empty())
      lods.push_back({compact(assign_chart_uvs(mesh, out), out), ratio, error});
    else
      lods.push_back({compact(mesh, out), ratio, error});
  }
  return lods;
}

std::vector<MeshLod> build_mesh_lods(const SkinnedMesh& mesh) {
  const float ratios[] = {0.30f, 0.035f, 0.015f};
  return build_mesh_lods(mesh, ratios);
}

}  // namespace crowdsynth
