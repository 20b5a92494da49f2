// The GPU crowd animation against its CPU twin (CpuCrowdAnimation) on the same input: 1,000
// characters with random phases, cadences, positions, headings and blends of several styles.
// Every pass is compared (oscillator state, DOFs, skin matrices, feedback), uncoupled and over a
// neighbour graph, and the whole pipeline over 300 steps with changing controls (no drift).
//
// Tolerances (float32 on both sides; the GPU sums the style blend in another order, uses
// quaternion FK instead of 4x4 matrices, and its sin/cos/atan differ from libm by a few ulp).
// Measured on lavapipe: at most 6e-6 for y and y'/w0, 4e-6 rad for DOFs, 5e-6 for skin matrix
// entries, 8e-6 m for translations, 3e-6 m for feet, 1e-6 cycles for the phase. The bounds are
// about 10x that: 5e-5 (state, DOFs in rad, matrix entries, metres), 1e-5 cycles. The 300-step
// test allows 3x: the oscillators are contracting, so rounding differences do not grow.
#include <algorithm>
#include <cstdio>
#include <cmath>
#include <random>

#include <limits>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include "anim/crowd_animation.h"
#include "anim/humanoid_mesh.h"
#include "base/input_error.h"
#include "gpu/gpu_crowd_animation.h"
#include "io/model_file.h"
#include "support/gpu/vk_test_context.h"
#include "support/test_data.h"

