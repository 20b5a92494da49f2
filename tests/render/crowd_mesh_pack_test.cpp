// pack_crowd_meshes: every mesh type's levels in one vertex and one index array, each list's
// draw and vertex span pointing at its own level, vertices that unpack to the mesh's, the weight
// slots in use, and a clear refusal of meshes the GPU crowd cannot draw.
#include <bit>
#include <stdexcept>

#include <glm/gtc/packing.hpp>
#include <gtest/gtest.h>

#include "anim/humanoid_mesh.h"
#include "io/model_file.h"
#include "render/crowd_mesh_pack.h"
#include "support/test_data.h"

namespace crowdsynth {
namespace {

class CrowdMeshPackTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const SynergyModel model = load_model(test::source_dir() / "assets" / "default_model.csm");
    lods_ = build_mesh_lods(make_humanoid_mesh(model.skeleton));
    ASSERT_EQ(lods_.size(), gpu::kLodLevels);
  }
  std::vector<MeshLod> lods_;
};

TEST_F(CrowdMeshPackTest, ListsPointAtTheirOwnLevels) {
  // Two types: the humanoid, and the same with every weight on its first joint.
  std::vector<CrowdMesh> meshes(2);
  meshes[0].lods = lods_;
  meshes[1].lods = lods_;
  for (MeshLod& lod : meshes[1].lods)
    for (glm::vec4& w : lod.mesh.weights) w = glm::vec4(1.0f, 0.0f, 0.0f, 0.0f);
  const PackedCrowdMeshes p = pack_crowd_meshes(meshes);
  ASSERT_EQ(p.lists.size(), 2 * gpu::kLodLevels);
  ASSERT_EQ(p.draws.size(), p.lists.size());
  EXPECT_EQ(p.textured, (std::vector<uint8_t>{0, 0}));
  uint32_t vertex = 0, index = 0, influences = 1;
  for (const MeshLod& lod : lods_)
    for (const glm::vec4& w : lod.mesh.weights)
      for (uint32_t c = 0; c < 4; ++c)
        if (w[c] != 0.0f) influences = std::max(influences, c + 1);
  EXPECT_GT(influences, 1u) << "the humanoid's weights should use more than one slot";
  EXPECT_EQ(p.influences, influences);
  for (uint32_t list = 0; list < p.lists.size(); ++list) {
    const SkinnedMesh& m = meshes[list / gpu::kLodLevels].lods[list % gpu::kLodLevels].mesh;
    EXPECT_EQ(p.lists[list].vertex_offset, vertex) << "list " << list;
    EXPECT_EQ(p.lists[list].vertex_count, m.vertex_count()) << "list " << list;
    EXPECT_EQ(p.draws[list].vertex_offset, int32_t(vertex)) << "list " << list;
    EXPECT_EQ(p.draws[list].first_index, index) << "list " << list;
    EXPECT_EQ(p.draws[list].index_count, m.indices.size()) << "list " << list;
    EXPECT_EQ(p.draws[list].instance_count, 0u);
    EXPECT_EQ(p.lod_triangles[list / gpu::kLodLevels][list % gpu::kLodLevels], m.triangle_count());
    for (size_t i = 0; i < m.indices.size(); ++i) ASSERT_EQ(p.indices[index + i], m.indices[i]);
    // Every vertex unpacks to the mesh's: position, joints, weights (16-bit), normal (8-bit).
    for (size_t i = 0; i < m.vertex_count(); ++i) {
      const gpu::PackedSkinVertex& v = p.vertices[vertex + i];
      ASSERT_EQ(glm::vec3(v.position_color), m.positions[i]);
      for (int c = 0; c < 4; ++c) ASSERT_EQ((v.packed.y >> (8 * c)) & 0xffu, uint32_t(m.joints[i][c]));
      const glm::vec4 w(glm::unpackUnorm2x16(v.packed.z), glm::unpackUnorm2x16(v.packed.w));
      for (int c = 0; c < 4; ++c) ASSERT_NEAR(w[c], m.weights[i][c], 0.5 / 65535.0 + 1e-7);
      ASSERT_LT(glm::length(glm::vec3(glm::unpackSnorm4x8(v.packed.x)) - m.normals[i]), 0.02f);
    }
    vertex += static_cast<uint32_t>(m.vertex_count());
    index += static_cast<uint32_t>(m.indices.size());
  }
  EXPECT_EQ(p.vertices.size(), vertex);
  EXPECT_EQ(p.indices.size(), index);
}

TEST_F(CrowdMeshPackTest, RefusesMeshesTheCrowdCannotDraw) {
  EXPECT_THROW(pack_crowd_meshes({}), std::invalid_argument);
  std::vector<CrowdMesh> three_levels(1);
  three_levels[0].lods.assign(lods_.begin(), lods_.begin() + 3);
  EXPECT_THROW(pack_crowd_meshes(three_levels), std::invalid_argument);
  std::vector<CrowdMesh> far_joint(1);
  far_joint[0].lods = lods_;
  far_joint[0].lods[2].mesh.joints[0][0] = 256;
  EXPECT_THROW(pack_crowd_meshes(far_joint), std::invalid_argument);
  TextureImage texture;
  texture.width = texture.height = 1;
  texture.rgba = {255, 255, 255, 255};
  std::vector<CrowdMesh> no_uvs(1);
  no_uvs[0].lods = lods_;
  no_uvs[0].texture = &texture;
  for (MeshLod& lod : no_uvs[0].lods) lod.mesh.uvs.clear();
  EXPECT_THROW(pack_crowd_meshes(no_uvs), std::invalid_argument);
  // With texture coordinates the same mesh packs, shaded from its texture.
  for (MeshLod& lod : no_uvs[0].lods) lod.mesh.uvs.assign(lod.mesh.vertex_count(), glm::vec2(0.25f, 0.75f));
  const PackedCrowdMeshes p = pack_crowd_meshes(no_uvs);
  EXPECT_EQ(p.textured, (std::vector<uint8_t>{1}));
  EXPECT_EQ(glm::unpackHalf2x16(std::bit_cast<uint32_t>(p.vertices[0].position_color.w)), glm::vec2(0.25f, 0.75f));
}

}  // namespace
}  // namespace crowdsynth
