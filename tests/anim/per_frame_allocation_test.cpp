// The CPU animation's per-frame path allocates nothing: after warm-up, CpuCrowdAnimation::step
// (uncoupled, coupled, coupled at a fading strength, and with the coupling graph replaced every
// few steps) makes no call to operator new, while the simulation writes new controls and blends
// every step. This binary replaces the global operator new (every form) to count the calls.
#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "anim/crowd_animation.h"
#include "anim/humanoid_mesh.h"
#include "anim/oscillator_network.h"
#include "io/model_file.h"
#include "support/test_data.h"

#include "support/allocation_counter.h"  // this binary's operator new, counted

namespace crowdsynth {
namespace {

long allocations() { return allocation_count(); }

// What the simulation does to the animation's inputs every step: new positions, headings,
// cadences, strides and blend rows (all valid).
void write_inputs(CpuCrowdAnimation& anim, int step) {
  const std::span<CharacterControl> controls = anim.controls();
  for (size_t c = 0; c < controls.size(); ++c) {
    controls[c].position += glm::vec2(0.01f, 0.02f);
    controls[c].heading = 0.01f * float(step + int(c));
    controls[c].cadence_hz = 0.9f + 0.002f * float((step + int(c)) % 50);
    controls[c].gait = float((step + int(c)) % 11) / 10.0f;
  }
  const std::span<float> blends = anim.blends();
  const size_t styles = size_t(anim.style_count());
  for (size_t c = 0; c < controls.size(); ++c)
    for (size_t s = 0; s < styles; ++s) blends[c * styles + s] = s == size_t(step + int(c)) % styles ? 0.7f : 0.1f;
}

// Steps `anim` 20 times to warm up, then 60 more, and returns the operator new calls of those.
long allocations_of_steps(CpuCrowdAnimation& anim) {
  for (int step = 0; step < 20; ++step) {
    write_inputs(anim, step);
    anim.step(1.0 / 30.0);
  }
  const long before = allocations();
  for (int step = 20; step < 80; ++step) {
    write_inputs(anim, step);
    anim.step(1.0 / 30.0);
  }
  return allocations() - before;
}

struct Crowd {
  SynergyModel model = load_model(test::source_dir() / "assets" / "default_model.csm");
  std::vector<glm::mat4> inverse_bind = make_humanoid_mesh(model.skeleton).inverse_bind;
  std::vector<CharacterControl> controls;
  std::vector<float> blends, phase;

  explicit Crowd(int count) {
    for (int c = 0; c < count; ++c) {
      controls.push_back({{float(c % 8) * 1.5f, float(c / 8) * 1.5f}, 0.0f, 1.0f / model.styles[0].cycle_duration});
      phase.push_back(0.13f * float(c));
    }
    blends.assign(size_t(count) * model.styles.size(), 0.0f);
    for (int c = 0; c < count; ++c) blends[size_t(c) * model.styles.size()] = 1.0f;
  }
};

// Neighbours along a ring with distinct weights.
CouplingGraph ring_graph(int nodes) {
  std::vector<std::pair<int, int>> edges;
  std::vector<float> weights;
  for (int c = 0; c < nodes; ++c) {
    edges.emplace_back(c, (c + 1) % nodes);
    weights.push_back(0.5f + 0.01f * float(c));
  }
  return coupling_graph_from_edges(nodes, edges, weights);
}

TEST(PerFrameAllocation, TheCounterSeesOperatorNew) {
  const long before = allocations();
  void* p = ::operator new(64);
  ::operator delete(p);
  EXPECT_EQ(allocations() - before, 1);
}

// allocations_of_steps of a 32-character crowd, coupled by `graph` (null: uncoupled).
long crowd_step_allocations(const CouplingGraph* graph) {
  Crowd crowd(32);
  CpuCrowdAnimation anim(crowd.model, crowd.inverse_bind, crowd.controls, crowd.blends, crowd.phase);
  if (graph) anim.set_coupling(graph);
  return allocations_of_steps(anim);
}

TEST(PerFrameAllocation, UncoupledCpuStepAllocatesNothingAfterWarmUp) {
  EXPECT_EQ(crowd_step_allocations(nullptr), 0);
}

TEST(PerFrameAllocation, CoupledCpuStepAllocatesNothingAfterWarmUp) {
  const CouplingGraph graph = ring_graph(32);
  EXPECT_EQ(crowd_step_allocations(&graph), 0);
}

TEST(PerFrameAllocation, FadingCouplingStrengthAllocatesNothingAfterWarmUp) {
  // The start-up ramp: set_coupling_strength before every step (weights only, no graph copy).
  Crowd crowd(32);
  const CouplingGraph graph = ring_graph(32);
  CpuCrowdAnimation anim(crowd.model, crowd.inverse_bind, crowd.controls, crowd.blends, crowd.phase);
  anim.set_coupling(&graph);
  anim.set_coupling_strength(0.1f);
  anim.step(1.0 / 30.0);
  const long before = allocations();
  for (int step = 0; step < 60; ++step) {
    anim.set_coupling_strength(0.1f + 0.015f * float(step));
    write_inputs(anim, step);
    anim.step(1.0 / 30.0);
  }
  EXPECT_EQ(allocations() - before, 0);
}

// Neighbours `hops` places along a ring (each node linked to the next 1 .. hops), with distinct
// weights: graphs of different sizes on the same nodes.
CouplingGraph wide_ring_graph(int nodes, int hops) {
  std::vector<std::pair<int, int>> edges;
  std::vector<float> weights;
  for (int c = 0; c < nodes; ++c)
    for (int h = 1; h <= hops; ++h) {
      edges.emplace_back(c, (c + h) % nodes);
      weights.push_back(0.3f + 0.01f * float(c + h));
    }
  return coupling_graph_from_edges(nodes, edges, weights);
}

TEST(PerFrameAllocation, CouplingRebuildsEveryFiveStepsAllocateNothingAfterWarmUp) {
  // The simulation's radius coupling: a new graph (of another size) every few steps, at full
  // strength and during the start-up ramp (the scaled copy of the weights).
  Crowd crowd(32);
  const std::vector<CouplingGraph> graphs = {wide_ring_graph(32, 1), wide_ring_graph(32, 3), wide_ring_graph(32, 2)};
  for (const float strength : {1.0f, 0.4f}) {
    CpuCrowdAnimation anim(crowd.model, crowd.inverse_bind, crowd.controls, crowd.blends, crowd.phase);
    anim.set_coupling_strength(strength);
    auto run = [&](int first, int steps) {
      for (int step = first; step < first + steps; ++step) {
        if (step % 5 == 0) anim.set_coupling(&graphs[size_t(step / 5) % graphs.size()]);
        write_inputs(anim, step);
        anim.step(1.0 / 30.0);
      }
    };
    run(0, 15);  // every graph once
    const long before = allocations();
    run(15, 60);
    EXPECT_EQ(allocations() - before, 0) << "strength " << strength;
  }
}

}  // namespace
}  // namespace crowdsynth