namespace crowdsynth {
namespace {

struct Crowd {
  std::vector<CharacterControl> controls;
  std::vector<float> blends, phase;
};

Crowd random_crowd(const SynergyModel& m, int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  Crowd c;
  const size_t styles = m.styles.size();
  for (int i = 0; i < n; ++i) {
    const float x = (unit(rng) - 0.5f) * 40.0f;
    const float z = (unit(rng) - 0.5f) * 40.0f;
    const float heading = (unit(rng) - 0.5f) * 6.28f;
    const int style = static_cast<int>(unit(rng) * styles) % styles;
    const float cadence = (0.8f + 0.4f * unit(rng)) / m.styles[style].cycle_duration;
    c.controls.push_back({{x, z}, heading, cadence});
    c.phase.push_back(unit(rng));
    // One, two or three styles with random weights.
    const int k = 1 + static_cast<int>(unit(rng) * 3.0f) % 3;
    std::vector<float> row(styles, 0.0f);
    for (int j = 0; j < k; ++j) row[(style + j * 2) % styles] += 0.2f + unit(rng);
    c.blends.insert(c.blends.end(), row.begin(), row.end());
  }
  return c;
}

class GpuCrowdAnimationTest : public test::VkTest {
 protected:
  void SetUp() override {
    VkTest::SetUp();
    model_ = load_model(test::source_dir() / "assets" / "default_model.csm");
    inverse_bind_ = make_humanoid_mesh(model_.skeleton).inverse_bind;
  }
  SynergyModel model_;
  std::vector<glm::mat4> inverse_bind_;
};

struct Errors {
  double y = 0, ydot = 0, dofs = 0, skin_rot = 0, skin_pos = 0, feet = 0, phase = 0;
  int contacts_differ = 0;
};

Errors compare(const CpuCrowdAnimation& cpu, const GpuCrowdAnimation::Snapshot& gpu,
               std::span<const CharacterFeedback> gpu_feedback, std::span<const CharacterFeedback> cpu_feedback) {
  Errors e;
  const auto& st = cpu.drive().state();
  for (size_t i = 0; i < st.y.size(); ++i) {
    e.y = std::max(e.y, double(std::abs(st.y[i] - gpu.y[i])));
    e.ydot = std::max(e.ydot, double(std::abs(st.ydot[i] - gpu.ydot[i])) / st.w0[i / st.sources]);
  }
  for (size_t i = 0; i < cpu.dofs().size(); ++i)
    e.dofs = std::max(e.dofs, double(std::abs(cpu.dofs()[i] - gpu.dofs[i])));
  for (size_t i = 0; i < cpu.skin_matrices().size(); ++i)
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 4; ++k) {
        const double d = std::abs(cpu.skin_matrices()[i].rows[r][k] - gpu.skins[i].rows[r][k]);
        (k == 3 ? e.skin_pos : e.skin_rot) = std::max(k == 3 ? e.skin_pos : e.skin_rot, d);
      }
  for (size_t c = 0; c < cpu_feedback.size(); ++c) {
    e.feet = std::max({e.feet, double(glm::distance(cpu_feedback[c].left_foot, gpu_feedback[c].left_foot)),
                       double(glm::distance(cpu_feedback[c].right_foot, gpu_feedback[c].right_foot)),
                       double(glm::distance(cpu_feedback[c].left_drawn, gpu_feedback[c].left_drawn)),
                       double(glm::distance(cpu_feedback[c].right_drawn, gpu_feedback[c].right_drawn))});
    double dp = std::abs(cpu_feedback[c].phase - gpu_feedback[c].phase);
    e.phase = std::max(e.phase, std::min(dp, 1.0 - dp));
    // A foot exactly at the stance height may round either way; count, do not fail on, those.
    e.contacts_differ += cpu_feedback[c].contacts != gpu_feedback[c].contacts;
  }
  return e;
}

void expect_within(const Errors& e, double scale, int characters) {
  std::printf("max |GPU - CPU|: y %.2e  y'/w0 %.2e  dofs %.2e rad  skin rot %.2e  skin pos %.2e m  feet %.2e m  "
              "phase %.2e  contact bits differ %d/%d\n",
              e.y, e.ydot, e.dofs, e.skin_rot, e.skin_pos, e.feet, e.phase, e.contacts_differ, characters);
  EXPECT_LT(e.y, 5e-5 * scale);
  EXPECT_LT(e.ydot, 5e-5 * scale);
  EXPECT_LT(e.dofs, 5e-5 * scale);
  EXPECT_LT(e.skin_rot, 5e-5 * scale);
  EXPECT_LT(e.skin_pos, 5e-5 * scale);
  EXPECT_LT(e.feet, 5e-5 * scale);
  EXPECT_LT(e.phase, 1e-5 * scale);
  EXPECT_LE(e.contacts_differ, characters / 100) << "stance bits may differ only at the threshold";
}

TEST_F(GpuCrowdAnimationTest, EveryPassMatchesTheCpuTwinUncoupled) {
  const Crowd crowd = random_crowd(model_, 1000, 11);
  CpuCrowdAnimation cpu(model_, inverse_bind_, crowd.controls, crowd.blends, crowd.phase);
  GpuCrowdAnimation gpu(ctx(), model_, inverse_bind_, crowd.controls, crowd.blends, crowd.phase);
  // Pose at t = 0 (no substep), then steps of a 60 Hz frame and an odd length.
  {
    const Errors e = compare(cpu, gpu.snapshot(), gpu.feedback(), cpu.feedback());
    expect_within(e, 1.0, 1000);
  }
  for (double dt : {1.0 / 60.0, 1.0 / 60.0, 0.037, 1.0 / 30.0}) {
    cpu.step(dt);
    gpu.step(dt);
  }
  gpu.drain();
  EXPECT_EQ(gpu.substeps(), cpu.drive().state().substeps);
  const Errors e = compare(cpu, gpu.snapshot(), gpu.feedback(), cpu.feedback());
  expect_within(e, 1.0, 1000);
  RecordProperty("max_dof_error_rad", std::to_string(e.dofs));
}

// Several body types and sizes (anim/crowd_bodies.h): a second type with other bone lengths, a
// rotated binding and a root height map, and per-character height/width scales; every pass,
// the skin matrices and the feedback (which the sizes scale) still match the CPU twin.
TEST_F(GpuCrowdAnimationTest, BodyTypesAndSizesMatchTheCpuTwin) {
  const Crowd crowd = random_crowd(model_, 500, 12);
  CrowdBodies bodies = uniform_bodies(model_.skeleton, inverse_bind_, crowd.controls.size());
  BodyType other = bodies.types[0];
  for (glm::vec3& o : other.skeleton.offsets) o *= 0.7f;
  const glm::mat4 turn = glm::rotate(glm::mat4(1.0f), 0.6f, glm::normalize(glm::vec3(1, 2, 0.5f)));
  for (glm::mat4& ib : other.inverse_bind) ib = turn * ib;
  other.root_height_scale = 0.7f;
  other.root_height_offset = 0.05f;
  bodies.types.push_back(other);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  int scaled = 0;
  for (CharacterBody& b : bodies.characters) {
    b.type = unit(rng) < 0.5f ? 1u : 0u;
    if (unit(rng) < 0.7f) {
      b.height_scale = 0.8f + 0.4f * unit(rng);
      b.width_scale = 0.85f + 0.3f * unit(rng);
      ++scaled;
    }
  }
  CpuCrowdAnimation cpu(model_, bodies, crowd.controls, crowd.blends, crowd.phase);
  GpuCrowdAnimation gpu(ctx(), model_, bodies, crowd.controls, crowd.blends, crowd.phase);
  for (double dt : {1.0 / 60.0, 0.037, 1.0 / 30.0}) {
    cpu.step(dt);
    gpu.step(dt);
  }
  gpu.drain();
  expect_within(compare(cpu, gpu.snapshot(), gpu.feedback(), cpu.feedback()), 1.0, 500);
  // The sizes reach the feedback: a scaled character's feet are its unscaled twin's, scaled.
  EXPECT_GT(scaled, 300);
  CrowdBodies plain = bodies;
  for (CharacterBody& b : plain.characters) b.height_scale = b.width_scale = 1.0f;
  CpuCrowdAnimation unscaled(model_, plain, crowd.controls, crowd.blends, crowd.phase);
  for (double dt : {1.0 / 60.0, 0.037, 1.0 / 30.0}) unscaled.step(dt);
  for (size_t c = 0; c < bodies.characters.size(); ++c) {
    const CharacterBody& b = bodies.characters[c];
    const glm::vec3 expect = unscaled.feedback()[c].left_foot * glm::vec3(b.height_scale * b.width_scale,
                                                                          b.height_scale, b.height_scale);
    EXPECT_LT(glm::distance(gpu.feedback()[c].left_foot, expect), 1e-4f) << c;
  }
}

// Plants every foot of `crowd` on a target within 3 cm (each axis) of where `probe`'s model puts
// its ankle (world x, z), with the (weight, clearance) that `pick()` gives; the targets go to
// `target` (per foot, per character).
template <class Pick>
void plant_near_the_ankles(const CpuCrowdAnimation& probe, Crowd& crowd, std::mt19937_64& rng,
                           std::vector<glm::vec2> (&target)[2], Pick&& pick) {
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  for (size_t c = 0; c < crowd.controls.size(); ++c) {
    CharacterControl& ctl = crowd.controls[c];
    const glm::vec3 feet[2] = {probe.feedback()[c].left_foot, probe.feedback()[c].right_foot};
    const float cs = std::cos(ctl.heading), sn = std::sin(ctl.heading);
    for (int f = 0; f < 2; ++f) {
      const glm::vec2 world = ctl.position + glm::vec2(cs * feet[f].x + sn * feet[f].z, -sn * feet[f].x + cs * feet[f].z);
      const glm::vec2 t = world + 0.06f * glm::vec2(unit(rng) - 0.5f, unit(rng) - 0.5f);
      target[f].push_back(t);
      const auto [weight, clear] = pick();
      ctl.plant[f] = FootPlant{t, weight, clear};
    }
  }
}

// Foot plants (CharacterControl::plant: the legs' two-bone IK) on characters of several sizes:
// the GPU pose matches the CPU twin's, and a plant of weight 1 within reach puts the drawn ankle
// on its target (the CPU's, which the GPU matches), keeping the model's ankle height.
TEST_F(GpuCrowdAnimationTest, FootPlantsMatchTheCpuTwinAndHoldTheAnkle) {
  Crowd crowd = random_crowd(model_, 600, 13);
  CrowdBodies bodies = uniform_bodies(model_.skeleton, inverse_bind_, crowd.controls.size());
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  for (CharacterBody& b : bodies.characters)
    if (unit(rng) < 0.5f) {
      b.height_scale = 0.8f + 0.4f * unit(rng);
      b.width_scale = 0.85f + 0.3f * unit(rng);
    }
  // Targets within 3 cm (each axis) of where the model puts each ankle (world x, z).
  CpuCrowdAnimation probe(model_, bodies, crowd.controls, crowd.blends, crowd.phase);
  std::vector<glm::vec2> target[2];
  plant_near_the_ankles(probe, crowd, rng, target, [&] {
    const float pick = unit(rng);
    return std::make_pair(pick < 0.5f ? 1.0f : pick < 0.8f ? unit(rng) : 0.0f, 0.0f);
  });
  CpuCrowdAnimation cpu(model_, bodies, crowd.controls, crowd.blends, crowd.phase);
  GpuCrowdAnimation gpu(ctx(), model_, bodies, crowd.controls, crowd.blends, crowd.phase);
  // 3x the bounds: the IK's knee angle follows the hip-target distance with gain 1 / sin(knee
  // angle), so on a nearly straight stance leg the twins' 8e-6 m FK difference (quaternions
  // against matrices) becomes up to 1e-4 in the leg's skin matrices (measured at t = 0: 2.6e-5
  // rotation, 1.7e-5 m translation, 5.8e-6 m feet; after two steps 6.9e-5, 4.6e-5 m, 1.1e-5 m;
  // with targets within 8 cm, 9.9e-5, 6.5e-5 m, 1.4e-5 m); under a tenth of a millimetre.
  expect_within(compare(cpu, gpu.snapshot(), gpu.feedback(), cpu.feedback()), 3.0, 600);
  // Held: the drawn ankle of a weight-1 plant on its target, in the heading frame.
  int held = 0, full = 0;
  double worst_height = 0.0;
  for (size_t c = 0; c < crowd.controls.size(); ++c) {
    const CharacterControl& ctl = crowd.controls[c];
    const float cs = std::cos(ctl.heading), sn = std::sin(ctl.heading);
    const CharacterFeedback& fb = cpu.feedback()[c];
    const CharacterFeedback& model_fb = probe.feedback()[c];
    const glm::vec2 drawn[2] = {fb.left_drawn, fb.right_drawn};
    const glm::vec2 model_xz[2] = {glm::vec2(model_fb.left_foot.x, model_fb.left_foot.z),
                                   glm::vec2(model_fb.right_foot.x, model_fb.right_foot.z)};
    for (int f = 0; f < 2; ++f) {
      const glm::vec2 d = target[f][c] - ctl.position;
      const glm::vec2 local(cs * d.x - sn * d.y, sn * d.x + cs * d.y);
      if (ctl.plant[f].weight == 1.0f) {
        ++full;
        held += glm::distance(drawn[f], local) < 1e-4f;
      } else if (ctl.plant[f].weight == 0.0f) {
        EXPECT_LT(glm::distance(drawn[f], model_xz[f]), 1e-5f) << "no plant, the model's ankle (up to the size's rounding)";
      }
    }
    // The model's ankles (the feedback the locomotion reads) are those without plants.
    worst_height = std::max(worst_height, double(glm::distance(fb.left_foot, model_fb.left_foot)));
  }
  EXPECT_GT(full, 250);
  EXPECT_GE(held, full * 95 / 100) << "weight-1 plants within 8 cm of the ankle are within the leg's reach";
  EXPECT_LT(worst_height, 1e-6);
  for (double dt : {1.0 / 60.0, 0.037}) {
    cpu.step(dt);
    gpu.step(dt);
  }
  gpu.drain();
  expect_within(compare(cpu, gpu.snapshot(), gpu.feedback(), cpu.feedback()), 3.0, 600);
}

// A foot being let go (crowd/foot_locomotion.cpp): its plant fading (weight in (0, 1)) while its
// swing clearance comes in (clear in (0, 1]), both at once. The GPU pose matches the CPU twin's
// (the swing clearance's bounds, below), and no foot ends lower than with the same plant alone.
TEST_F(GpuCrowdAnimationTest, PlantsBeingLetGoAndClearedMatchTheCpuTwin) {
  Crowd crowd = random_crowd(model_, 600, 29);
  const CrowdBodies bodies = uniform_bodies(model_.skeleton, inverse_bind_, crowd.controls.size());
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  CpuCrowdAnimation probe(model_, bodies, crowd.controls, crowd.blends, crowd.phase);
  std::vector<glm::vec2> target[2];
  plant_near_the_ankles(probe, crowd, rng, target,
                        [&] { return std::make_pair(0.05f + 0.9f * unit(rng), 0.1f + 0.9f * unit(rng)); });
  Crowd held = crowd;
  for (CharacterControl& ctl : held.controls)
    for (FootPlant& p : ctl.plant) p.clear = 0.0f;
  CpuCrowdAnimation cpu(model_, bodies, crowd.controls, crowd.blends, crowd.phase);
  CpuCrowdAnimation plant_only(model_, bodies, held.controls, held.blends, held.phase);
  GpuCrowdAnimation gpu(ctx(), model_, bodies, crowd.controls, crowd.blends, crowd.phase);
  expect_within(compare(cpu, gpu.snapshot(), gpu.feedback(), cpu.feedback()), 12.0, 600);
  const size_t joints = size_t(model_.skeleton.joint_count());
  int raised = 0;
  for (size_t c = 0; c < crowd.controls.size(); ++c)
    for (int f = 0; f < 2; ++f) {
      const int ankle = leg_or_none(model_.skeleton, f).ankle;
      const glm::vec4 bind(glm::vec3(glm::inverse(inverse_bind_[size_t(ankle)])[3]), 1.0f);
      const float y = glm::dot(cpu.skin_matrices()[c * joints + size_t(ankle)].rows[1], bind);
      const float y0 = glm::dot(plant_only.skin_matrices()[c * joints + size_t(ankle)].rows[1], bind);
      EXPECT_GE(y, y0 - 1e-5f) << "character " << c << " foot " << f;
      raised += y > y0 + 1e-3f;
    }
  EXPECT_GT(raised, 100) << "the clearance lifts feet whose plant is fading";
  for (double dt : {1.0 / 60.0, 0.037}) {
    cpu.step(dt);
    gpu.step(dt);
  }
  gpu.drain();
  expect_within(compare(cpu, gpu.snapshot(), gpu.feedback(), cpu.feedback()), 12.0, 600);
}

// The swing clearance (CharacterControl::plant's `clear`) on the GPU and its CPU twin
// (anim/leg_ik.h: clear_foot): 600 characters, half resized, every foot unplanted with clearance 0,
// a part or 1; the passes agree, a foot with clearance 0 is the model's, a fully cleared foot
// whose toe tip the model put below the clearance is lifted to it (or turned by the most it may),
// and a fully cleared ankle ends at least the clearance above its planted height.
TEST_F(GpuCrowdAnimationTest, SwingClearanceMatchesTheCpuTwinAndLiftsTheToe) {
  Crowd crowd = random_crowd(model_, 600, 17);
  CrowdBodies bodies = uniform_bodies(model_.skeleton, inverse_bind_, crowd.controls.size());
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  for (size_t c = 0; c < bodies.characters.size(); c += 2) {
    bodies.characters[c].height_scale = 0.8f + 0.4f * unit(rng);
    bodies.characters[c].width_scale = 0.85f + 0.3f * unit(rng);
  }
  CpuCrowdAnimation probe(model_, bodies, crowd.controls, crowd.blends, crowd.phase);
  for (CharacterControl& ctl : crowd.controls)
    for (FootPlant& p : ctl.plant) {
      const float pick = unit(rng);
      p = FootPlant{glm::vec2(0.0f), 0.0f, pick < 0.5f ? 1.0f : pick < 0.8f ? unit(rng) : 0.0f};
    }
  CpuCrowdAnimation cpu(model_, bodies, crowd.controls, crowd.blends, crowd.phase);
  GpuCrowdAnimation gpu(ctx(), model_, bodies, crowd.controls, crowd.blends, crowd.phase);
  // 12x the bounds: near the highest point a toe can be turned to, the turn's gain on the wanted
  // height is 1 / (r sin(top - turn)), and the leg's lift has the IK's 1 / sin(knee angle) gain,
  // so the twins' 1e-5 m FK difference becomes up to 4.4e-4 in the feet's skin matrices (measured
  // at t = 0: 4.4e-4 rotation, 3.1e-4 m translation; after two steps 3.0e-4, 2.0e-4 m; the toe turn
  // alone 3.4e-4, 2.4e-4 m); a third of a millimetre.
  expect_within(compare(cpu, gpu.snapshot(), gpu.feedback(), cpu.feedback()), 12.0, 600);
  // The toe tips (world) from the skin matrices of the unscaled characters: skin * bind position.
  const ContactRule rule = contact_rule(model_);
  const size_t joints = size_t(model_.skeleton.joint_count());
  int low = 0, lifted = 0, untouched = 0, zero = 0, ankles = 0;
  for (size_t c = 1; c < crowd.controls.size(); c += 2) {
    for (int f = 0; f < 2; ++f) {
      const ToePoints toe = toe_points(model_.skeleton, leg_or_none(model_.skeleton, f));
      ASSERT_GE(toe.tip, 0);
      const glm::vec4 bind(glm::vec3(glm::inverse(inverse_bind_[size_t(toe.tip)])[3]), 1.0f);
      auto tip_y = [&](const CpuCrowdAnimation& a) {
        const gpu::SkinMatrix& m = a.skin_matrices()[c * joints + size_t(toe.tip)];
        return glm::dot(m.rows[1], bind);
      };
      const float floor = rule.ankle_height + model_.skeleton.offsets[size_t(toe.ball)].y +
                          model_.skeleton.offsets[size_t(toe.tip)].y;
      const float before = tip_y(probe), after = tip_y(cpu);
      const float clear = crowd.controls[c].plant[f].clear;
      if (clear == 0.0f) {
        ++zero;
        untouched += std::fabs(after - before) < 1e-6f;
      } else if (clear == 1.0f && before < floor + kSwingClearance - 0.005f) {
        ++low;
        lifted += after >= floor + kSwingClearance - 1e-3f || after > before + 0.02f;
      }
      EXPECT_GE(after, before - 1e-5f) << "character " << c << " foot " << f;
      if (clear == 1.0f) {  // the ankle: at least the clearance above a planted ankle's height
        const int ankle = leg_or_none(model_.skeleton, f).ankle;
        const glm::vec4 ankle_bind(glm::vec3(glm::inverse(inverse_bind_[size_t(ankle)])[3]), 1.0f);
        const float y = glm::dot(cpu.skin_matrices()[c * joints + size_t(ankle)].rows[1], ankle_bind);
        EXPECT_GE(y, rule.ankle_height + kSwingClearance - 1e-4f) << "character " << c << " foot " << f;
        ++ankles;
      }
    }
  }
  EXPECT_EQ(untouched, zero);
  EXPECT_GT(ankles, 100);
  EXPECT_GT(low, 20);
  EXPECT_GE(lifted, low * 95 / 100);
  for (double dt : {1.0 / 60.0, 0.037}) {
    cpu.step(dt);
    gpu.step(dt);
  }
  gpu.drain();
  expect_within(compare(cpu, gpu.snapshot(), gpu.feedback(), cpu.feedback()), 12.0, 600);
}

// Ground contact (anim/leg_ik.h: clear_foot) on a body type with a heel and a toe at its sole's
// ends (as anim/retarget.h fits a mesh's): on the GPU and its CPU twin, every foot of that type,
// planted, being let go or free, has its toe and heel lifted out of the floor (y = 0) wherever
// the model put them lower; a type without them (the bare canonical one) is left as the model
// poses it.
TEST_F(GpuCrowdAnimationTest, GroundContactKeepsSoleToePointsOutOfTheFloor) {
  Crowd crowd = random_crowd(model_, 600, 19);
  CrowdBodies bodies = uniform_bodies(model_.skeleton, inverse_bind_, crowd.controls.size());
  const ContactRule rule = contact_rule(model_);
  const ToePoints toes[2] = {toe_points(model_.skeleton, leg_or_none(model_.skeleton, 0)),
                             toe_points(model_.skeleton, leg_or_none(model_.skeleton, 1))};
  ASSERT_GE(toes[0].tip, 0);
  BodyType sole_tip = bodies.types[0];
  for (int f = 0; f < 2; ++f)  // the toe on the sole, 3 mm up when the foot stands flat, 17 cm ahead of the ball
    sole_tip.toe[size_t(f)] =
        glm::vec2(0.003f - rule.ankle_height - sole_tip.skeleton.offsets[size_t(toes[f].ball)].y, 0.17f);
  for (glm::vec2& heel : sole_tip.heel) heel = glm::vec2(0.003f - rule.ankle_height, -0.09f);  // 3 mm up, 9 cm back
  // The model's pose: every character a humanoid, no plants (the ground contact leaves it alone).
  CpuCrowdAnimation probe(model_, bodies, crowd.controls, crowd.blends, crowd.phase);
  bodies.types.push_back(sole_tip);
  for (size_t c = 1; c < bodies.characters.size(); c += 2) bodies.characters[c].type = 1;
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  for (size_t c = 0; c < crowd.controls.size(); ++c) {
    CharacterControl& ctl = crowd.controls[c];
    const glm::vec3 feet[2] = {probe.feedback()[c].left_foot, probe.feedback()[c].right_foot};
    const float cs = std::cos(ctl.heading), sn = std::sin(ctl.heading);
    for (int f = 0; f < 2; ++f) {  // planted where the model puts the ankle, being let go, or free
      const glm::vec2 at = ctl.position + glm::vec2(cs * feet[f].x + sn * feet[f].z, -sn * feet[f].x + cs * feet[f].z);
      const float pick = unit(rng);
      ctl.plant[f] = pick < 0.6f ? FootPlant{at, pick < 0.3f ? 1.0f : unit(rng)} : FootPlant{};
    }
  }
  CpuCrowdAnimation cpu(model_, bodies, crowd.controls, crowd.blends, crowd.phase);
  GpuCrowdAnimation gpu(ctx(), model_, bodies, crowd.controls, crowd.blends, crowd.phase);
  expect_within(compare(cpu, gpu.snapshot(), gpu.feedback(), cpu.feedback()), 3.0, 600);
  const size_t joints = size_t(model_.skeleton.joint_count());
  int low = 0, heels_low = 0, humanoid_low = 0, humanoid_kept = 0;
  for (size_t c = 0; c < crowd.controls.size(); ++c)
    for (int f = 0; f < 2; ++f) {
      // A point in a joint's rest frame: its world height is the joint's skin matrix (world times
      // inverse bind) applied to its bind position; before is the model's pose (probe).
      auto height = [&](const CpuCrowdAnimation& a, int joint, glm::vec3 offset) {
        const glm::vec4 p = glm::inverse(inverse_bind_[size_t(joint)]) * glm::vec4(offset, 1.0f);
        return glm::dot(a.skin_matrices()[c * joints + size_t(joint)].rows[1], p);
      };
      const BodyType& type = bodies.types[bodies.characters[c].type];
      if (bodies.characters[c].type == 1) {
        const glm::vec3 toe(0.0f, sole_tip.toe[size_t(f)]);
        const float before = height(probe, toes[f].ball, toe), after = height(cpu, toes[f].ball, toe);
        low += before < -0.01f;
        EXPECT_GE(after, -1e-4f) << "character " << c << " foot " << f;
        // The heel: the ankle's world matrix (skin times bind) applied to its offset.
        const int ankle = leg_or_none(model_.skeleton, f).ankle;
        const glm::vec2 h = sole_tip.heel[size_t(f)];
        const glm::vec4 heel_in_ankle = glm::inverse(inverse_bind_[size_t(ankle)]) * glm::vec4(0.0f, h.x, h.y, 1.0f);
        const float heel_before = glm::dot(probe.skin_matrices()[c * joints + size_t(ankle)].rows[1], heel_in_ankle);
        const float heel_after = glm::dot(cpu.skin_matrices()[c * joints + size_t(ankle)].rows[1], heel_in_ankle);
        heels_low += heel_before < -0.01f;
        EXPECT_GE(heel_after, -1e-4f) << "heel, character " << c << " foot " << f;
      } else {
        const glm::vec3 tip = type.skeleton.offsets[size_t(toes[f].tip)];
        const float before = height(probe, toes[f].ball, tip), after = height(cpu, toes[f].ball, tip);
        if (crowd.controls[c].plant[f].weight == 0.0f &&
            before < rule.ankle_height + type.skeleton.offsets[size_t(toes[f].ball)].y + tip.y) {
          // A free foot of the bare type whose tip is below its height when the foot stands flat:
          // no sole ends, so the model's pose.
          ++humanoid_low;
          humanoid_kept += std::fabs(after - before) < 1e-5f;
        }
      }
    }
  std::printf("sole toes below the floor before: %d, heels %d; free bare-type tips below their flat height %d, "
              "kept %d\n",
              low, heels_low, humanoid_low, humanoid_kept);
  EXPECT_GT(low, 20);
  EXPECT_GT(heels_low, 20);
  EXPECT_GT(humanoid_low, 20);
  EXPECT_EQ(humanoid_kept, humanoid_low);
  for (double dt : {1.0 / 60.0, 0.037}) {
    cpu.step(dt);
    gpu.step(dt);
  }
  gpu.drain();
  expect_within(compare(cpu, gpu.snapshot(), gpu.feedback(), cpu.feedback()), 3.0, 600);
}

// One body type with heels, the humanoid as scenes and the renderer wear it (crowd_bodies.h:
// mesh_body_type, its toe tips and heels fitted to its shoes): the FK pass takes its joint table
// and heels as constants, so GPU and CPU agree, and every tip and heel is out of the floor.
TEST_F(GpuCrowdAnimationTest, OneBodyTypeWithHeelsMatchesTheCpuTwin) {
  const Crowd crowd = random_crowd(model_, 300, 23);
  const CrowdBodies bodies = uniform_bodies(mesh_body_type(model_.skeleton, make_humanoid_mesh(model_.skeleton)),
                                            crowd.controls.size());
  for (const glm::vec2& heel : bodies.types[0].heel) EXPECT_LT(heel.x, -0.05f);  // on the shoe's sole
  CpuCrowdAnimation cpu(model_, bodies, crowd.controls, crowd.blends, crowd.phase);
  GpuCrowdAnimation gpu(ctx(), model_, bodies, crowd.controls, crowd.blends, crowd.phase);
  expect_within(compare(cpu, gpu.snapshot(), gpu.feedback(), cpu.feedback()), 3.0, 300);
  // The model's pose (the bare type, no sole ends) puts some of them into the floor.
  const CpuCrowdAnimation probe(model_, inverse_bind_, crowd.controls, crowd.blends, crowd.phase);
  const size_t joints = size_t(model_.skeleton.joint_count());
  int low = 0;
  for (int f = 0; f < 2; ++f) {
    const LegJoints leg = leg_or_none(model_.skeleton, f);
    const ToePoints toe = toe_points(model_.skeleton, leg);
    const glm::vec2 h = bodies.types[0].heel[size_t(f)], t = bodies.types[0].toe[size_t(f)];
    // World points: the joint's world matrix (skin times bind) applied to the point's offset.
    const glm::vec4 toe_at = glm::inverse(inverse_bind_[size_t(toe.ball)]) * glm::vec4(0.0f, t.x, t.y, 1.0f);
    const glm::vec4 heel = glm::inverse(inverse_bind_[size_t(leg.ankle)]) * glm::vec4(0.0f, h.x, h.y, 1.0f);
    for (size_t c = 0; c < crowd.controls.size(); ++c) {
      const glm::vec4& ball_row = cpu.skin_matrices()[c * joints + size_t(toe.ball)].rows[1];
      const glm::vec4& ankle_row = cpu.skin_matrices()[c * joints + size_t(leg.ankle)].rows[1];
      EXPECT_GE(glm::dot(ball_row, toe_at), -1e-4f) << c;
      EXPECT_GE(glm::dot(ankle_row, heel), -1e-4f) << c;
      low += glm::dot(probe.skin_matrices()[c * joints + size_t(toe.ball)].rows[1], toe_at) < -0.01f;
      low += glm::dot(probe.skin_matrices()[c * joints + size_t(leg.ankle)].rows[1], heel) < -0.01f;
    }
  }
  std::printf("toes and heels more than 1 cm into the floor in the model's pose: %d\n", low);
  EXPECT_GT(low, 10);
}

TEST_F(GpuCrowdAnimationTest, CoupledOscillatorsMatchTheCpuTwin) {
  const int n = 1000;
  const Crowd crowd = random_crowd(model_, n, 12);
  // Neighbours within 3 m, weighted by closeness.
  std::vector<std::pair<int, int>> edges;
  std::vector<float> weights;
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b) {
      const float d = glm::distance(crowd.controls[a].position, crowd.controls[b].position);
      if (d < 3.0f) {
        edges.emplace_back(a, b);
        weights.push_back(1.5f - d / 3.0f);
      }
    }
  ASSERT_GT(edges.size(), size_t(n));
  const CouplingGraph graph = coupling_graph_from_edges(n, edges, weights);
  CpuCrowdAnimation cpu(model_, inverse_bind_, crowd.controls, crowd.blends, crowd.phase);
  GpuCrowdAnimation gpu(ctx(), model_, inverse_bind_, crowd.controls, crowd.blends, crowd.phase);
  cpu.set_coupling(&graph);
  gpu.set_coupling(&graph);
  for (int i = 0; i < 30; ++i) {
    cpu.step(1.0 / 60.0);
    gpu.step(1.0 / 60.0);
  }
  gpu.drain();
  const Errors e = compare(cpu, gpu.snapshot(), gpu.feedback(), cpu.feedback());
  expect_within(e, 1.0, n);
  // The coupling must have acted: the same crowd uncoupled ends elsewhere.
  CpuCrowdAnimation free_cpu(model_, inverse_bind_, crowd.controls, crowd.blends, crowd.phase);
  for (int i = 0; i < 30; ++i) free_cpu.step(1.0 / 60.0);
  double moved = 0.0;
  for (size_t i = 0; i < free_cpu.drive().state().y.size(); ++i)
    moved = std::max(moved, double(std::abs(free_cpu.drive().state().y[i] - cpu.drive().state().y[i])));
  EXPECT_GT(moved, 100.0 * e.y) << "coupling made no measurable difference";
}

