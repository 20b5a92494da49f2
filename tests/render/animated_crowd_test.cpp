// The GPU-animated crowd on screen: culling and LOD selection against the CPU rule, nothing drawn
// outside the frustum, the same pose at every level of detail, and a golden image of 1,000
// characters walking on the model's oscillators (look at tests/golden/animated_crowd_1000.png
// when it changes: a dense crowd on the gridded ground, every figure mid-stride, facing +Z, no
// figure missing at the frame edges, distant figures coarser but in the same pose, each with a
// soft sun shadow falling to the lower right of the frame and a faint contact disc at its feet;
// no speckles (shadow acne) on the ground or the figures).
#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <set>

#include <glm/gtc/packing.hpp>
#include <gtest/gtest.h>

#include "anim/clothing_palette.h"
#include "anim/crowd_animation.h"
#include "anim/humanoid_mesh.h"
#include "anim/skinning.h"
#include "io/model_file.h"
#include "render/gpu_crowd_pipeline.h"
#include "support/gpu/golden.h"
#include "support/gpu/vk_test_context.h"
#include "support/test_data.h"

namespace crowdsynth {
namespace {

struct CrowdInput {
  std::vector<CharacterControl> controls;
  std::vector<float> blends, phase;
  std::vector<gpu::InstanceData> tints;
};

CrowdInput grid_crowd(const SynergyModel& m, int n, float spacing, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  CrowdInput c;
  const int columns = static_cast<int>(std::ceil(std::sqrt(double(n))));
  for (int i = 0; i < n; ++i) {
    const int style = i % static_cast<int>(m.styles.size());
    const float jx = unit(rng) - 0.5f, jz = unit(rng) - 0.5f;
    c.controls.push_back({{(i % columns - 0.5f * (columns - 1)) * spacing + 0.2f * jx,
                           (i / columns - 0.5f * (columns - 1)) * spacing * 1.3f + 0.2f * jz},
                          0.0f, 1.0f / m.styles[style].cycle_duration});
    c.phase.push_back(unit(rng));
    std::vector<float> row(m.styles.size(), 0.0f);
    row[style] = 1.0f;
    c.blends.insert(c.blends.end(), row.begin(), row.end());
    c.tints.push_back({glm::vec4(clothing_color(rng, kUpperClothing), 1.0f),
                       glm::vec4(clothing_color(rng, kLowerClothing), 1.0f)});
  }
  return c;
}

class AnimatedCrowdTest : public test::VkTest {
 protected:
  void SetUp() override {
    VkTest::SetUp();
    model_ = load_model(test::source_dir() / "assets" / "default_model.csm");
    mesh_ = make_humanoid_mesh(model_.skeleton);
  }
  std::unique_ptr<GpuCrowdPipeline> pipeline(const CrowdInput& c, uint32_t w, uint32_t h, uint32_t samples = 1,
                                             const AnimatedCrowdOptions& crowd = {}) {
    return std::make_unique<GpuCrowdPipeline>(ctx(), model_, mesh_, c.controls, c.blends, c.phase, c.tints,
                                              GpuCrowdPipelineDesc{w, h, samples, crowd});
  }
  static std::vector<uint8_t> one_frame(GpuCrowdPipeline& p, const Camera& cam, double dt = 0.0,
                                        const SceneLook& look = {}) {
    EXPECT_FALSE(p.frame(0, dt, cam, look).has_value());
    std::vector<FinishedFrame> f = p.finish();
    EXPECT_EQ(f.size(), 1u);
    return std::move(f.at(0).rgba);
  }
  // The frame after 10 animation steps of 1/60 s (the crowd posed away from its start).
  static std::vector<uint8_t> settled_frame(GpuCrowdPipeline& p, const Camera& cam, const SceneLook& look = {}) {
    for (int i = 0; i < 10; ++i) p.animation().step(1.0 / 60.0);
    p.animation().drain();
    return one_frame(p, cam, 1.0 / 60.0, look);
  }
  SynergyModel model_;
  SkinnedMesh mesh_;
};

// `n` characters scattered over 240 x 240 m around the camera `cam`: some behind it, some beside
// the frustum, the first 100 in a cluster 2-9 m in front of it (the near levels), far ones at 2.
CrowdInput scattered_crowd(const SynergyModel& m, int n, const Camera& cam) {
  CrowdInput c = grid_crowd(m, n, 1.0f, 21);
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  const glm::vec3 ahead = glm::normalize(cam.target - cam.position);
  const glm::vec2 forward = glm::normalize(glm::vec2(ahead.x, ahead.z)), side(-forward.y, forward.x);
  for (size_t i = 0; i < c.controls.size(); ++i) {
    if (i < 100) {
      c.controls[i].position = glm::vec2(cam.position.x, cam.position.z) + (2.0f + 7.0f * unit(rng)) * forward +
                               (unit(rng) - 0.5f) * 4.0f * side;
    } else {
      c.controls[i].position = {(unit(rng) - 0.5f) * 240.0f, (unit(rng) - 0.5f) * 240.0f};
    }
  }
  return c;
}

// The CPU rule (classify_character) on the CPU twin's pelvis positions: each character's level
// (-1: culled), and whether it is clear of every threshold (the GPU's floats cannot tip it).
struct CpuCull {
  std::vector<int> lod;
  std::vector<bool> clear;
};

CpuCull cpu_cull(const SynergyModel& m, const SkinnedMesh& mesh, const CrowdInput& c, const VisibilityRule& rule) {
  CpuCrowdAnimation cpu(m, mesh.inverse_bind, c.controls, c.blends, c.phase);
  const int joints = m.skeleton.joint_count();
  CpuCull out;
  for (size_t i = 0; i < c.controls.size(); ++i) {
    const Visibility v = classify_character(rule, glm::vec3(cpu.world_joints()[i * joints][3]));
    out.lod.push_back(v.lod);
    out.clear.push_back(v.margin > 0.01f);
  }
  return out;
}

TEST_F(AnimatedCrowdTest, CullingAndLodMatchTheCpuRule) {
  const Camera cam = orbit_camera({0.0f, 1.0f, 10.0f}, 12.0f, 20.0f, 10.0f);
  CrowdInput c = scattered_crowd(model_, 1000, cam);
  auto p = pipeline(c, 640, 360);
  one_frame(*p, cam);
  const CpuCull cpu = cpu_cull(model_, mesh_, c, p->renderer().rule());
  const std::vector<int>& expect = cpu.lod;
  const std::vector<bool>& clear = cpu.clear;
  int counted[gpu::kLodLevels + 1] = {};
  for (int lod : expect) ++counted[lod + 1];
  EXPECT_GT(counted[0], 300) << "culled";
  for (int lod = 0; lod < int(gpu::kLodLevels); ++lod) EXPECT_GT(counted[lod + 1], 5) << "level " << lod;
  std::vector<int> got(c.controls.size(), -1);
  const auto counts = p->last_lod_counts();
  for (int lod = 0; lod < int(gpu::kLodLevels); ++lod) {
    const std::vector<uint32_t> list = p->renderer().visible(lod);
    EXPECT_EQ(list.size(), counts[lod]);
    for (uint32_t ch : list) {
      ASSERT_LT(ch, got.size());
      EXPECT_EQ(got[ch], -1) << "character " << ch << " listed twice";
      got[ch] = lod;
    }
  }
  int mismatches = 0;
  for (size_t i = 0; i < got.size(); ++i)
    if (clear[i] && got[i] != expect[i]) ++mismatches;
  EXPECT_EQ(mismatches, 0);
}

TEST_F(AnimatedCrowdTest, CharactersOutsideTheFrustumAreNotDrawn) {
  CrowdInput behind = grid_crowd(model_, 200, 1.6f, 22);
  const Camera cam = orbit_camera({0.0f, 1.0f, 0.0f}, 15.0f, 0.0f, 15.0f);  // at z = -15, looking +Z
  for (CharacterControl& k : behind.controls) k.position.y -= 40.0f;      // all behind the camera
  auto p = pipeline(behind, 320, 180);
  const std::vector<uint8_t> a = one_frame(*p, cam);
  const auto counts = p->last_lod_counts();
  EXPECT_EQ(counts[0] + counts[1] + counts[2] + counts[3], 0u);
  // Moved further away (still behind): the same picture, pixel for pixel (only the ground).
  for (CharacterControl& k : behind.controls) k.position.y -= 25.0f;
  auto q = pipeline(behind, 320, 180);
  EXPECT_EQ(a, one_frame(*q, cam));
  // In front of the camera they are drawn.
  for (CharacterControl& k : behind.controls) k.position.y += 65.0f;
  auto r = pipeline(behind, 320, 180);
  EXPECT_NE(a, one_frame(*r, cam));
  const auto front = r->last_lod_counts();
  EXPECT_GT(front[0] + front[1] + front[2] + front[3], 100u);
}

// The cull writes every list in ascending character order, with vertex and with compute
// skinning: each list is the CPU rule's characters of that level in character order (both
// without the few on a threshold), and the pool's vertices are handed out in that order too
// (the view's cull first: its first pooled character at vertex 0, each next one right after
// the previous one's level). 5,000 characters make 79 workgroups, so the offsets between
// workgroups are tested as well as the ranks within one.
TEST_F(AnimatedCrowdTest, CullListsAreInCharacterOrder) {
  const Camera cam = orbit_camera({0.0f, 1.0f, 10.0f}, 12.0f, 20.0f, 10.0f);
  CrowdInput c = scattered_crowd(model_, 5000, cam);
  for (const CrowdSkinning skinning : {CrowdSkinning::Vertex, CrowdSkinning::Compute}) {
    SCOPED_TRACE(skinning == CrowdSkinning::Vertex ? "vertex skinning" : "compute skinning");
    AnimatedCrowdOptions o;
    o.skinning = skinning;
    auto p = pipeline(c, 640, 360, 1, o);
    one_frame(*p, cam);
    const CpuCull cpu = cpu_cull(model_, mesh_, c, p->renderer().rule());
    for (int lod = 0; lod < int(gpu::kLodLevels); ++lod) {
      const std::vector<uint32_t> list = p->renderer().visible(lod);
      EXPECT_GT(list.size(), 5u) << "level " << lod;
      EXPECT_TRUE(std::is_sorted(list.begin(), list.end())) << "level " << lod << " is not in character order";
      EXPECT_EQ(std::adjacent_find(list.begin(), list.end()), list.end()) << "level " << lod << " lists one twice";
      std::vector<uint32_t> got, expect;
      for (uint32_t ch : list)
        if (ch < c.controls.size() && cpu.clear[ch]) got.push_back(ch);
      for (uint32_t ch = 0; ch < c.controls.size(); ++ch)
        if (cpu.clear[ch] && cpu.lod[ch] == lod) expect.push_back(ch);
      EXPECT_EQ(got, expect) << "level " << lod;
    }
    if (skinning == CrowdSkinning::Vertex) continue;
    const AnimatedCrowdRenderer::PooledSnapshot snap = p->renderer().pooled_snapshot();
    ASSERT_GT(snap.instances.size(), 100u);
    std::vector<size_t> order(snap.instances.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(),
              [&](size_t a, size_t b) { return snap.instances[a].character < snap.instances[b].character; });
    uint32_t next_vertex = 0;
    for (size_t i : order) {
      EXPECT_EQ(snap.instances[i].first_vertex, next_vertex) << "character " << snap.instances[i].character;
      next_vertex = snap.instances[i].first_vertex +
                    static_cast<uint32_t>(p->lods().at(snap.lists[i] % gpu::kLodLevels).mesh.vertex_count());
    }
  }
}

// Every level of detail follows the same joint matrices: one character drawn at levels 0 to 3
// (forced by the thresholds) covers nearly the same pixels.
TEST_F(AnimatedCrowdTest, LevelsOfDetailShareThePose) {
  CrowdInput one = grid_crowd(model_, 1, 1.0f, 23);
  const Camera cam = orbit_camera({0.0f, 0.9f, 0.0f}, 3.2f, 150.0f, 5.0f);
  // Without the sun's shadow: it is cast at a coarser level than the figure (see
  // AnimatedCrowdRenderer::set_frame) and would enter the silhouettes compared here.
  SceneLook no_shadow;
  no_shadow.shadows = false;
  auto render_at = [&](float lod0_px, float lod1_px, float lod2_px, double t = 0.3) {
    auto p = pipeline(one, 320, 320);
    p->renderer().rule().lod0_px = lod0_px;
    p->renderer().rule().lod1_px = lod1_px;
    p->renderer().rule().lod2_px = lod2_px;
    std::vector<uint8_t> img = one_frame(*p, cam, t, no_shadow);
    return std::make_pair(img, p->last_lod_counts());
  };
  CrowdInput none = one;
  none.controls[0].position = {0.0f, -100.0f};
  auto empty = pipeline(none, 320, 320);
  const std::vector<uint8_t> background = one_frame(*empty, cam, 0.3, no_shadow);
  auto mask = [&](const std::vector<uint8_t>& img) {
    std::vector<bool> m(img.size() / 4);
    for (size_t i = 0; i < m.size(); ++i)
      for (int ch = 0; ch < 3; ++ch) m[i] = m[i] || img[4 * i + ch] != background[4 * i + ch];
    return m;
  };
  const auto [lod0, c0] = render_at(0.0f, 0.0f, 0.0f);
  const auto [lod1, c1] = render_at(1e9f, 0.0f, 0.0f);
  const auto [lod2, c2] = render_at(1e9f, 1e9f, 0.0f);
  const auto [lod3, c3] = render_at(1e9f, 1e9f, 1e9f);
  EXPECT_EQ(c0[0], 1u);
  EXPECT_EQ(c1[1], 1u);
  EXPECT_EQ(c2[2], 1u);
  EXPECT_EQ(c3[3], 1u);
  // The reference for "a different pose": level 0 half a cycle later (the other leg forward).
  const double half = 0.3 + 0.5 * model_.styles[0].cycle_duration;
  const auto [later, cl] = render_at(0.0f, 0.0f, 0.0f, half);
  const auto [later3, cl3] = render_at(1e9f, 1e9f, 1e9f, half);
  const std::vector<bool> m0 = mask(lod0), m1 = mask(lod1), m2 = mask(lod2), m3 = mask(lod3), ml = mask(later),
                          ml3 = mask(later3);
  auto iou = [](const std::vector<bool>& a, const std::vector<bool>& b) {
    size_t i = 0, u = 0;
    for (size_t k = 0; k < a.size(); ++k) {
      i += a[k] && b[k];
      u += a[k] || b[k];
    }
    return u ? double(i) / double(u) : 0.0;
  };
  size_t area = std::count(m0.begin(), m0.end(), true);
  EXPECT_GT(area, 3000u) << "the character fills a good part of the frame";
  // Silhouette bounding boxes: the extremities (head, hands, feet) keep their vertices at every
  // level, so a level in the same pose has nearly the same box; another pose does not.
  auto box_difference = [](const std::vector<bool>& a, const std::vector<bool>& b) {
    auto box = [](const std::vector<bool>& m) {
      int x0 = 320, y0 = 320, x1 = -1, y1 = -1;
      for (int i = 0; i < int(m.size()); ++i)
        if (m[i]) x0 = std::min(x0, i % 320), x1 = std::max(x1, i % 320), y0 = std::min(y0, i / 320), y1 = std::max(y1, i / 320);
      return std::array<int, 4>{x0, y0, x1, y1};
    };
    const auto p = box(a), q = box(b);
    int d = 0;
    for (int k = 0; k < 4; ++k) d = std::max(d, std::abs(p[k] - q[k]));
    return d;
  };
  const double iou1 = iou(m0, m1), iou2 = iou(m0, m2), iou3 = iou(m0, m3), iou_later = iou(m0, ml),
               iou3_later = iou(m0, ml3);
  const int box1 = box_difference(m0, m1), box2 = box_difference(m0, m2), box3 = box_difference(m0, m3),
            box_later = box_difference(m0, ml);
  std::printf("vs level 0: level 1 IoU %.3f box %d px, level 2 IoU %.3f box %d px, level 3 IoU %.3f box %d px; "
              "level 0 half a cycle later IoU %.3f box %d px, level 3 then IoU %.3f (%zu px)\n",
              iou1, box1, iou2, box2, iou3, box3, iou_later, box_later, iou3_later, area);
  // Level 2 (84 triangles, meant for figures under 60 px) is coarse seen this close, but in the
  // same pose.
  EXPECT_GT(iou1, 0.93);
  EXPECT_GT(iou2, 0.65);
  EXPECT_LE(box1, 3);
  EXPECT_LE(box2, 3);
  // Measured: half a cycle later box 14 px (IoU 0.492), level 2 in the same pose 3 px (IoU
  // 0.706), with the learner 0.5 model; learner 0.3's 10 and 2 px. (A quarter cycle later gave
  // only 5 px with learner 0.5: its arms and legs pass the same places.)
  EXPECT_GE(box_later, 2 * box2) << "the reference pose is not different enough to tell";
  EXPECT_LT(iou_later, iou1 - 0.1) << "the reference pose is not different enough to tell";
  // Level 3 (36 triangles, for figures under 24 px) keeps head, feet and the torso (one arm
  // thins out): measured IoU 0.637 and a 7 px box here (learner 0.3: 0.636 and 10 px, the
  // thinned arm swinging forward in this pose), closer to level 0 in its own pose than level 3
  // half a cycle later is (IoU 0.430). Levels 2 and 3 change with any edit of the humanoid's shape
  // (docs/characters.md, "The procedural humanoid's hips").
  EXPECT_GT(iou3, 0.5);
  EXPECT_LE(box3, 12);
  EXPECT_GT(iou3, iou3_later + 0.03) << "level 3 does not follow the pose";
}

TEST_F(AnimatedCrowdTest, ThousandCharactersGolden) {
  CrowdInput c = grid_crowd(model_, 1000, 1.6f, 24);
  auto p = pipeline(c, 640, 360, 4);
  // One second of walking at 60 Hz, then the frame.
  for (int i = 0; i < 59; ++i) p->animation().step(1.0 / 60.0);
  p->animation().drain();
  const Camera cam = orbit_camera({0.0f, 0.9f, 0.0f}, 48.0f, 150.0f, 24.0f);
  const std::vector<uint8_t> img = one_frame(*p, cam, 1.0 / 60.0);
  const auto counts = p->last_lod_counts();
  std::printf("LOD counts %u %u %u %u\n", counts[0], counts[1], counts[2], counts[3]);
  EXPECT_GT(counts[1] + counts[2] + counts[3], 500u);
  EXPECT_TRUE(test::matches_golden("animated_crowd_1000", img, 640, 360));
}

// A crowd seen from close by and from afar: characters at every level, some outside the view.
CrowdInput near_and_far_crowd(const SynergyModel& m, int n, const Camera& cam, uint64_t seed) {
  CrowdInput c = grid_crowd(m, n, 1.0f, seed);
  std::mt19937_64 rng(seed + 1);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  const glm::vec3 ahead = glm::normalize(cam.target - cam.position);
  const glm::vec2 forward = glm::normalize(glm::vec2(ahead.x, ahead.z)), side(-forward.y, forward.x);
  for (size_t i = 0; i < c.controls.size(); ++i) {
    const float d = i < c.controls.size() / 10 ? 2.0f + 8.0f * unit(rng) : 10.0f + 90.0f * unit(rng);
    c.controls[i].position = glm::vec2(cam.position.x, cam.position.z) + d * forward + (unit(rng) - 0.5f) * d * side;
  }
  return c;
}

// The compute skinning pass against the CPU twin (anim/skinning.h) on the pass's own inputs:
// every pooled character of a 1,000-character crowd of all styles, random phases, after 20
// steps, at every level; each of its vertices skinned on the CPU with the FK pass's matrices.
// The twin skins the mesh as the GPU stores it (PackedSkinVertex: weights 16-bit, normals
// 8-bit; the quantised weights no longer sum exactly to 1, which shifts a vertex 100 m from the
// origin by up to ~3 mm in both implementations). Tolerance: float rounding, 0.1 mm at 100 m, and
// 1e-3 in the unit normal.
TEST_F(AnimatedCrowdTest, ComputeSkinningMatchesTheCpuTwin) {
  const Camera cam = orbit_camera({0.0f, 1.0f, 0.0f}, 6.0f, 30.0f, 12.0f);
  CrowdInput c = near_and_far_crowd(model_, 1000, cam, 26);
  AnimatedCrowdOptions compute;
  compute.skinning = CrowdSkinning::Compute;
  auto p = pipeline(c, 640, 360, 1, compute);
  for (int i = 0; i < 20; ++i) p->animation().step(1.0 / 60.0);
  p->animation().drain();
  one_frame(*p, cam);
  const auto pooled = p->renderer().pooled_counts(0);
  EXPECT_EQ(pooled, p->last_lod_counts()) << "the default pool has room for every visible character";
  for (uint32_t lod = 0; lod < gpu::kLodLevels; ++lod) EXPECT_GT(pooled[lod], 5u) << "level " << lod;
  const AnimatedCrowdRenderer::PooledSnapshot snap = p->renderer().pooled_snapshot();
  const GpuCrowdAnimation::Snapshot anim = p->animation().snapshot();
  ASSERT_EQ(snap.instances.size(), size_t(pooled[0] + pooled[1] + pooled[2] + pooled[3]));
  const int joints = model_.skeleton.joint_count();
  std::vector<SkinnedMesh> packed;
  for (const MeshLod& lod : p->lods()) {
    SkinnedMesh m = lod.mesh;
    for (size_t v = 0; v < m.vertex_count(); ++v) {
      const glm::vec4 w = m.weights[v];
      m.weights[v] = glm::vec4(glm::unpackUnorm2x16(glm::packUnorm2x16(glm::vec2(w.x, w.y))),
                               glm::unpackUnorm2x16(glm::packUnorm2x16(glm::vec2(w.z, w.w))));
      m.normals[v] = glm::vec3(glm::unpackSnorm4x8(glm::packSnorm4x8(glm::vec4(m.normals[v], 0.0f))));
    }
    packed.push_back(std::move(m));
  }
  double worst_position = 0.0, worst_normal = 0.0;
  size_t vertices = 0;
  std::set<uint32_t> seen;
  for (size_t i = 0; i < snap.instances.size(); ++i) {
    const gpu::PooledInstance& e = snap.instances[i];
    ASSERT_LT(e.character, c.controls.size());
    EXPECT_TRUE(seen.insert(e.character).second) << "character " << e.character << " pooled twice";
    const SkinnedMesh& mesh = packed.at(snap.lists[i] % gpu::kLodLevels);
    std::vector<glm::mat4> skin(joints, glm::mat4(1.0f));
    for (int j = 0; j < joints; ++j)
      for (int r = 0; r < 3; ++r)
        for (int col = 0; col < 4; ++col) skin[j][col][r] = anim.skins[size_t(e.character) * joints + j].rows[r][col];
    std::vector<glm::vec3> pos(mesh.vertex_count()), nrm(mesh.vertex_count());
    skin_vertices(mesh, skin, pos, nrm);
    ASSERT_LE((size_t(e.first_vertex) + mesh.vertex_count()) * gpu::kSkinnedFloats, snap.skinned.size());
    for (size_t v = 0; v < mesh.vertex_count(); ++v) {
      const float* f = &snap.skinned[(e.first_vertex + v) * gpu::kSkinnedFloats];
      worst_position = std::max(worst_position, double(glm::length(glm::vec3(f[0], f[1], f[2]) - pos[v])));
      worst_normal = std::max(worst_normal, double(glm::length(glm::normalize(glm::vec3(f[3], f[4], f[5])) - nrm[v])));
    }
    vertices += mesh.vertex_count();
  }
  std::printf("%zu pooled characters (%u/%u/%u), %zu vertices: max position error %.2e m, max normal error %.2e\n",
              snap.instances.size(), pooled[0], pooled[1], pooled[2], vertices, worst_position, worst_normal);
  EXPECT_LT(worst_position, 1e-4);
  EXPECT_LT(worst_normal, 1e-3);
}

// Compute skinning, vertex skinning, and a pool too small for the frame (the first characters
// found room; the frame is then drawn vertex-skinned throughout) draw the same image, byte for
// byte: both paths skin with the same function (precise, so that the compute and the vertex
// stage round alike; on lavapipe they do).
TEST_F(AnimatedCrowdTest, ComputeAndVertexSkinningDrawTheSameImage) {
  const Camera cam = orbit_camera({0.0f, 1.0f, 0.0f}, 6.0f, 30.0f, 12.0f);
  CrowdInput c = near_and_far_crowd(model_, 400, cam, 27);
  auto render = [&](CrowdSkinning skinning, uint32_t pool_vertices) {
    AnimatedCrowdOptions o;
    o.skinning = skinning;
    o.pool_vertices = pool_vertices;
    auto p = pipeline(c, 480, 270, 4, o);
    std::vector<uint8_t> img = settled_frame(*p, cam);
    return std::make_tuple(img, p->last_lod_counts(), p->renderer().pooled_counts(0), p->renderer().pool_capacity());
  };
  const auto [pooled_img, all, pooled, capacity] = render(CrowdSkinning::Compute, 0);
  const auto [vertex_img, all_v, pooled_v, capacity_v] = render(CrowdSkinning::Vertex, 0);
  const auto [mixed_img, all_m, pooled_m, capacity_m] = render(CrowdSkinning::Compute, 20000);
  const uint32_t visible = all[0] + all[1] + all[2] + all[3];
  std::printf("visible %u/%u/%u/%u; pool of %u vertices: %u/%u/%u/%u pooled; pool of %u: %u/%u/%u/%u pooled\n", all[0],
              all[1], all[2], all[3], capacity, pooled[0], pooled[1], pooled[2], pooled[3], capacity_m, pooled_m[0],
              pooled_m[1], pooled_m[2], pooled_m[3]);
  EXPECT_GT(visible, 100u);
  EXPECT_EQ(pooled, all);
  EXPECT_EQ(capacity_v, 0u);
  EXPECT_EQ(pooled_v, (std::array<uint32_t, gpu::kLodLevels>{}));
  EXPECT_EQ(capacity_m, 20000u);
  EXPECT_EQ(pooled_m, (std::array<uint32_t, gpu::kLodLevels>{})) << "an overflowed frame is drawn vertex-skinned";
  EXPECT_EQ(all_v, all);
  EXPECT_EQ(all_m, all);
  // Pixels that differ: none. The cull writes every list in character order (even in the
  // overflowed frame, whose pool holds the first characters), so where two figures' fragments
  // tie exactly in depth the same one wins on every path.
  const size_t pixels = pooled_img.size() / 4;
  size_t differ_v = 0, differ_m = 0;
  for (size_t i = 0; i < pixels; ++i) {
    const uint8_t* a = &pooled_img[4 * i];
    const uint8_t* b = &vertex_img[4 * i];
    const uint8_t* m = &mixed_img[4 * i];
    differ_v += !std::equal(a, a + 4, b);
    differ_m += !std::equal(b, b + 4, m);
  }
  EXPECT_EQ(differ_v, 0u) << "pixels differ between compute and vertex skinning";
  EXPECT_EQ(differ_m, 0u) << "pixels differ between vertex skinning and an overflowed frame";
}

// The small levels of detail lit per vertex (kVertexLitLevels) against the same frame lit per
// pixel throughout: the same figures in the same places (identical where no such figure is),
// and where they are, the colours agree to within the interpolation of the lighting across their
// few-pixel triangles: a mean difference under 1 level and under 1.5 % of the pixels off by more
// than 24. The near figures (levels 0 and 1) are drawn alike in both.
TEST_F(AnimatedCrowdTest, VertexLitLevelsLookLikePerPixelLighting) {
  const Camera cam = orbit_camera({0.0f, 1.0f, 0.0f}, 6.0f, 30.0f, 12.0f);
  CrowdInput c = near_and_far_crowd(model_, 400, cam, 28);
  auto render = [&](uint32_t vertex_lit_levels) {
    AnimatedCrowdOptions o;
    o.vertex_lit_levels = vertex_lit_levels;
    auto p = pipeline(c, 480, 270, 4, o);
    std::vector<uint8_t> img = settled_frame(*p, cam);
    return std::make_pair(img, p->last_lod_counts());
  };
  const auto [per_vertex, counts] = render(gpu::kVertexLitLevels);
  const auto [per_pixel, counts_p] = render(0u);
  EXPECT_EQ(counts, counts_p);
  EXPECT_GT(counts[2], 50u) << "too few small figures to compare";
  double sum = 0.0;
  size_t off = 0, changed = 0;
  for (size_t i = 0; i < per_pixel.size(); i += 4) {
    int worst = 0;
    for (int k = 0; k < 3; ++k) {
      const int d = std::abs(int(per_vertex[i + k]) - int(per_pixel[i + k]));
      worst = std::max(worst, d);
      sum += d;
    }
    off += worst > 24;
    changed += worst > 0;
  }
  const size_t pixels = per_pixel.size() / 4;
  const double mean = sum / (3.0 * double(pixels));
  std::printf("vertex-lit levels: %zu pixels changed, %zu by > 24 of %zu, mean difference %.3f levels\n", changed, off,
              pixels, mean);
  EXPECT_GT(changed, 500u) << "the option did not change the small figures' shading";
  EXPECT_LT(mean, 1.0);  // measured 0.53
  EXPECT_LT(double(off), 0.015 * double(pixels));  // measured 0.5 %
}

// A camera higher above the ground than the shadow distance (60 m) plus the figures' reach sees
// nothing the sun's map can darken: the frame is drawn without the shadow lookups (and without
// casters in the shadow map) and is the same, pixel for pixel, as the frame drawn with them.
// The narrow view puts the figures at levels 1 and 2 (per-pixel and vertex-lit shading), all
// on the ground. Lower, within the distance, the lookups stay.
TEST_F(AnimatedCrowdTest, FramesOutOfTheShadowsReachAreTheSameWithoutTheLookups) {
  CrowdInput c = grid_crowd(model_, 100, 3.0f, 31);
  const Camera high = orbit_camera({0.0f, 0.9f, 0.0f}, 90.0f, 30.0f, 50.0f, 7.0f);  // 69.8 m up
  ASSERT_GT(high.position.y, 65.0f);
  auto render = [&](bool skip, const Camera& cam, bool& in_reach, std::array<uint32_t, gpu::kLodLevels>& counts) {
    AnimatedCrowdOptions o;
    o.skip_unreached_shadows = skip;
    auto p = pipeline(c, 640, 360, 4, o);
    std::vector<uint8_t> img = settled_frame(*p, cam);
    in_reach = p->renderer().shadows_in_reach(0);
    counts = p->last_lod_counts();
    return img;
  };
  bool reach_skip = true, reach_always = false;
  std::array<uint32_t, gpu::kLodLevels> counts{}, counts_always{};
  const std::vector<uint8_t> skipped = render(true, high, reach_skip, counts);
  const std::vector<uint8_t> looked_up = render(false, high, reach_always, counts_always);
  EXPECT_FALSE(reach_skip);
  EXPECT_TRUE(reach_always);
  EXPECT_EQ(counts, counts_always);
  std::printf("levels %u/%u/%u/%u\n", counts[0], counts[1], counts[2], counts[3]);
  EXPECT_GT(counts[1], 4u) << "no per-pixel figures";
  EXPECT_GT(counts[2], 10u) << "no vertex-lit figures";
  size_t differ = 0;
  for (size_t i = 0; i < skipped.size(); ++i) differ += skipped[i] != looked_up[i];
  EXPECT_EQ(differ, 0u);

  const Camera low = orbit_camera({0.0f, 0.9f, 0.0f}, 70.0f, 30.0f, 40.0f, 8.0f);  // 45 m up
  bool reach_low = false;
  render(true, low, reach_low, counts);
  EXPECT_TRUE(reach_low);
}

// Within the shadows' reach the ground is looked up in the sun's map only where the characters'
// shadows can fall (their ground box, widened by their reach and stretched away from the sun;
// AnimatedCrowdRenderer::shadow_receivers): the rest of it, most of this wide view, is drawn
// without the lookups, and the frame is the same pixel for pixel as the one that looks up all of
// the ground within the shadow distance. A box that left out a shadow would lose it here.
TEST_F(AnimatedCrowdTest, GroundOutsideTheShadowsIsTheSameWithoutTheLookups) {
  CrowdInput c = grid_crowd(model_, 36, 1.8f, 32);
  const Camera cam = orbit_camera({0.0f, 0.9f, 0.0f}, 16.0f, 200.0f, 22.0f, 60.0f);
  SceneLook low_sun;  // 20 degrees up: shadows 5 m long, beyond the box's margin
  low_sun.sun_direction = glm::normalize(glm::vec3(-0.75f, 0.342f, -0.55f));
  auto render = [&](bool skip, bool shadows) {
    AnimatedCrowdOptions o;
    o.skip_unreached_shadows = skip;
    auto p = pipeline(c, 480, 270, 4, o);
    SceneLook look = low_sun;
    look.shadows = shadows;
    std::vector<uint8_t> img = settled_frame(*p, cam, look);
    EXPECT_TRUE(p->renderer().shadows_in_reach(0) || !shadows);
    return img;
  };
  const std::vector<uint8_t> restricted = render(true, true), everywhere = render(false, true);
  size_t differ = 0;
  for (size_t i = 0; i < restricted.size(); ++i) differ += restricted[i] != everywhere[i];
  EXPECT_EQ(differ, 0u);
  EXPECT_NE(render(true, false), restricted) << "no shadows to lose";
}

// Shadows only take light away: the same frame with and without them differs by darker pixels
// (the sun's shadows of nine characters on the ground and on each other, their contact discs),
// never by brighter ones; the characters cast enough to see.
TEST_F(AnimatedCrowdTest, ShadowsOnlyDarkenTheFrame) {
  CrowdInput c = grid_crowd(model_, 9, 1.6f, 25);
  const Camera cam = orbit_camera({0.0f, 0.9f, 0.0f}, 9.0f, 150.0f, 30.0f);
  auto render = [&](bool shadows) {
    auto p = pipeline(c, 320, 180);
    SceneLook look;
    look.shadows = shadows;
    EXPECT_FALSE(p->frame(0, 0.0, cam, look).has_value());
    std::vector<FinishedFrame> f = p->finish();
    EXPECT_EQ(f.size(), 1u);
    return std::move(f.at(0).rgba);
  };
  const std::vector<uint8_t> plain = render(false), shaded = render(true);
  int darker = 0, brighter = 0;
  for (size_t i = 0; i < plain.size(); i += 4) {
    const int a = plain[i] + plain[i + 1] + plain[i + 2], b = shaded[i] + shaded[i + 1] + shaded[i + 2];
    darker += b < a - 30;
    brighter += b > a + 3;
  }
  std::printf("shadows: %d pixels darker, %d brighter of %zu\n", darker, brighter, plain.size() / 4);
  EXPECT_GT(darker, 1500);
  EXPECT_EQ(brighter, 0);
}

}  // namespace
}  // namespace crowdsynth
