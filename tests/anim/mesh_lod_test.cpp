// Levels of detail (anim/mesh_lod.h, anim/lod_uv_charts.h) keep the look of the mesh they reduce:
// the humanoid's triangle counts, and the Knight's texture colours at every level (the far
// Knights of the mixed_crowd golden were painted with atlas colours the model does not have).
#include <cmath>
#include <cstdio>
#include <map>

#include <gtest/gtest.h>

#include "anim/crowd_animation.h"
#include "anim/humanoid_mesh.h"
#include "anim/lod_uv_charts.h"
#include "anim/mesh_lod.h"
#include "io/character_file.h"
#include "io/model_file.h"
#include "support/test_data.h"

namespace crowdsynth {
namespace {

float srgb_to_linear(uint8_t c) {
  const float s = c / 255.0f;
  return s <= 0.04045f ? s / 12.92f : std::pow((s + 0.055f) / 1.055f, 2.4f);
}

// The base colour at `uv` as the renderer samples it: an sRGB image decoded to linear, bilinear
// filtering, repeat addressing, texel centres at (i + 0.5) / size (Vulkan), v down (glTF).
glm::vec3 sample_texture(const TextureImage& t, glm::vec2 uv) {
  const float x = uv.x * float(t.width) - 0.5f, y = uv.y * float(t.height) - 0.5f;
  const float fx = std::floor(x), fy = std::floor(y);
  auto texel = [&](float i, float j) {
    const int64_t w = t.width, h = t.height;
    const int64_t ix = ((int64_t(i) % w) + w) % w, iy = ((int64_t(j) % h) + h) % h;
    const uint8_t* p = &t.rgba[size_t(iy * w + ix) * 4];
    return glm::vec3(srgb_to_linear(p[0]), srgb_to_linear(p[1]), srgb_to_linear(p[2]));
  };
  const float ax = x - fx, ay = y - fy;
  return glm::mix(glm::mix(texel(fx, fy), texel(fx + 1, fy), ax),
                  glm::mix(texel(fx, fy + 1), texel(fx + 1, fy + 1), ax), ay);
}

// Area-weighted colour distribution of a textured mesh's surface: each triangle cut into m^2
// equal sub-triangles (edges of at most `spacing` metres), each sub-triangle's centre sampled at
// its interpolated UV. Bins: 8 levels per channel of the linear colour's sRGB code.
using ColourHistogram = std::map<int, double>;
ColourHistogram colour_histogram(const SkinnedMesh& mesh, const TextureImage& tex,
                                 float spacing = 0.01f) {
  ColourHistogram h;
  double total = 0.0;
  auto bin = [](glm::vec3 lin) {
    int key = 0;
    for (int c = 0; c < 3; ++c) {
      const float s =
          lin[c] <= 0.0031308f ? 12.92f * lin[c] : 1.055f * std::pow(lin[c], 1.0f / 2.4f) - 0.055f;
      key = key * 8 + std::clamp(int(s * 8.0f), 0, 7);
    }
    return key;
  };
  for (size_t t = 0; t < mesh.triangle_count(); ++t) {
    const uint32_t ia = mesh.indices[3 * t], ib = mesh.indices[3 * t + 1],
                   ic = mesh.indices[3 * t + 2];
    const glm::vec3 a = mesh.positions[ia], b = mesh.positions[ib], c = mesh.positions[ic];
    const double area = 0.5 * glm::length(glm::cross(b - a, c - a));
    if (area <= 0.0) continue;
    const float longest = std::max({glm::length(b - a), glm::length(c - b), glm::length(a - c)});
    const int m = std::max(1, int(std::ceil(longest / spacing)));
    const double w = area / (double(m) * m);
    auto add = [&](float i, float j) {
      const float u = i / m, v = j / m;
      const glm::vec2 uv = (1.0f - u - v) * mesh.uvs[ia] + u * mesh.uvs[ib] + v * mesh.uvs[ic];
      h[bin(sample_texture(tex, uv))] += w;
      total += w;
    };
    for (int i = 0; i < m; ++i)
      for (int j = 0; i + j < m; ++j) {
        add(i + 1.0f / 3.0f, j + 1.0f / 3.0f);
        if (i + j < m - 1) add(i + 2.0f / 3.0f, j + 2.0f / 3.0f);
      }
  }
  for (auto& [k, v] : h) v /= total;
  return h;
}

// Total variation distance between two distributions, in [0, 1].
double total_variation(const ColourHistogram& p, const ColourHistogram& q) {
  double d = 0.0;
  for (const auto& [k, v] : p) d += std::abs(v - (q.count(k) ? q.at(k) : 0.0));
  for (const auto& [k, v] : q)
    if (!p.count(k)) d += v;
  return 0.5 * d;
}

// Share of p's area in bins that hold under 0.1 % of q's area: colours q does not have.
double foreign_share(const ColourHistogram& p, const ColourHistogram& q) {
  double s = 0.0;
  for (const auto& [k, v] : p)
    if (!q.count(k) || q.at(k) < 1e-3) s += v;
  return s;
}

// Measured on the Knight (4712 triangles; levels 1412, 139 and 45): before the chart fix level 2
// had total variation 0.438 from level 0 and 4.5 % of its area in colours level 0 has (almost)
// nowhere; with it 0.221 and 0.0 %. Level 1 (edge collapse, seams kept): 0.066 and 0.24 %.
TEST(MeshLod, KnightLevelsKeepTheTextureColours) {
  CROWDSYNTH_REQUIRE_MOCAP(mocap);
  const SynergyModel model = load_model(test::source_dir() / "assets" / "default_model.csm");
  const LoadedCharacter knight =
      load_character_body(test::source_dir() / "assets" / "characters" / "knight.json",
                          model.skeleton, contact_rule(model).ankle_height);
  const std::vector<MeshLod> lods = build_mesh_lods(knight.body.mesh);
  ASSERT_EQ(lods.size(), 4u);
  const ColourHistogram base = colour_histogram(lods[0].mesh, knight.texture);
  for (size_t k = 1; k < lods.size(); ++k) {
    const ColourHistogram h = colour_histogram(lods[k].mesh, knight.texture);
    const double tv = total_variation(h, base), foreign = foreign_share(h, base);
    std::printf(
        "level %zu: %zu triangles, %zu vertices, total variation %.4f, foreign colours %.4f\n", k,
        lods[k].mesh.triangle_count(), lods[k].mesh.vertex_count(), tv, foreign);
    EXPECT_LT(tv, k < 3 ? 0.3 : 0.4) << "level " << k;  // level 3 (45 triangles): 0.346
    EXPECT_LT(foreign, 0.01) << "level " << k;
    EXPECT_LT(lods[k].mesh.triangle_count(), lods[k - 1].mesh.triangle_count());
  }
}

// The untextured humanoid: 2448 / 734 / 84 / 24 triangles, vertex colours copied from its own
// vertices.
TEST(MeshLod, HumanoidKeepsItsLevels) {
  const SynergyModel model = load_model(test::source_dir() / "assets" / "default_model.csm");
  const SkinnedMesh mesh = make_humanoid_mesh(model.skeleton);
  const std::vector<MeshLod> lods = build_mesh_lods(mesh);
  ASSERT_EQ(lods.size(), 4u);
  EXPECT_EQ(lods[0].mesh.triangle_count(), 2448u);
  EXPECT_EQ(lods[1].mesh.triangle_count(), 734u);
  EXPECT_EQ(lods[2].mesh.triangle_count(), 84u);
  EXPECT_EQ(lods[3].mesh.triangle_count(), 36u);
  for (const MeshLod& l : lods) {
    EXPECT_TRUE(l.mesh.uvs.empty());
    EXPECT_LE(l.mesh.vertex_count(), mesh.vertex_count());
  }
}

// Two UV charts side by side (a seam: duplicated vertices along x = 1): chart 0 covers
// [0,1]x[0,1] with UVs near (0.05, 0.05), chart 1 covers [1,3]x[0,1] with UVs near (0.95, 0.95).
SkinnedMesh two_charts() {
  SkinnedMesh m;
  auto vertex = [&](float x, float y, glm::vec2 uv) {
    m.positions.push_back({x, y, 0.0f});
    m.normals.push_back({0, 0, 1});
    m.joints.push_back({0, 0, 0, 0});
    m.weights.push_back({1, 0, 0, 0});
    m.colors.push_back(glm::vec4(1.0f));
    m.uvs.push_back(uv);
  };
  const glm::vec2 a(0.05f), b(0.95f);
  vertex(0, 0, a), vertex(1, 0, a + 0.01f), vertex(1, 1, a + 0.02f),
      vertex(0, 1, a + 0.03f);  // 0-3
  vertex(1, 0, b), vertex(3, 0, b + 0.01f), vertex(3, 1, b + 0.02f),
      vertex(1, 1, b + 0.03f);  // 4-7
  m.indices = {0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7};
  m.inverse_bind = {glm::mat4(1.0f)};
  return m;
}

TEST(LodUvCharts, ChartsAreTheIslandsJoinedByTriangles) {
  const std::vector<uint32_t> chart = uv_charts(two_charts());
  EXPECT_EQ(chart, (std::vector<uint32_t>{0, 0, 0, 0, 1, 1, 1, 1}));
}

TEST(LodUvCharts, AStraddlingTriangleTakesTheLargerChartsColourOnEveryCorner) {
  const SkinnedMesh src = two_charts();
  // Triangle 0 joins chart 0's corner (0,0) with chart 1's far corners; triangle 1 lies in chart 0.
  std::vector<uint32_t> coarse = {0, 5, 6, 0, 2, 3};
  const SkinnedMesh out = assign_chart_uvs(src, coarse);
  out.validate(1);
  ASSERT_EQ(out.vertex_count(), src.vertex_count() + 3);
  EXPECT_EQ(std::vector<uint32_t>(coarse.begin() + 3, coarse.end()),
            (std::vector<uint32_t>{0, 2, 3}));
  // Source triangles nearest triangle 0: both of chart 1 (area 2) and chart 0's lower one
  // (area 0.5): chart 1 wins, with the centroid UV of its first (largest, first-found) triangle.
  const glm::vec2 expect = (src.uvs[4] + src.uvs[5] + src.uvs[6]) / 3.0f;
  const uint32_t from[3] = {0, 5, 6};
  for (int k = 0; k < 3; ++k) {
    const uint32_t v = coarse[k];
    EXPECT_GE(v, src.vertex_count());
    EXPECT_EQ(out.positions[v], src.positions[from[k]]);
    EXPECT_NEAR(out.uvs[v].x, expect.x, 1e-6f);
    EXPECT_NEAR(out.uvs[v].y, expect.y, 1e-6f);
  }
  // Without uvs nothing changes.
  SkinnedMesh plain = src;
  plain.uvs.clear();
  std::vector<uint32_t> again = {0, 5, 6};
  EXPECT_EQ(assign_chart_uvs(plain, again).vertex_count(), src.vertex_count());
  EXPECT_EQ(again, (std::vector<uint32_t>{0, 5, 6}));
  std::vector<uint32_t> bad = {0, 5, 99};
  EXPECT_THROW(assign_chart_uvs(src, bad), std::invalid_argument);
}

}  // namespace
}  // namespace crowdsynth
