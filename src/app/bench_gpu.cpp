#include "app/bench_gpu.h"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "anim/crowd_animation.h"
#include "anim/humanoid_mesh.h"
#include "anim/synergy_crowd.h"
#include "app/drawn_triangles.h"
#include "app/render_scene.h"
#include "io/model_file.h"
#include "render/gpu_crowd_pipeline.h"
#include "shared/anim_layout.h"
#include "vk/commands.h"
#include "vk/context.h"
#include "vk/timestamps.h"

namespace crowdsynth {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

struct GpuRow {
  int count = 0;
  std::array<double, gpu::kLodLevels> visible{};
  double triangles = 0;
  double shadow_triangles = 0;  // the last frame's, by the CPU twin of the sun's cull
  double fk_bytes = 0;          // FK's output per step: skin matrices, foot feedback, bounds
  std::string skinning;
  double pooled = 0;  // compute-skinned characters in the view
  double osc = 0, mix = 0, fk = 0, cull = 0, skin = 0, shadow = 0, draw = 0, readback = 0, cpu_record = 0, wall = 0;
  double cpu_reference = 0;
};

// The animation's passes alone, averaged over o.frames - o.warmup steps into row.osc, .mix and
// .fk: each step submitted and waited for, so the passes' timestamps are not shared with the
// previous frame's rasterization (lavapipe rasterizes on its worker threads after the draw
// commands were consumed, overlapping the next frame's compute).
void bench_animation_passes(const vk::Context& ctx, GpuCrowdPipeline& p, const GpuBenchOptions& o, GpuRow& row) {
  vk::TimestampPool ts(ctx, 4);
  int n = 0;
  for (int i = 0; i < o.frames; ++i) {
    vk::submit_one_shot(ctx, [&](VkCommandBuffer cmd) {
      ts.reset(cmd);
      ts.write(cmd, 0, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT);
      p.animation().record_step(cmd, 0, 1.0 / 60.0, &ts, 1);
    });
    const std::vector<double> ns = ts.read_ns(ctx, 4);
    if (i < o.warmup) continue;
    row.osc += (ns[1] - ns[0]) * 1e-6;
    row.mix += (ns[2] - ns[1]) * 1e-6;
    row.fk += (ns[3] - ns[2]) * 1e-6;
    ++n;
  }
  row.osc /= n;
  row.mix /= n;
  row.fk /= n;
}

// Whole frames through the pipeline: the per-pass GPU times, the characters and triangles drawn
// per LOD and the CPU's recording time, averaged over the frames after o.warmup.
void bench_frames(const vk::Context& ctx, GpuCrowdPipeline& p, const GpuBenchOptions& o, const Camera& cam,
                  GpuRow& row) {
  int measured = 0;
  auto consume = [&](const FinishedFrame& f) {
    if (f.index < o.warmup) return;
    row.cull += f.gpu.cull_ms;
    row.skin += f.gpu.skin_ms;
    row.shadow += f.gpu.shadow_ms;
    row.draw += f.gpu.draw_ms;
    row.readback += f.gpu.readback_ms + f.cpu_readback_ms;
    const auto c = p.last_lod_counts();
    const auto pooled = p.last_pooled_counts();
    for (uint32_t k = 0; k < gpu::kLodLevels; ++k) row.pooled += pooled[k];
    const auto tris = p.renderer().lod_triangles();
    for (uint32_t k = 0; k < gpu::kLodLevels; ++k) {
      row.visible[k] += c[k];
      row.triangles += double(c[k]) * tris[k];
    }
    ++measured;
  };
  Clock::time_point t_start{};
  for (int64_t f = 0; f < o.frames; ++f) {
    if (f == o.warmup) t_start = Clock::now();
    const auto t0 = Clock::now();
    std::optional<FinishedFrame> done = p.frame(f, 1.0 / 60.0, cam, SceneLook{});
    if (f >= o.warmup) row.cpu_record += ms_since(t0);
    if (done) consume(*done);
  }
  for (const FinishedFrame& f : p.finish()) consume(f);
  row.wall = ms_since(t_start) / (o.frames - o.warmup);
  row.cpu_record /= (o.frames - o.warmup);
  for (double* v : {&row.cull, &row.skin, &row.shadow, &row.draw, &row.readback, &row.triangles, &row.pooled})
    *v /= measured;
  for (double& v : row.visible) v /= measured;
  row.shadow_triangles = drawn_triangles(ctx, p, cam, SceneLook{}).shadow;
}

GpuRow bench_one(const vk::Context& ctx, const SynergyModel& model, const SkinnedMesh& mesh, const GpuBenchOptions& o,
                 int count, const std::string& skinning) {
  std::vector<int> styles;
  for (size_t s = 0; s < model.styles.size(); ++s) styles.push_back(static_cast<int>(s));
  const CrowdStart start = crowd_start(model, synergy_grid(model, count, styles, 7));
  GpuCrowdPipelineDesc desc{uint32_t(o.width), uint32_t(o.height), uint32_t(o.samples), {}};
  desc.crowd.skinning = skinning == "vertex" ? CrowdSkinning::Vertex : CrowdSkinning::Compute;
  GpuCrowdPipeline p(ctx, model, mesh, start.controls, start.blends, start.phase, start.tints, desc);
  const Camera cam = orbit_camera({0.0f, 0.9f, 0.0f}, o.camera_distance, 145.0f, 20.0f);
  GpuRow row;
  row.count = count;
  row.skinning = skinning;
  bench_animation_passes(ctx, p, o, row);
  bench_frames(ctx, p, o, cam, row);
  row.fk_bytes = double(count) * (double(model.skeleton.joint_count()) * sizeof(gpu::SkinMatrix) +
                                  sizeof(gpu::FeedbackGpu) + sizeof(glm::vec4));

  // The CPU reference on the same crowd and step.
  CpuCrowdAnimation cpu(model, uniform_bodies(mesh_body_type(model.skeleton, mesh), count), start.controls, start.blends,
                        start.phase);
  const int steps = count >= 100000 ? std::min(o.cpu_steps, 2) : o.cpu_steps;
  cpu.step(1.0 / 60.0);
  const auto t0 = Clock::now();
  for (int i = 0; i < steps; ++i) cpu.step(1.0 / 60.0);
  row.cpu_reference = ms_since(t0) / steps;
  return row;
}

}  // namespace

