// The ceilings of `crowdsynth bench` (app/bench_ceilings.h) without timing: the pass / ceiling
// arithmetic and tables with known numbers, and that each ceiling kernel does the work it claims
// (the store-only pattern, RK4 against the CPU twin oscillator_step, the map sums against
// sample_lut, every draw recorded without a validation message). Never asserts on time.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "anim/lut_sampling.h"
#include "anim/oscillator_network.h"
#include "app/bench_ceilings.h"
#include "app/ceiling_compute.h"
#include "app/ceiling_draws.h"
#include "app/ceiling_table.h"
#include "support/gpu/vk_test_context.h"
#include "vk/commands.h"

namespace crowdsynth {
namespace {

// Ceilings with round rates: 1e6 characters/s, 1e9 B/s, a 0.5 ms clear, 1e7 depth-only and 2e7
// empty-fragment triangles/s, 1e9 pixels/s, a 2 ms frame target.
DeviceCeilings known_ceilings() {
  DeviceCeilings c;
  c.device = "test device";
  c.width = 1000;
  c.height = 1000;
  c.depth_size = 2048;
  c.rk4_lut = {1000.0, 4, 5, 1.0, 0.1};
  c.store = {1e6, 4, 5, 1.0, 0.0};
  c.depth_clear = {1.0, 4, 5, 0.5, 0.0};
  c.depth_only = {1e5, 4, 5, 10.0, 0.0};
  c.empty_fragment = {1e5, 4, 5, 5.0, 0.0};
  c.fill = {1e6, 4, 5, 1.0, 0.0};
  c.frame_target = {1.0, 4, 5, 2.0, 0.0};
  return c;
}

PassWork known_work() {
  PassWork w;
  w.characters = 1000;
  w.skinning = "vertex";
  w.osc_mix_ms = 2.0;
  w.fk_ms = 1.5;
  w.shadow_ms = 41.0;
  w.draw_ms = 30.0;
  w.fk_bytes = 5e5;
  w.shadow_triangles = 2e5;
  w.view_triangles = 1e5;
  w.pixels = 1e6;
  return w;
}

TEST(CeilingTable, PassCeilingsAreTheWorkAtTheRates) {
  const DeviceCeilings c = known_ceilings();
  EXPECT_DOUBLE_EQ(c.rk4_lut.rate(), 1e6);
  const PassCeilings p = pass_ceilings(c, known_work());
  EXPECT_NEAR(p.osc_mix_ms, 1.0, 1e-12);
  EXPECT_NEAR(p.fk_ms, 0.5, 1e-12);
  EXPECT_NEAR(p.shadow_ms, 0.5 + 20.0, 1e-12);
  EXPECT_NEAR(p.draw_ms, 2.0 + 5.0 + 1.0, 1e-12);
}

TEST(CeilingTable, PassTableRowHasTimesAndRatios) {
  const std::vector<PassWork> rows{known_work()};
  const std::string t = format_pass_ceiling_table(known_ceilings(), rows);
  EXPECT_NE(t.find("| characters | skinning | oscillators + mix | RK4 + LUT ceiling | ratio |"),
            std::string::npos)
      << t;
  EXPECT_NE(t.find("| 1000 | vertex | 2.00 | 1.00 | 2.0x | 1.50 | 0.50 | 3.0x | 41.00 | 20.50 | "
                   "2.0x | 30.00 | 8.00 | "
                   "3.8x |"),
            std::string::npos)
      << t;
  EXPECT_NE(t.find("CPU twin of the sun's cull"), std::string::npos);
}

TEST(CeilingTable, UnmeasuredCeilingPrintsNoRatio) {
  DeviceCeilings c = known_ceilings();
  c.rk4_lut = {};
  EXPECT_DOUBLE_EQ(c.rk4_lut.rate(), 0.0);
  const std::vector<PassWork> rows{known_work()};
  EXPECT_NE(format_pass_ceiling_table(c, rows).find("| 1000 | vertex | 2.00 | - | - | 1.50 |"),
            std::string::npos);
}

TEST(CeilingTable, CeilingTableNamesEachRateWithItsUnit) {
  const std::string t = format_ceiling_table(known_ceilings());
  EXPECT_NE(t.find("Ceilings of test device"), std::string::npos) << t;
  EXPECT_NE(t.find("| depth-only triangles |"), std::string::npos) << t;
  EXPECT_NE(t.find("| 4 x 5 | 10.000 | 0 % | 10 M triangles/s |"), std::string::npos) << t;
  EXPECT_NE(t.find("| 1 G pixels/s |"), std::string::npos) << t;
  EXPECT_NE(t.find("| 1 GB/s |"), std::string::npos) << t;
  EXPECT_NE(t.find("| 4 x 5 | 1.000 | 10 % | 1 M characters/s |"), std::string::npos) << t;
  // The clear: 2 clears/ms of 2048^2 pixels.
  EXPECT_NE(t.find("| 8.39 G pixels/s |"), std::string::npos) << t;
  // The frame target: 0.5 frames/ms of 1000^2 pixels.
  EXPECT_NE(t.find("| frame target | RGBA8 + D32 1000x1000 1x cleared (each frame's) | 4 x 5 | 2.000 | 0 % | "
                   "500 M pixels/s |"),
            std::string::npos)
      << t;
}

class CeilingKernels : public test::VkTest {};

TEST_F(CeilingKernels, StoreOnlyWritesItsPattern) {
  const uint32_t characters = 100, joints = 24;  // 100: the last workgroup is partly idle
  const StoreCeiling store(ctx(), characters, joints);
  EXPECT_DOUBLE_EQ(store.bytes_per_dispatch(), 100.0 * 24 * 48);
  vk::submit_one_shot(ctx(), [&](VkCommandBuffer cmd) { store.record(cmd, 2); });
  const std::vector<gpu::SkinMatrix> out = store.read_back();
  ASSERT_EQ(out.size(), size_t(characters) * joints);
  for (uint32_t c = 0; c < characters; ++c)
    for (uint32_t k = 0; k < joints; ++k)
      for (uint32_t r = 0; r < 3; ++r)
        ASSERT_EQ(out[c * joints + k].rows[r], glm::vec4(float(c), float(k), float(r), 1.0f))
            << c << " " << k;
}

TEST_F(CeilingKernels, Rk4MatchesTheCpuTwinAndTheSumsMatchSampleLut) {
  const uint32_t characters = 70, sources = 3, groups = 5, resolution = 32;
  const gpu::CeilingRk4Push p = ceiling_rk4_params(characters, 2, groups);
  const OscillatorParams osc;  // the constants ceiling_rk4_params takes
  EXPECT_FLOAT_EQ(p.alpha, float(osc.alpha));
  const std::vector<float> start = ceiling_oscillator_state(characters, sources, p.w0);
  const std::vector<glm::vec4> maps = ceiling_lut(sources * groups, resolution);
  const Rk4LutCeiling kernel(ctx(), p, sources, resolution, start, maps);
  vk::submit_one_shot(ctx(), [&](VkCommandBuffer cmd) { kernel.record(cmd, 1); });
  const std::vector<float> state = kernel.state();
  const std::vector<glm::vec4> dofs = kernel.dofs();

  // The CPU twin: two substeps of the within-character network (no graph).
  OscillatorState<float> cpu{int(characters), int(sources), osc.w0};
  const size_t n = size_t(characters) * sources;
  cpu.y.assign(start.begin(), start.begin() + n);
  cpu.ydot.assign(start.begin() + n, start.end());
  OscillatorWorkspace<float> work{int(characters), int(sources)};
  for (int s = 0; s < 2; ++s) oscillator_step(cpu, osc, nullptr, work);
  ASSERT_EQ(state.size(), 2 * n);
  for (size_t i = 0; i < n; ++i) {
    EXPECT_NEAR(state[i], cpu.y[i], 1e-5) << i;
    EXPECT_NEAR(state[n + i], cpu.ydot[i], 1e-5) << i;
  }

  // The sums: per channel, sample_lut of the same maps at the GPU's final state. GPUs quantize
  // the bilinear weights (lut_sampling.h): neighbouring texels differ by at most 0.03, so each of
  // the three samples may be off by 2 x 2^-8 x 0.03 = 2.3e-4.
  ASSERT_EQ(dofs.size(), size_t(characters) * groups);
  for (int channel = 0; channel < 4; ++channel) {
    SynergyLut lut;
    lut.extent = p.lut_extent;
    lut.resolution = resolution;
    for (const glm::vec4& t : maps) lut.data.push_back(t[channel]);
    for (uint32_t c = 0; c < characters; ++c)
      for (uint32_t g = 0; g < groups; ++g) {
        float expected = 0.0f;
        for (uint32_t j = 0; j < sources; ++j) {
          const float u = state[c * sources + j] / p.lut_amplitude;
          const float v = state[n + c * sources + j] / (p.lut_amplitude * p.w0);
          expected += sample_lut(lut, j * groups + g, u, v);
        }
        ASSERT_NEAR(dofs[c * groups + g][channel], expected, 7e-4)
            << c << " " << g << " " << channel;
      }
  }
}

TEST_F(CeilingKernels, EveryDrawRecordsCleanly) {
  const uint32_t instances = 4;
  for (CeilingDrawKind kind : {CeilingDrawKind::DepthOnlyPatches, CeilingDrawKind::ConstantPatches,
                               CeilingDrawKind::FullScreen, CeilingDrawKind::DepthClear,
                               CeilingDrawKind::FrameTarget})
    for (VkSampleCountFlagBits samples : {VK_SAMPLE_COUNT_1_BIT, VK_SAMPLE_COUNT_4_BIT}) {
      // The depth-only kinds are the sun's map: single-sample only.
      if (samples != VK_SAMPLE_COUNT_1_BIT &&
          (kind == CeilingDrawKind::DepthOnlyPatches || kind == CeilingDrawKind::DepthClear))
        continue;
      const CeilingDraw draw(ctx(), kind, 64, 48, samples, instances);
      vk::submit_one_shot(ctx(), [&](VkCommandBuffer cmd) { draw.record(cmd, 3); });
      vk::submit_one_shot(ctx(), [&](VkCommandBuffer cmd) { draw.record(cmd, 2); });
    }
  EXPECT_DOUBLE_EQ(
      CeilingDraw(ctx(), CeilingDrawKind::FrameTarget, 64, 48, VK_SAMPLE_COUNT_4_BIT, instances)
          .work_per_repetition(),
      1.0);
  EXPECT_DOUBLE_EQ(CeilingDraw(ctx(), CeilingDrawKind::DepthOnlyPatches, 64, 48,
                               VK_SAMPLE_COUNT_1_BIT, instances)
                       .work_per_repetition(),
                   4.0 * 256);
  EXPECT_DOUBLE_EQ(
      CeilingDraw(ctx(), CeilingDrawKind::FullScreen, 64, 48, VK_SAMPLE_COUNT_1_BIT, instances)
          .work_per_repetition(),
      64.0 * 48);
  EXPECT_THROW(
      CeilingDraw(ctx(), CeilingDrawKind::FullScreen, 64, 48, VkSampleCountFlagBits(64), 1),
      std::invalid_argument);
}

TEST_F(CeilingKernels, MeasureCeilingsFillsEveryRate) {
  CeilingOptions o;
  o.width = 64;
  o.height = 48;
  o.target_ms = 1.0;
  o.runs = 1;
  const DeviceCeilings c = measure_ceilings(ctx(), o);
  // A timed run can come out no longer than the run without repetitions on a loaded machine
  // (then the measurement is 0 ms and prints as unmeasured): only the work and the counts are
  // asserted, never a time.
  for (const CeilingMeasurement* m :
       {&c.depth_only, &c.empty_fragment, &c.fill, &c.depth_clear, &c.frame_target, &c.store,
        &c.rk4_lut}) {
    EXPECT_GT(m->work, 0.0);
    EXPECT_GE(m->unit_ms, 0.0);
    EXPECT_TRUE(std::isfinite(m->rate()));
    EXPECT_GE(m->repetitions, 1u);
    EXPECT_EQ(m->runs, 1u);
  }
  EXPECT_DOUBLE_EQ(c.fill.work, 64.0 * 48);
  EXPECT_EQ(c.depth_size, 2048u);
  o.runs = 0;
  EXPECT_THROW(measure_ceilings(ctx(), o), std::invalid_argument);
}

}  // namespace
}  // namespace crowdsynth
