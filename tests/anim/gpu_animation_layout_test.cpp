// The GPU animation's layout builder, without Vulkan, on a small synthetic model whose every
// value is known: the DOF groups, the LUT repack, the style data, the joint tables, the bodies,
// the parameters, the initial oscillator state, the capacity rule and the errors.
#include <cmath>
#include <numbers>
#include <set>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include "anim/gpu_animation_layout.h"
#include "base/input_error.h"

namespace crowdsynth {
namespace {

constexpr uint32_t kSources = 2, kResolution = 3;

// Joints hips(root) <- spine, lfoot, rfoot. DOFs: root height, root rotation y, lfoot x,
// rfoot z (fixed at 0.25), spine y: groups in order of first use hips, lfoot, rfoot, spine.
SynergyModel synthetic_model() {
  SynergyModel m;
  m.skeleton.names = {"hips", "spine", "lfoot", "rfoot"};
  m.skeleton.parents = {-1, 0, 0, 0};
  m.skeleton.offsets = {
      {0.0f, 0.9f, 0.0f}, {0.0f, 0.3f, 0.0f}, {0.1f, -0.8f, 0.0f}, {-0.1f, -0.8f, 0.0f}};
  m.skeleton.is_end_site = {0, 0, 0, 0};
  m.dofs = {{DofKind::RootHeight, 0, 0, true, 0.0f},
            {DofKind::RootRotation, 0, 1, true, 0.0f},
            {DofKind::JointRotation, 2, 0, true, 0.0f},
            {DofKind::JointRotation, 3, 2, false, 0.25f},
            {DofKind::JointRotation, 1, 1, true, 0.0f}};
  m.sources = kSources;
  m.samples = 4;
  m.source_samples = {0.0f, 1.0f, 0.0f, -1.0f, 1.0f, 0.0f, -1.0f, 0.0f};
  m.delays.assign(4 * kSources, 0.0f);
  for (int s = 0; s < 2; ++s) {
    SynergyStyle style;
    style.name = s == 0 ? "walk" : "stroll";
    style.cycle_duration = 1.0f + 0.2f * float(s);
    style.means = {0.9f + 0.01f * float(s), 0.02f, 0.1f * float(s + 1), -0.05f};
    for (int i = 0; i < 4; ++i)
      for (uint32_t j = 0; j < kSources; ++j)
        style.weights.push_back(0.001f * float(100 * s + 10 * i + int(j) + 1));
    m.styles.push_back(style);
  }
  m.lut.resolution = kResolution;
  m.lut.amplitude = 2.0f;
  m.lut.period_factor = 1.02f;
  // Value of learned DOF i, source j, texel t: i * 1000 + j * 100 + t + 1 (never 0).
  for (int i = 0; i < 4; ++i)
    for (uint32_t j = 0; j < kSources; ++j)
      for (uint32_t t = 0; t < kResolution * kResolution; ++t)
        m.lut.data.push_back(float(i * 1000 + int(j) * 100 + int(t) + 1));
  return m;
}

struct Crowd {
  CrowdBodies bodies;
  std::vector<CharacterControl> controls;
  std::vector<float> blends, phase;
};

// Three characters in two body types (type 1 with longer bones and other inverse binds).
Crowd synthetic_crowd(const SynergyModel& m) {
  Crowd crowd;
  const std::vector<glm::mat4> identity(m.skeleton.joint_count(), glm::mat4(1.0f));
  crowd.bodies = uniform_bodies(m.skeleton, identity, 3);
  BodyType tall = crowd.bodies.types[0];
  for (glm::vec3& o : tall.skeleton.offsets) o *= 1.1f;
  for (size_t k = 0; k < tall.inverse_bind.size(); ++k)
    tall.inverse_bind[k] = glm::translate(glm::mat4(1.0f), glm::vec3(0.5f * float(k), -1.0f, 2.0f));
  tall.root_height_scale = 1.1f;
  tall.root_height_offset = 0.02f;
  crowd.bodies.types.push_back(tall);
  crowd.bodies.characters = {{0, 1.0f, 1.0f}, {1, 1.2f, 0.9f}, {1, 1.0f, 1.0f}};
  crowd.controls = {
      {{0.0f, 0.0f}, 0.0f, 1.0f}, {{2.0f, 1.0f}, 0.5f, 0.8f}, {{-3.0f, 4.0f}, 1.5f, 1.25f}};
  crowd.blends = {1.0f, 0.0f, 0.3f, 0.7f, 0.0f, 1.0f};
  crowd.phase = {0.0f, 0.25f, 0.6f};
  return crowd;
}

GpuAnimationLayout build(const SynergyModel& m, const Crowd& crowd, uint32_t frames = 2,
                         const GpuAnimationLimits& limits = {}) {
  return build_gpu_animation_layout(m, crowd.bodies, crowd.controls, crowd.blends, crowd.phase,
                                    frames, limits);
}

// The learned index of each DOF (-1 for fixed ones).
std::vector<int> learned_index(const SynergyModel& m) {
  std::vector<int> out;
  int next = 0;
  for (const DofChannel& ch : m.dofs) out.push_back(ch.learned ? next++ : -1);
  return out;
}

TEST(GpuAnimationLayout, DofGroupsCoverEveryDofOnceOnItsJoint) {
  const SynergyModel m = synthetic_model();
  const GpuAnimationLayout layout = build(m, synthetic_crowd(m));
  EXPECT_EQ(layout.groups, 4u);
  EXPECT_EQ(layout.group_of_joint, (std::vector<int>{0, 3, 1, 2}));
  ASSERT_EQ(layout.dof_slot.size(), m.dofs.size());
  std::set<uint32_t> slots;
  for (size_t d = 0; d < m.dofs.size(); ++d) {
    const DofChannel& ch = m.dofs[d];
    EXPECT_TRUE(slots.insert(layout.dof_slot[d]).second) << "DOF " << d << " shares a slot";
    EXPECT_LT(layout.dof_slot[d], layout.groups * 4);
    EXPECT_EQ(int(layout.dof_slot[d] / 4), layout.group_of_joint[ch.joint]) << d;
    EXPECT_EQ(layout.dof_slot[d] % 4, ch.kind == DofKind::RootHeight ? 3u : ch.axis) << d;
  }
  EXPECT_EQ(layout.root_joint, 0u);
  EXPECT_EQ(layout.root_height_dof, 1u);  // group 0 + 1
  EXPECT_EQ(layout.left_foot, 2u);
  EXPECT_EQ(layout.right_foot, 3u);
}

TEST(GpuAnimationLayout, RepackedLutTexelIsTheModelsMapValue) {
  const SynergyModel m = synthetic_model();
  const GpuAnimationLayout layout = build(m, synthetic_crowd(m));
  const size_t texels = kResolution * kResolution;
  ASSERT_EQ(layout.lut.size(), kSources * layout.groups * texels);
  const std::vector<int> learned = learned_index(m);
  std::vector<bool> written(layout.lut.size() * 4, false);
  for (size_t d = 0; d < m.dofs.size(); ++d) {
    if (learned[d] < 0) continue;
    const uint32_t group = layout.dof_slot[d] / 4, channel = layout.dof_slot[d] % 4;
    for (uint32_t j = 0; j < kSources; ++j)
      for (size_t t = 0; t < texels; ++t) {
        const size_t texel = (j * layout.groups + group) * texels + t;
        EXPECT_EQ(layout.lut[texel][channel],
                  m.lut.data[(size_t(learned[d]) * kSources + j) * texels + t])
            << "DOF " << d << " source " << j << " texel " << t;
        written[texel * 4 + channel] = true;
      }
  }
  // Every other channel (fixed DOFs, unused components) is zero.
  for (size_t texel = 0; texel < layout.lut.size(); ++texel)
    for (int channel = 0; channel < 4; ++channel)
      if (!written[texel * 4 + channel]) {
        EXPECT_EQ(layout.lut[texel][channel], 0.0f) << texel << "/" << channel;
      }
}

TEST(GpuAnimationLayout, StyleDataHoldsWeightsMeansFillsAndStandingRises) {
  const SynergyModel m = synthetic_model();
  const GpuAnimationLayout layout = build(m, synthetic_crowd(m));
  const size_t styles = m.styles.size(), groups = layout.groups;
  ASSERT_EQ(layout.style_data.size(), styles * groups * (kSources + 1) + styles);
  const std::vector<int> learned = learned_index(m);
  for (size_t s = 0; s < styles; ++s) {
    for (size_t d = 0; d < m.dofs.size(); ++d) {
      const size_t group = layout.dof_slot[d] / 4, channel = layout.dof_slot[d] % 4;
      const float mean =
          layout.style_data[styles * groups * kSources + s * groups + group][channel];
      EXPECT_EQ(mean, learned[d] >= 0 ? m.styles[s].means[learned[d]] : m.dofs[d].fill)
          << s << "/" << d;
      for (size_t j = 0; j < kSources; ++j) {
        const float weight = layout.style_data[(s * groups + group) * kSources + j][channel];
        EXPECT_EQ(weight, learned[d] >= 0 ? m.styles[s].weights[learned[d] * kSources + j] : 0.0f)
            << s << "/" << d;
      }
    }
    const std::vector<float> rise = standing_root_offsets(m, contact_rule(m));
    EXPECT_EQ(layout.style_data[styles * groups * (kSources + 1) + s].x, rise[s]);
  }
}

TEST(GpuAnimationLayout, JointTablesAndBodiesFollowTheBodyTypes) {
  const SynergyModel m = synthetic_model();
  const Crowd crowd = synthetic_crowd(m);
  const GpuAnimationLayout layout = build(m, crowd);
  const uint32_t joints = 4;
  ASSERT_EQ(layout.joint_info.size(), 2 * joints);
  for (uint32_t t = 0; t < 2; ++t) {
    const BodyType& type = crowd.bodies.types[t];
    for (uint32_t k = 0; k < joints; ++k) {
      const gpu::JointInfo& info = layout.joint_info[t * joints + k];
      EXPECT_EQ(glm::vec3(info.offset), type.skeleton.offsets[k]);
      EXPECT_EQ(info.rotation.x, layout.group_of_joint[k] + 1);
      EXPECT_EQ(info.rotation.w, m.skeleton.parents[k]);
      for (int r = 0; r < 3; ++r)
        for (int col = 0; col < 4; ++col)
          EXPECT_EQ(info.inverse_bind[r][col], type.inverse_bind[k][col][r]);
    }
  }
  ASSERT_EQ(layout.bodies.size(), 3u);
  for (size_t c = 0; c < 3; ++c) {
    const CharacterBody& body = crowd.bodies.characters[c];
    const BodyType& type = crowd.bodies.types[body.type];
    const gpu::CharacterBodyGpu& gpu_body = layout.bodies[c];
    EXPECT_EQ(gpu_body.joint_base, body.type * joints);
    EXPECT_EQ(gpu_body.type, body.type);
    EXPECT_EQ(gpu_body.height_scale, body.height_scale);
    EXPECT_EQ(gpu_body.width_scale, body.width_scale);
    EXPECT_EQ(gpu_body.root_scale, type.root_height_scale);
    EXPECT_EQ(gpu_body.root_offset, type.root_height_offset);
    EXPECT_EQ(gpu_body.stance_height, body_stance_height(type, body, layout.rule.stance_height));
    EXPECT_EQ(gpu_body.scaled, c == 1 ? 1u : 0u);
  }
}

TEST(GpuAnimationLayout, ParamsAndInitialStateAreTheModelsAndTheLimitCycle) {
  const SynergyModel m = synthetic_model();
  const Crowd crowd = synthetic_crowd(m);
  const GpuAnimationLayout layout = build(m, crowd);
  const gpu::AnimParams& p = layout.params;
  EXPECT_EQ(p.characters, 3u);
  EXPECT_EQ(p.sources, kSources);
  EXPECT_EQ(p.styles, 2u);
  EXPECT_EQ(p.learned, 4u);
  EXPECT_EQ(p.groups, 4u);
  EXPECT_EQ(p.joint_count, 4u);
  EXPECT_EQ(p.lut_resolution, kResolution);
  EXPECT_EQ(p.coupled, 0u);
  EXPECT_EQ(p.weighted, 0u);
  EXPECT_FLOAT_EQ(p.w0_per_hz, float(2.0 * std::numbers::pi * 1.02));
  EXPECT_EQ(p.left_foot, 2u);
  EXPECT_EQ(p.right_foot, 3u);
  EXPECT_EQ(p.root_height_dof, 1u);
  EXPECT_EQ(p.stance_height, layout.rule.stance_height);
  ASSERT_EQ(layout.initial_state.size(), 2 * 3 * kSources);
  for (size_t c = 0; c < 3; ++c) {
    const double w0 = 2.0 * std::numbers::pi * crowd.controls[c].cadence_hz * 1.02;
    const double theta = 2.0 * std::numbers::pi * crowd.phase[c];
    for (size_t j = 0; j < kSources; ++j) {
      EXPECT_NEAR(layout.initial_state[c * kSources + j], 2.0 * std::cos(theta), 1e-5) << c;
      EXPECT_NEAR(layout.initial_state[3 * kSources + c * kSources + j],
                  -2.0 * w0 * std::sin(theta), 1e-4)
          << c;
    }
  }
}

TEST(GpuAnimationLayout, CapacityRuleAdmitsExactlyMaxCharacters) {
  const SynergyModel m = synthetic_model();
  Crowd crowd = synthetic_crowd(m);
  const GpuAnimationSizes sz = gpu_animation_sizes(m);
  EXPECT_EQ(sz.skins, 4 * sizeof(gpu::SkinMatrix));
  EXPECT_EQ(sz.dofs, 4 * sizeof(glm::vec4));
  EXPECT_EQ(sz.state, 2 * kSources * sizeof(float));
  // A storage range of 3 characters' skin matrices admits 3, not 4.
  GpuAnimationLimits limits;
  limits.max_storage_buffer_range = 3 * sz.skins + sz.skins / 2;
  EXPECT_EQ(gpu_animation_max_characters(m, 2, limits), 3u);
  EXPECT_NO_THROW(build(m, crowd, 2, limits));
  crowd.controls.push_back(crowd.controls[0]);
  crowd.phase.push_back(0.0f);
  crowd.blends.insert(crowd.blends.end(), {1.0f, 0.0f});
  crowd.bodies.characters.push_back({0, 1.0f, 1.0f});
  EXPECT_NO_THROW(build(m, crowd));
  try {
    build(m, crowd, 2, limits);
    FAIL() << "4 characters passed a storage range of 3";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("4 characters need"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("at most 3 characters"), std::string::npos) << e.what();
  }
  // Device memory: 3/4 of the heap holds exactly 3 characters' buffers.
  GpuAnimationLimits memory;
  memory.device_local_bytes = 4 * gpu_animation_bytes_per_character(m, 2);
  EXPECT_EQ(gpu_animation_max_characters(m, 2, memory), 3u);
  EXPECT_THROW(build(m, crowd, 2, memory), InputError);
}

// Runs `mutate` on a fresh model and crowd and expects the builder to throw E naming `what`.
template <typename E, typename Mutate>
void expect_error(const std::string& what, Mutate mutate, const GpuAnimationLimits& limits = {}) {
  SynergyModel m = synthetic_model();
  Crowd crowd = synthetic_crowd(m);
  uint32_t frames = 2;
  mutate(m, crowd, frames);
  try {
    build(m, crowd, frames, limits);
    ADD_FAILURE() << "no error for: " << what;
  } catch (const E& e) {
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

TEST(GpuAnimationLayout, BadInputsThrowNamingTheProblem) {
  using M = SynergyModel;
  using Invalid = std::invalid_argument;
  expect_error<Invalid>("no baked lookup table",
                        [](M& m, Crowd&, uint32_t&) { m.lut.resolution = 0; });
  expect_error<Invalid>("at least one character", [](M&, Crowd& c, uint32_t&) {
    c.controls.clear();
    c.phase.clear();
    c.blends.clear();
    c.bodies.characters.clear();
  });
  expect_error<Invalid>("one phase per character",
                        [](M&, Crowd& c, uint32_t&) { c.phase.pop_back(); });
  expect_error<Invalid>("one weight per character and style",
                        [](M&, Crowd& c, uint32_t&) { c.blends.pop_back(); });
  expect_error<Invalid>("cadence must be > 0",
                        [](M&, Crowd& c, uint32_t&) { c.controls[1].cadence_hz = 0.0f; });
  expect_error<Invalid>("frames_in_flight", [](M&, Crowd&, uint32_t& frames) { frames = 0; });
  expect_error<Invalid>("GPU animation limits",
                        [](M& m, Crowd&, uint32_t&) { m.sources = gpu::kAnimMaxSources + 1; });
  expect_error<Invalid>("parents first", [](M& m, Crowd& c, uint32_t&) {
    m.skeleton.parents = {-1, 2, 0, 0};
    for (BodyType& type : c.bodies.types) type.skeleton.parents = m.skeleton.parents;
  });
  expect_error<Invalid>("DOF 2 names a joint or axis out of range",
                        [](M& m, Crowd&, uint32_t&) { m.dofs[2].axis = 3; });
  expect_error<Invalid>("must be on the root joint", [](M& m, Crowd&, uint32_t&) {
    m.dofs[0].joint = 1;
    m.dofs[1].joint = 1;
  });
  expect_error<Invalid>("character 2 has a bad type",
                        [](M&, Crowd& c, uint32_t&) { c.bodies.characters[2].type = 5; });
  GpuAnimationLimits small_uniform;
  small_uniform.max_uniform_buffer_range = 16 * 16;  // under the style data's 2 x 4 x 3 + 2 vec4s
  expect_error<Invalid>(
      "style data (2 styles x 4 DOF groups)", [](M&, Crowd&, uint32_t&) {}, small_uniform);
  GpuAnimationLimits one_table;
  one_table.max_uniform_buffer_range =
      480;  // the style data (416 bytes) and one joint table (320) fit
  expect_error<InputError>(
      "2 body types of 4 joints exceed the GPU animation's joint table (at most 1 types)",
      [](M&, Crowd&, uint32_t&) {}, one_table);
}

}  // namespace
}  // namespace crowdsynth