void run_gpu_bench(const vk::Context& ctx, const GpuBenchOptions& o, const DeviceCeilings* ceilings) {
  const SynergyModel model = decode_model(default_model_bytes(), "embedded default model");
  const SkinnedMesh mesh = make_humanoid_mesh(model.skeleton);
  std::printf("crowdsynth bench (GPU pipeline): %s, default synergy model, %dx%d, %dx MSAA, %d measured frames "
              "(+%d warm-up), camera %.0f m from the crowd centre\n",
              ctx.info().name.c_str(), o.width, o.height, o.samples, o.frames - o.warmup, o.warmup,
              double(o.camera_distance));
  std::printf("GPU state per character: %zu bytes of animation state (oscillators and RK4 stages, DOFs, skin\n"
              "matrices, feedback, bounds, per-slot controls/blends/readback) + %zu bytes of the renderer (visible and\n"
              "pooled lists of the view and the sun, tints, contact discs, the cull's scratch); shared: the model's\n"
              "maps and style data, the LOD meshes,\n"
              "the skinned-vertex pool (compute skinning: room for every character's view and shadow levels, at most\n"
              "%u vertices of %zu bytes).\n\n",
              GpuCrowdAnimation::gpu_state_bytes_per_character(model, 2), AnimatedCrowdRenderer::bytes_per_character(1),
              AnimatedCrowdOptions::kDefaultPoolVertices, gpu::kSkinnedFloats * sizeof(float));
  std::printf("| characters | skinning | visible LOD 0/1/2/3 (pooled) | triangles | oscillators | mix | FK | animation (a+b+c) | "
              "cull+LOD | skin | sun shadow map | draw | readback | CPU record | frame (wall) | CPU reference animation | "
              "CPU / GPU animation |\n");
  std::printf("|---:|:--|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  std::vector<PassWork> work;
  for (int count : o.counts) {
    for (const std::string& skinning : o.skinning) {
      const GpuRow r = bench_one(ctx, model, mesh, o, count, skinning);
      work.push_back({r.count, r.skinning, r.osc + r.mix, r.fk, r.shadow, r.draw, r.fk_bytes, r.shadow_triangles,
                      r.triangles, double(o.width) * o.height});
      const double anim = r.osc + r.mix + r.fk;
      std::printf("| %d | %s | %.0f/%.0f/%.0f/%.0f (%.0f) | %.2fM | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.1f | %.1f | %.1f | "
                  "%.2f | %.1f | %.1f | %.1fx |\n",
                  r.count, r.skinning.c_str(), r.visible[0], r.visible[1], r.visible[2], r.visible[3], r.pooled, r.triangles / 1e6,
                  r.osc, r.mix, r.fk, anim, r.cull, r.skin, r.shadow, r.draw, r.readback, r.cpu_record, r.wall,
                  r.cpu_reference, r.cpu_reference / anim);
      std::fflush(stdout);
    }
  }
  std::printf("\nAll times in ms per frame (one 1/60 s step: 2 oscillator substeps). Oscillators, mix and FK are\n"
              "timestamps of the animation alone (each step submitted and waited for); cull, skin, shadow and draw\n"
              "are timestamps inside the pipelined frames (on lavapipe they overlap the previous frame's rasterization);\n"
              "CPU record is the CPU time to wait for the slot, record and submit a frame; frame (wall) has two\n"
              "frames in flight. CPU reference: CpuCrowdAnimation::step on one thread (oscillators, mix, FK, skin\n"
              "matrices).\n");
  if (ceilings) std::printf("\nPass / ceiling:\n\n%s", format_pass_ceiling_table(*ceilings, work).c_str());
}

}  // namespace crowdsynth
