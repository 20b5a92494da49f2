// Coupling-graph rebuilds on the GPU animation (as the simulation's radius coupling does every
// 0.5 s): every frame slot must step with the latest graph, through its own staging buffers,
// while graphs grow, shrink, lose their weights or the coupling goes away. The GPU is compared
// with its CPU twin given the same graphs at the same steps.
#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "anim/crowd_animation.h"
#include "anim/humanoid_mesh.h"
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
    const int style = static_cast<int>(unit(rng) * float(styles)) % int(styles);
    c.controls.push_back({{(unit(rng) - 0.5f) * 20.0f, (unit(rng) - 0.5f) * 20.0f},
                          (unit(rng) - 0.5f) * 6.28f,
                          (0.8f + 0.4f * unit(rng)) / m.styles[style].cycle_duration});
    c.phase.push_back(unit(rng));
    for (size_t s = 0; s < styles; ++s) c.blends.push_back(s == size_t(style) ? 1.0f : 0.0f);
  }
  return c;
}

// Neighbours within `radius` metres, weighted by closeness when `weighted`.
CouplingGraph radius_graph(const Crowd& crowd, float radius, bool weighted) {
  const int n = static_cast<int>(crowd.controls.size());
  std::vector<std::pair<int, int>> edges;
  std::vector<float> weights;
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b) {
      const float d = glm::distance(crowd.controls[a].position, crowd.controls[b].position);
      if (d < radius) {
        edges.emplace_back(a, b);
        if (weighted) weights.push_back(1.5f - d / radius);
      }
    }
  return coupling_graph_from_edges(n, edges, weights);
}

class GpuCouplingRebuildTest : public test::VkTest {
 protected:
  void SetUp() override {
    VkTest::SetUp();
    model_ = load_model(test::source_dir() / "assets" / "default_model.csm");
    inverse_bind_ = make_humanoid_mesh(model_.skeleton).inverse_bind;
  }
  SynergyModel model_;
  std::vector<glm::mat4> inverse_bind_;
};

TEST_F(GpuCouplingRebuildTest, EverySlotStepsWithTheLatestGraph) {
  const int n = 400;
  const Crowd crowd = random_crowd(model_, n, 5);
  // Growing (past the slots' first buffers), shrinking, unweighted, none, then the largest again.
  std::vector<CouplingGraph> graphs;
  for (float radius : {1.0f, 2.0f, 3.5f, 1.5f}) graphs.push_back(radius_graph(crowd, radius, true));
  graphs.push_back(radius_graph(crowd, 2.5f, false));
  graphs.push_back(radius_graph(crowd, 4.0f, true));
  ASSERT_GT(graphs[2].neighbours.size(), 4 * graphs[0].neighbours.size());
  const std::vector<const CouplingGraph*> schedule = {&graphs[0], &graphs[1], &graphs[2], &graphs[3],
                                                      &graphs[4], nullptr,    &graphs[5]};
  GpuCrowdAnimationDesc desc;
  desc.frames_in_flight = 3;
  CpuCrowdAnimation cpu(model_, inverse_bind_, crowd.controls, crowd.blends, crowd.phase);
  GpuCrowdAnimation gpu(ctx(), model_, inverse_bind_, crowd.controls, crowd.blends, crowd.phase, desc);
  double worst_y = 0.0;
  for (size_t g = 0; g < schedule.size(); ++g) {
    cpu.set_coupling(schedule[g]);
    gpu.set_coupling(schedule[g]);
    // 4 steps per graph: more than the 3 slots, so each slot records with every graph.
    for (int i = 0; i < 4; ++i) {
      cpu.step(1.0 / 30.0);
      gpu.step(1.0 / 30.0);
    }
    gpu.drain();
    const GpuCrowdAnimation::Snapshot snap = gpu.snapshot();
    const auto& y = cpu.drive().state().y;
    double err = 0.0;
    for (size_t i = 0; i < y.size(); ++i) err = std::max(err, double(std::abs(y[i] - snap.y[i])));
    EXPECT_LT(err, 1.5e-4) << "after graph " << g;
    worst_y = std::max(worst_y, err);
  }
  // The graphs must have acted: the same crowd uncoupled ends elsewhere.
  CpuCrowdAnimation free_cpu(model_, inverse_bind_, crowd.controls, crowd.blends, crowd.phase);
  for (size_t i = 0; i < 4 * schedule.size(); ++i) free_cpu.step(1.0 / 30.0);
  double moved = 0.0;
  for (size_t i = 0; i < free_cpu.drive().state().y.size(); ++i)
    moved = std::max(moved, double(std::abs(free_cpu.drive().state().y[i] - cpu.drive().state().y[i])));
  EXPECT_GT(moved, 100.0 * worst_y) << "coupling made no measurable difference";
}

TEST_F(GpuCouplingRebuildTest, BadGraphsAreRefusedWithoutChangingTheCoupling) {
  const int n = 50;
  const Crowd crowd = random_crowd(model_, n, 9);
  GpuCrowdAnimation gpu(ctx(), model_, inverse_bind_, crowd.controls, crowd.blends, crowd.phase);
  CouplingGraph wrong_size = radius_graph(random_crowd(model_, n + 1, 9), 3.0f, false);
  EXPECT_THROW(gpu.set_coupling(&wrong_size), std::invalid_argument);
  CouplingGraph bad_neighbour = radius_graph(crowd, 3.0f, false);
  ASSERT_FALSE(bad_neighbour.neighbours.empty());
  bad_neighbour.neighbours[0] = n;
  try {
    gpu.set_coupling(&bad_neighbour);
    FAIL() << "a neighbour out of range passed";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("neighbour index out of range"), std::string::npos) << e.what();
  }
  CouplingGraph bad_weights = radius_graph(crowd, 3.0f, true);
  bad_weights.weights.pop_back();
  EXPECT_THROW(gpu.set_coupling(&bad_weights), std::invalid_argument);
  // Still uncoupled: the GPU matches the uncoupled CPU twin.
  CpuCrowdAnimation cpu(model_, inverse_bind_, crowd.controls, crowd.blends, crowd.phase);
  for (int i = 0; i < 10; ++i) {
    cpu.step(1.0 / 30.0);
    gpu.step(1.0 / 30.0);
  }
  gpu.drain();
  const GpuCrowdAnimation::Snapshot snap = gpu.snapshot();
  for (size_t i = 0; i < snap.y.size(); ++i) ASSERT_NEAR(snap.y[i], cpu.drive().state().y[i], 5e-5) << i;
}

}  // namespace
}  // namespace crowdsynth
