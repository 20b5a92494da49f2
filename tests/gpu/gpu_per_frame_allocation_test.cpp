// The GPU animation's per-frame path allocates nothing on the host: after warm-up, recording
// steps (standalone step(), which records, submits and reads the feedback back) with new controls
// and blends every step and a coupling-graph rebuild (set_coupling) every 5 steps, as the
// simulation's radius coupling does, makes no call to operator new. This binary replaces the
// global operator new (every form) to count the calls; the count includes the Vulkan loader and
// the driver where they allocate through it. Its context is the one test context without the
// validation layers: their own bookkeeping allocates per recorded command (about 70 calls a step
// here, 260 with synchronization validation). gpu_coupling_rebuild_test runs the same path with
// them on.
#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>
#include <random>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "anim/humanoid_mesh.h"
#include "gpu/gpu_crowd_animation.h"
#include "io/model_file.h"
#include "vk/context.h"
#include "support/test_data.h"

#include "support/allocation_counter.h"  // this binary's operator new, counted

namespace crowdsynth {
namespace {

long allocations() { return allocation_count(); }

// Neighbours within `radius` metres of `positions`, weighted by closeness.
CouplingGraph radius_graph(std::span<const CharacterControl> controls, float radius) {
  const int n = static_cast<int>(controls.size());
  std::vector<std::pair<int, int>> edges;
  std::vector<float> weights;
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b) {
      const float d = glm::distance(controls[a].position, controls[b].position);
      if (d < radius) {
        edges.emplace_back(a, b);
        weights.push_back(1.5f - d / radius);
      }
    }
  return coupling_graph_from_edges(n, edges, weights);
}

TEST(GpuPerFrameAllocation, TheCounterSeesOperatorNew) {
  const long before = allocations();
  void* p = ::operator new(64);
  ::operator delete(p);
  EXPECT_EQ(allocations() - before, 1);
}

TEST(GpuPerFrameAllocation, StepsWithCouplingRebuildsAllocateNothingAfterWarmUp) {
  const vk::Context ctx{vk::ContextOptions{}};  // no validation layers (see above)
  const SynergyModel model = load_model(test::source_dir() / "assets" / "default_model.csm");
  const std::vector<glm::mat4> inverse_bind = make_humanoid_mesh(model.skeleton).inverse_bind;
  const int n = 200;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::vector<CharacterControl> controls;
  std::vector<float> phase, blends(size_t(n) * model.styles.size(), 0.0f);
  for (int c = 0; c < n; ++c) {
    controls.push_back({{12.0f * unit(rng), 12.0f * unit(rng)}, 0.0f, 1.0f / model.styles[0].cycle_duration});
    phase.push_back(unit(rng));
    blends[size_t(c) * model.styles.size()] = 1.0f;
  }
  // Rebuilt graphs of the crowd as it spreads out and gathers again (sizes vary by 2x), built
  // before counting: the simulation's own rebuild (crowd/) is not the animation's per-frame path.
  std::vector<CouplingGraph> graphs;
  for (float radius : {1.5f, 2.0f, 1.7f, 1.4f, 2.1f, 1.8f}) graphs.push_back(radius_graph(controls, radius));
  GpuCrowdAnimation anim(ctx, model, inverse_bind, controls, blends, phase);
  auto run = [&](int first, int steps) {
    for (int step = first; step < first + steps; ++step) {
      if (step % 5 == 0) anim.set_coupling(&graphs[size_t(step / 5) % graphs.size()]);
      const std::span<CharacterControl> written = anim.controls();
      for (size_t c = 0; c < written.size(); ++c) {
        written[c].heading = 0.01f * float(step + int(c));
        written[c].cadence_hz = 0.9f + 0.002f * float((step + int(c)) % 50);
        written[c].gait = float((step + int(c)) % 11) / 10.0f;
      }
      anim.blends()[size_t(step % n) * model.styles.size()] = 0.5f + 0.01f * float(step % 7);
      anim.step(1.0 / 30.0);
    }
  };
  run(0, 60);  // every graph seen by every slot
  const long before = allocations();
  run(60, 90);
  anim.drain();
  EXPECT_EQ(allocations() - before, 0);
  // The counter sees the animation: a graph larger than any before grows the buffers.
  const CouplingGraph larger = radius_graph(controls, 4.0f);
  ASSERT_GT(larger.neighbours.size(), 2 * graphs[0].neighbours.size());
  for (const CouplingGraph& graph : graphs) ASSERT_GT(larger.neighbours.size(), graph.neighbours.size() * 3 / 2);
  const long before_growth = allocations();
  anim.set_coupling(&larger);
  anim.step(1.0 / 30.0);
  anim.drain();
  EXPECT_GT(allocations() - before_growth, 0);
}

}  // namespace
}  // namespace crowdsynth
