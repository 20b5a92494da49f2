#include "render/crowd_mesh_pack.h"

#include <algorithm>
#include <bit>
#include <stdexcept>
#include <string>

#include <glm/gtc/packing.hpp>

namespace crowdsynth {

namespace {

// Vertex i of `m`; raises `influences` to the weight slots it uses.
gpu::PackedSkinVertex pack_vertex(const SkinnedMesh& m, size_t i, bool textured, uint32_t& influences) {
  const glm::vec4 color = m.colors.empty() ? glm::vec4(0.7f) : m.colors[i];
  const glm::vec4 w = m.weights[i];
  uint32_t joints = 0;
  for (int c = 0; c < 4; ++c) {
    if (m.joints[i][c] > 255) throw std::invalid_argument("the animated crowd supports at most 256 joints");
    joints |= uint32_t(m.joints[i][c]) << (8 * c);
    if (w[c] != 0.0f) influences = std::max(influences, uint32_t(c + 1));
  }
  const uint32_t look = textured ? glm::packHalf2x16(m.uvs[i]) : glm::packUnorm4x8(color);
  gpu::PackedSkinVertex v;
  v.position_color = glm::vec4(m.positions[i], std::bit_cast<float>(look));
  v.packed = glm::uvec4(glm::packSnorm4x8(glm::vec4(m.normals[i], 0.0f)), joints,
                        glm::packUnorm2x16(glm::vec2(w.x, w.y)), glm::packUnorm2x16(glm::vec2(w.z, w.w)));
  return v;
}

}  // namespace

PackedCrowdMeshes pack_crowd_meshes(std::span<const CrowdMesh> meshes) {
  if (meshes.empty()) throw std::invalid_argument("the animated crowd needs at least one mesh");
  if (meshes.size() * gpu::kLodLevels >= gpu::kCullListMask)
    throw std::invalid_argument("the animated crowd has too many mesh types");
  PackedCrowdMeshes out;
  for (const CrowdMesh& mesh : meshes) {
    if (mesh.lods.size() != gpu::kLodLevels)
      throw std::invalid_argument("the animated crowd needs " + std::to_string(gpu::kLodLevels) + " levels of detail");
    const bool textured = mesh.texture && !mesh.texture->empty();
    out.textured.push_back(textured ? 1 : 0);
    out.base_color_factors.push_back(textured ? mesh.texture->factor : glm::vec4(1.0f));
    out.lod_triangles.emplace_back();
    for (uint32_t k = 0; k < gpu::kLodLevels; ++k) {
      const SkinnedMesh& m = mesh.lods[k].mesh;
      if (textured && m.uvs.size() != m.vertex_count())
        throw std::invalid_argument("a textured crowd mesh needs texture coordinates");
      out.draws.push_back({static_cast<uint32_t>(m.indices.size()), 0, static_cast<uint32_t>(out.indices.size()),
                           static_cast<int32_t>(out.vertices.size()), 0});
      out.lists.push_back({static_cast<uint32_t>(out.vertices.size()), static_cast<uint32_t>(m.vertex_count())});
      out.lod_triangles.back()[k] = static_cast<uint32_t>(m.triangle_count());
      for (size_t i = 0; i < m.vertex_count(); ++i) out.vertices.push_back(pack_vertex(m, i, textured, out.influences));
      out.indices.insert(out.indices.end(), m.indices.begin(), m.indices.end());
    }
  }
  return out;
}

}  // namespace crowdsynth
