#include "app/bench_ceilings.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <set>
#include <stdexcept>
#include <vector>

#include "anim/synergy_model.h"
#include "app/ceiling_compute.h"
#include "app/ceiling_draws.h"
#include "render/shadow_map.h"
#include "vk/commands.h"
#include "vk/context.h"
#include "vk/timestamps.h"

namespace crowdsynth {
namespace {

// Patches per draw: 256 x 256 = 65,536 triangles, about the view's triangles of 500 characters at
// the bench's distance (0.13 M at 1,000, `crowdsynth bench`), ~30 ms on lavapipe here; faster
// devices get more draws per run.
constexpr uint32_t kDrawInstances = 256;
// Characters per dispatch: between the bench's 10,000 and 100,000; 19 MB of skin matrices, more
// than FK writes at 10,000 characters (12 MB), so the store rate is that of memory, as FK's is.
constexpr uint32_t kComputeCharacters = 16384;
// At most this many repetitions per run: on a fast GPU, where one repetition takes microseconds,
// a run still ends within ~40 ms (4,096 x 10 us).
constexpr uint32_t kMaxRepetitions = 4096;

using Recorder = std::function<void(VkCommandBuffer, uint32_t repetitions)>;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t h = v.size() / 2;
  return v.size() % 2 ? v[h] : 0.5 * (v[h - 1] + v[h]);
}

// GPU ms of one submission that records `repetitions` between two timestamps.
double timed_run(const vk::Context& ctx, vk::TimestampPool& ts, const Recorder& record,
                 uint32_t repetitions) {
  vk::submit_one_shot(ctx, [&](VkCommandBuffer cmd) {
    ts.reset(cmd);
    ts.write(cmd, 0, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT);
    record(cmd, repetitions);
    ts.write(cmd, 1, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT);
  });
  return ts.read_ns(ctx, 2)[1] * 1e-6;
}

// Two runs of one repetition (the first uses the pipeline and the memory for the first time, the
// second gives the size), then as many repetitions as fill the target time: one warm-up run, the
// fixed cost of a run (the median of three runs of no repetitions: a draw ceiling's render pass
// with its clear, which the shadow map's ceiling counts separately) and `runs` timed runs, each
// less that fixed cost.
CeilingMeasurement measure(const vk::Context& ctx, const CeilingOptions& o, double work,
                           const Recorder& record) {
  vk::TimestampPool ts(ctx, 2);
  timed_run(ctx, ts, record, 1);
  const double one = timed_run(ctx, ts, record, 1);
  CeilingMeasurement m;
  m.work = work;
  m.runs = o.runs;
  m.repetitions = static_cast<uint32_t>(
      std::clamp(std::ceil(o.target_ms / std::max(one, 1e-3)), 1.0, double(kMaxRepetitions)));
  timed_run(ctx, ts, record, m.repetitions);
  const double fixed = median({timed_run(ctx, ts, record, 0), timed_run(ctx, ts, record, 0),
                               timed_run(ctx, ts, record, 0)});
  std::vector<double> ms;
  for (uint32_t r = 0; r < o.runs; ++r)
    ms.push_back(std::max(timed_run(ctx, ts, record, m.repetitions) - fixed, 0.0) / m.repetitions);
  m.unit_ms = median(ms);
  m.spread =
      m.unit_ms > 0.0
          ? (*std::max_element(ms.begin(), ms.end()) - *std::min_element(ms.begin(), ms.end())) /
                m.unit_ms
          : 0.0;
  return m;
}

CeilingMeasurement measure_draw(const vk::Context& ctx, const CeilingOptions& o,
                                CeilingDrawKind kind, uint32_t width, uint32_t height,
                                VkSampleCountFlagBits samples) {
  const CeilingDraw draw(ctx, kind, width, height, samples, kDrawInstances);
  return measure(ctx, o, draw.work_per_repetition(),
                 [&](VkCommandBuffer cmd, uint32_t r) { draw.record(cmd, r); });
}

}  // namespace

CeilingOptions ceiling_work_of(const SynergyModel& model, CeilingOptions options) {
  options.joints = static_cast<uint32_t>(model.skeleton.joint_count());
  options.sources = model.sources;
  options.lut_resolution = model.lut.resolution;
  std::set<int32_t> joints_with_dofs;  // the root height shares the pelvis's group
  for (const DofChannel& d : model.dofs) joints_with_dofs.insert(d.joint);
  options.lut_groups = static_cast<uint32_t>(joints_with_dofs.size());
  return options;
}

DeviceCeilings measure_ceilings(const vk::Context& ctx, const CeilingOptions& o) {
  if (o.width == 0 || o.height == 0 || o.runs == 0 || !(o.target_ms > 0.0) || o.joints == 0 ||
      o.sources == 0 || o.lut_groups == 0 || o.lut_resolution == 0)
    throw std::invalid_argument("ceilings: sizes, runs and the target time must be positive");
  DeviceCeilings c;
  c.device = ctx.info().name;
  c.width = o.width;
  c.height = o.height;
  c.samples = o.samples;
  c.depth_size = ShadowMap::kDefaultSize;
  c.patch_triangles = CeilingDraw::patch_triangles();
  c.draw_instances = kDrawInstances;
  c.characters = kComputeCharacters;
  c.joints = o.joints;
  c.sources = o.sources;
  c.substeps = o.substeps;
  c.lut_groups = o.lut_groups;
  c.lut_resolution = o.lut_resolution;
  const auto samples = static_cast<VkSampleCountFlagBits>(o.samples);
  c.depth_only = measure_draw(ctx, o, CeilingDrawKind::DepthOnlyPatches, c.depth_size, c.depth_size,
                              VK_SAMPLE_COUNT_1_BIT);
  c.empty_fragment =
      measure_draw(ctx, o, CeilingDrawKind::ConstantPatches, o.width, o.height, samples);
  c.fill = measure_draw(ctx, o, CeilingDrawKind::FullScreen, o.width, o.height, samples);
  c.depth_clear = measure_draw(ctx, o, CeilingDrawKind::DepthClear, c.depth_size, c.depth_size,
                               VK_SAMPLE_COUNT_1_BIT);
  c.frame_target = measure_draw(ctx, o, CeilingDrawKind::FrameTarget, o.width, o.height, samples);
  {
    const StoreCeiling store(ctx, kComputeCharacters, o.joints);
    c.store = measure(ctx, o, store.bytes_per_dispatch(),
                      [&](VkCommandBuffer cmd, uint32_t r) { store.record(cmd, r); });
  }
  {
    const gpu::CeilingRk4Push p = ceiling_rk4_params(kComputeCharacters, o.substeps, o.lut_groups);
    const Rk4LutCeiling rk4(ctx, p, o.sources, o.lut_resolution,
                            ceiling_oscillator_state(kComputeCharacters, o.sources, p.w0),
                            ceiling_lut(o.sources * o.lut_groups, o.lut_resolution));
    c.rk4_lut = measure(ctx, o, kComputeCharacters,
                        [&](VkCommandBuffer cmd, uint32_t r) { rk4.record(cmd, r); });
  }
  return c;
}

}  // namespace crowdsynth