TEST_F(GpuCrowdAnimationTest, CouplingStrengthMatchesTheCpuTwin) {
  // A coupling fading in (as a scene's start-up ramp): the strength changes every step, the
  // graph is set once; the GPU records it as a push constant.
  const int n = 400;
  const Crowd crowd = random_crowd(model_, n, 14);
  std::vector<std::pair<int, int>> edges;
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b)
      if (glm::distance(crowd.controls[a].position, crowd.controls[b].position) < 3.0f) edges.emplace_back(a, b);
  ASSERT_GT(edges.size(), size_t(n) / 2);
  const CouplingGraph graph = coupling_graph_from_edges(n, edges);  // unweighted: weight 1
  CpuCrowdAnimation cpu(model_, inverse_bind_, crowd.controls, crowd.blends, crowd.phase),
      full(model_, inverse_bind_, crowd.controls, crowd.blends, crowd.phase);
  GpuCrowdAnimation gpu(ctx(), model_, inverse_bind_, crowd.controls, crowd.blends, crowd.phase);
  cpu.set_coupling(&graph);
  gpu.set_coupling(&graph);
  full.set_coupling(&graph);
  for (int i = 0; i < 30; ++i) {
    const float strength = float(i) / 30.0f;
    cpu.set_coupling_strength(strength);
    gpu.set_coupling_strength(strength);
    cpu.step(1.0 / 60.0);
    gpu.step(1.0 / 60.0);
    full.step(1.0 / 60.0);
  }
  gpu.drain();
  const Errors e = compare(cpu, gpu.snapshot(), gpu.feedback(), cpu.feedback());
  expect_within(e, 1.0, n);
  // The strength must have acted: at full strength throughout the crowd ends elsewhere.
  double moved = 0.0;
  for (size_t i = 0; i < full.drive().state().y.size(); ++i)
    moved = std::max(moved, double(std::abs(full.drive().state().y[i] - cpu.drive().state().y[i])));
  EXPECT_GT(moved, 100.0 * e.y) << "the coupling strength made no measurable difference";
  for (float bad : {-0.1f, 1.5f, std::numeric_limits<float>::quiet_NaN()}) {
    EXPECT_THROW(gpu.set_coupling_strength(bad), std::invalid_argument) << bad;
    EXPECT_THROW(cpu.set_coupling_strength(bad), std::invalid_argument) << bad;
  }
}

TEST_F(GpuCrowdAnimationTest, WholePipelineDoesNotDriftOver300Steps) {
  const int n = 1000;
  Crowd crowd = random_crowd(model_, n, 13);
  CpuCrowdAnimation cpu(model_, inverse_bind_, crowd.controls, crowd.blends, crowd.phase);
  GpuCrowdAnimation gpu(ctx(), model_, inverse_bind_, crowd.controls, crowd.blends, crowd.phase);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  double worst_dofs = 0.0;
  for (int step = 0; step < 300; ++step) {
    // Steering changes the controls and blends every 50 steps, identically on both.
    if (step % 50 == 25) {
      for (int c = 0; c < n; ++c) {
        CharacterControl k = cpu.controls()[c];
        k.position += glm::vec2(unit(rng) - 0.5f, unit(rng) - 0.5f);
        k.heading += unit(rng) - 0.5f;
        k.cadence_hz *= 0.9f + 0.2f * unit(rng);
        // Every third character changes its stride amplitude (walkers slowing or standing).
        if (c % 3 == 0) k.gait = step == 225 ? 0.0f : unit(rng);
        cpu.controls()[c] = k;
        gpu.controls()[c] = k;
      }
      for (size_t i = 0; i < cpu.blends().size(); ++i) {
        const float b = cpu.blends()[i] > 0.0f ? cpu.blends()[i] * (0.5f + unit(rng)) : 0.0f;
        cpu.blends()[i] = b;
        gpu.blends()[i] = b;
      }
    }
    cpu.step(1.0 / 60.0);
    gpu.step(1.0 / 60.0);
    if (step % 100 == 99) {
      gpu.drain();
      const Errors e = compare(cpu, gpu.snapshot(), gpu.feedback(), cpu.feedback());
      expect_within(e, 3.0, n);
      worst_dofs = std::max(worst_dofs, e.dofs);
    }
  }
  RecordProperty("max_dof_error_rad_300_steps", std::to_string(worst_dofs));
}

// The standalone step reports the previous step's feedback (the GPU is one step behind).
TEST_F(GpuCrowdAnimationTest, FeedbackIsOneStepLate) {
  const Crowd crowd = random_crowd(model_, 64, 14);
  CpuCrowdAnimation cpu(model_, inverse_bind_, crowd.controls, crowd.blends, crowd.phase);
  GpuCrowdAnimation gpu(ctx(), model_, inverse_bind_, crowd.controls, crowd.blends, crowd.phase);
  std::vector<CharacterFeedback> previous(cpu.feedback().begin(), cpu.feedback().end());
  for (int i = 0; i < 5; ++i) {
    cpu.step(1.0 / 60.0);
    gpu.step(1.0 / 60.0);
    for (size_t c = 0; c < previous.size(); ++c)
      ASSERT_LT(glm::distance(previous[c].left_foot, gpu.feedback()[c].left_foot), 5e-5f) << "step " << i;
    previous.assign(cpu.feedback().begin(), cpu.feedback().end());
  }
  gpu.drain();
  for (size_t c = 0; c < previous.size(); ++c)
    EXPECT_LT(glm::distance(previous[c].left_foot, gpu.feedback()[c].left_foot), 5e-5f);
}

TEST_F(GpuCrowdAnimationTest, StateIsSmallAndOversizedCrowdsAreRefusedBeforeAllocating) {
  EXPECT_LE(GpuCrowdAnimation::gpu_state_bytes_per_character(model_, 2), 2048u);
  // More characters than one storage buffer can hold: refused with a clear error, not a
  // failed allocation. Only the sizes matter, so the controls are left default.
  const size_t limit = ctx().info().max_storage_buffer_range / (model_.skeleton.joint_count() * sizeof(gpu::SkinMatrix));
  const size_t n = limit + 1;
  std::vector<CharacterControl> controls(n);
  std::vector<float> blends(n * model_.styles.size(), 0.0f), phase(n, 0.0f);
  try {
    GpuCrowdAnimation gpu(ctx(), model_, inverse_bind_, controls, blends, phase);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("characters"), std::string::npos) << e.what();
  }
}

// The joint tables are one uniform buffer (kAnimMaxJointInfos entries): more body types than fit
// are refused with an InputError that names the count, before anything is allocated.
TEST_F(GpuCrowdAnimationTest, TooManyBodyTypesForTheJointTableAreRefused) {
  const Crowd crowd = random_crowd(model_, 4, 15);
  CrowdBodies bodies = uniform_bodies(model_.skeleton, inverse_bind_, crowd.controls.size());
  const size_t fit = gpu::kAnimMaxJointInfos / size_t(model_.skeleton.joint_count());
  while (bodies.types.size() <= fit) bodies.types.push_back(bodies.types[0]);
  try {
    GpuCrowdAnimation gpu(ctx(), model_, bodies, crowd.controls, crowd.blends, crowd.phase);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(std::to_string(bodies.types.size()) + " body types"), std::string::npos)
        << e.what();
  }
  bodies.types.resize(2);  // two types fit (the table stays a uniform buffer)
  EXPECT_NO_THROW(GpuCrowdAnimation(ctx(), model_, bodies, crowd.controls, crowd.blends, crowd.phase));
}

}  // namespace
}  // namespace crowdsynth
