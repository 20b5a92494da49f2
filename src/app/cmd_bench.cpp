// `crowdsynth bench`: frame-time breakdown of the offscreen pipeline for several crowd sizes:
// CPU FK, upload of skin matrices, GPU draw and readback (timestamps), CPU unpadding, PNG
// encoding (worker time), and wall time per frame with and without PNG export. The GPU pipeline's
// bench first measures the device's ceilings (src/app/bench_ceilings.h) and ends with each pass
// as a multiple of its ceiling; --ceilings measures the ceilings alone.
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "anim/clip_playback.h"
#include "anim/synergy_model.h"
#include "app/bench_ceilings.h"
#include "app/bench_gpu.h"
#include "app/command.h"
#include "app/output_check.h"
#include "app/render_scene.h"
#include "app/scene_run.h"
#include "base/input_error.h"
#include "io/bvh.h"
#include "io/bvh_playback.h"
#include "io/model_file.h"
#include "io/png_writer.h"
#include "render/crowd_renderer.h"
#include "render/offscreen_renderer.h"
#include "vk/context.h"

namespace crowdsynth {
namespace {

struct BenchOptions {
  std::string pipeline = "gpu";
  GpuBenchOptions gpu;
  std::string bvh;
  std::vector<int> counts{100, 1000, 5000};
  int frames = 20;
  int warmup = 3;
  int width = 1280;
  int height = 720;
  int samples = 1;
  int png_level = 3;
  int png_threads = 2;
  std::string device;
  std::string out = "out/bench";
  bool counts_given = false;
  bool ceilings_only = false;  // --ceilings: the device's ceilings and nothing else
  bool no_ceilings = false;    // --no-ceilings: the GPU bench without ceilings
  double ceiling_ms = CeilingOptions{}.target_ms;
};

// The ceilings at the bench's resolution, with the default model's work per character.
DeviceCeilings bench_ceilings(const vk::Context& ctx, const BenchOptions& o) {
  CeilingOptions c;
  c.width = uint32_t(o.width);
  c.height = uint32_t(o.height);
  c.samples = uint32_t(o.samples);
  c.target_ms = o.ceiling_ms;
  c = ceiling_work_of(decode_model(default_model_bytes(), "embedded default model"), c);
  const DeviceCeilings ceilings = measure_ceilings(ctx, c);
  std::printf("%s\n", format_ceiling_table(ceilings).c_str());
  std::fflush(stdout);
  return ceilings;
}

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

struct Row {
  int count = 0;
  double fk = 0, upload = 0, draw = 0, readback_gpu = 0, readback_cpu = 0, encode = 0;
  double wall_render = 0, wall_export = 0;
  size_t triangles = 0;
};

Row bench_count(const vk::Context& ctx, const BenchOptions& o, int count) {
  RenderScene scene = o.bvh.empty() ? make_model_scene("", count, 7, "") : make_bvh_scene(o.bvh, count, 7);
  const int joints = scene.joint_count;
  OffscreenRenderer r(ctx, scene.mesh, joints,
                      {uint32_t(o.width), uint32_t(o.height), uint32_t(o.samples), uint32_t(count)});
  for (uint32_t s = 0; s < OffscreenRenderer::kFramesInFlight; ++s) scene.write_instances(r.crowd().instances(s));
  std::vector<gpu::SkinMatrix> staging(size_t(count) * joints);
  SceneLook look;
  Row row;
  row.count = count;
  row.triangles = scene.mesh.triangle_count() * count;

  // Runs `frames` frames; `writer` may be null (render only). Returns wall ms per frame.
  auto run = [&](int frames, int64_t first, PngSequenceWriter* writer, bool record) {
    int measured = 0;
    auto consume = [&](FinishedFrame&& f) {
      if (record && f.index >= first + o.warmup) {
        row.draw += f.gpu.draw_ms;
        row.readback_gpu += f.gpu.readback_ms;
        row.readback_cpu += f.cpu_readback_ms;
        ++measured;
      }
      if (writer) writer->submit(std::filesystem::path(o.out) / ("bench_" + std::to_string(f.index % 4) + ".png"),
                                 std::move(f.rgba));
    };
    Clock::time_point t_start{};
    for (int64_t f = first; f < first + frames; ++f) {
      if (f == first + o.warmup) t_start = Clock::now();
      if (auto done = r.begin_frame(f)) consume(std::move(*done));
      auto t0 = Clock::now();
      glm::vec3 c = scene.evaluate(f / 30.0, staging);
      double fk = ms_since(t0);
      t0 = Clock::now();
      std::memcpy(r.crowd().skin_matrices(r.slot()).data(), staging.data(), staging.size() * sizeof(gpu::SkinMatrix));
      double up = ms_since(t0);
      if (record && f >= first + o.warmup) {
        row.fk += fk;
        row.upload += up;
      }
      r.submit_frame(scene.camera(c), look, uint32_t(count));
    }
    for (FinishedFrame& f : r.finish()) consume(std::move(f));
    if (writer) writer->finish();
    if (record && measured > 0) {
      row.draw /= measured;
      row.readback_gpu /= measured;
      row.readback_cpu /= measured;
    }
    return ms_since(t_start) / (frames - o.warmup);
  };

  const int n = o.frames - o.warmup;
  row.wall_render = run(o.frames, 0, nullptr, true);
  row.fk /= n;
  row.upload /= n;
  PngSequenceWriter writer(o.width, o.height, o.png_level, o.png_threads);
  row.wall_export = run(o.frames, o.frames, &writer, false);
  row.encode = writer.busy_seconds() * 1000.0 / writer.frames_written();
  return row;
}

// 0, or 1 after printing how many validation messages the run gave (tests run with validation on).
int validated_exit(const vk::Context& ctx) {
  if (ctx.validation_message_count() == 0) return kExitOk;
  std::fprintf(stderr, "crowdsynth: error: %llu Vulkan validation messages\n",
               static_cast<unsigned long long>(ctx.validation_message_count()));
  return kExitFailure;
}

int run_bench(const BenchOptions& o) {
  if (o.frames <= o.warmup) throw InputError("bench: --frames must exceed --warmup");
  if (o.ceilings_only && o.pipeline != "gpu")
    throw InputError("bench: --ceilings measures the device alone and takes no --pipeline cpu");
  if (!o.ceilings_only) {
    // An unwritable scratch folder (a read-only mount, /proc) is a runtime failure, exit 1,
    // reported with its reason before any Vulkan work.
    const std::string failure = "--out: cannot create " + o.out;
    check_folder_writable(o.out, failure);
    std::error_code ec;
    std::filesystem::create_directories(o.out, ec);
    if (ec || !std::filesystem::is_directory(o.out))
      throw std::runtime_error(failure +
                               (ec ? ": " + ec.message() : std::string(": it is not a folder")));
  }
  vk::ContextOptions copts;
  copts.device_name = o.device;
  vk::Context ctx(vk::options_from_environment(copts));
  if (o.ceilings_only) {
    bench_ceilings(ctx, o);
    return validated_exit(ctx);
  }
  if (o.pipeline == "gpu") {
    if (!o.bvh.empty()) throw InputError("bench: --bvh needs --pipeline cpu (BVH playback is animated on the CPU)");
    GpuBenchOptions g = o.gpu;
    g.frames = o.frames;
    g.warmup = o.warmup;
    g.width = o.width;
    g.height = o.height;
    g.samples = o.samples;
    if (!o.counts_given) g.counts = GpuBenchOptions{}.counts; else g.counts = o.counts;
    {
      const SynergyModel model = decode_model(default_model_bytes(), "embedded default model");
      for (int count : g.counts) check_gpu_crowd_fits(ctx, model, uint64_t(count), "--counts " + std::to_string(count));
    }
    if (o.no_ceilings) {
      run_gpu_bench(ctx, g);
    } else {
      const DeviceCeilings ceilings = bench_ceilings(ctx, o);
      run_gpu_bench(ctx, g, &ceilings);
    }
    return validated_exit(ctx);
  }
  std::printf("crowdsynth bench: %s, %s, %dx%d, %dx MSAA, %d measured frames (+%d warm-up), PNG level %d on %d threads\n\n",
              ctx.info().name.c_str(), o.bvh.empty() ? "default synergy model" : o.bvh.c_str(), o.width, o.height, o.samples, o.frames - o.warmup, o.warmup,
              o.png_level, o.png_threads);
  std::printf("| characters | triangles | CPU FK ms | upload ms | GPU draw ms | readback ms (GPU+CPU) | PNG encode ms (worker) | frame ms (render) | frame ms (render + PNG) |\n");
  std::printf("|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  {
    // Every size against the storage-buffer range before any crowd is built (the CPU path
    // uploads all skin matrices into one buffer).
    const int joints = o.bvh.empty() ? decode_model(default_model_bytes(), "embedded default model").skeleton.joint_count()
                                     : clip_poses_from_bvh(load_bvh(o.bvh)).skeleton.joint_count();
    const uint64_t limit = CrowdRenderer::max_instances(ctx, joints);
    for (int count : o.counts)
      if (uint64_t(count) > limit)
        throw InputError("--counts " + std::to_string(count) + ": at most " + std::to_string(limit) +
                         " characters fit this device's " + std::to_string(ctx.info().max_storage_buffer_range >> 20) +
                         " MiB storage-buffer range with " + std::to_string(joints) + " joints each");
  }
  for (int count : o.counts) {
    Row r = bench_count(ctx, o, count);
    std::printf("| %d | %.2fM | %.2f | %.2f | %.1f | %.1f + %.1f | %.1f | %.1f | %.1f |\n", r.count,
                r.triangles / 1e6, r.fk, r.upload, r.draw, r.readback_gpu, r.readback_cpu, r.encode,
                r.wall_render, r.wall_export);
    std::fflush(stdout);
  }
  std::printf("\nframe ms (render) is wall time per frame with two frames in flight; (render + PNG) adds\n"
              "encoding on the worker threads, overlapped with rendering.\n");
  return kExitOk;
}

}  // namespace

Command add_bench_command(CLI::App& parent) {
  auto o = std::make_shared<BenchOptions>();
  CLI::App* sub = parent.add_subcommand(
      "bench", "Frame-time breakdown of the offscreen renderer, and each GPU pass against the device's ceilings");
  sub->add_option("--pipeline", o->pipeline,
                  "gpu: animation, culling and LOD on the GPU (default); cpu: CPU animation, all characters drawn "
                  "at full detail, with PNG export")
      ->check(CLI::IsMember({"gpu", "cpu"}))
      ->capture_default_str();
  sub->add_option("--camera-distance", o->gpu.camera_distance, "GPU pipeline: camera distance from the crowd centre (m)")
      ->check(finite_range(1.0, 10000.0))
      ->capture_default_str();
  sub->add_option("--skinning", o->gpu.skinning,
                  "GPU pipeline: skinning paths to measure, each size with each (compute: once per frame into the "
                  "vertex pool; vertex: in the vertex shader of every draw, the default)")
      ->delimiter(',')
      ->check(CLI::IsMember({"compute", "vertex"}))
      ->capture_default_str();
  sub->add_option("--cpu-steps", o->gpu.cpu_steps, "GPU pipeline: CPU reference steps per size")
      ->check(integer_range(1, 1000))
      ->capture_default_str();
  CLI::Option* ceilings = sub->add_flag(
      "--ceilings", o->ceilings_only,
      "Measure only the device's ceilings (GPU timestamps, a few seconds): triangles/s of a depth-only and of an "
      "empty-fragment draw, fill rate, a D32 2048x2048 clear, the frame target's clear and MSAA resolve, store-only "
      "compute bytes/s, RK4 + LUT characters/s. "
      "Without it the GPU bench measures them first and ends with a pass / ceiling table");
  CLI::Option* no_ceilings = sub->add_flag("--no-ceilings", o->no_ceilings,
                                           "GPU pipeline: skip the ceilings and the pass / ceiling table");
  ceilings->excludes(no_ceilings);
  sub->add_option("--ceiling-ms", o->ceiling_ms, "GPU time each ceiling's runs are sized to (ms)")
      ->check(finite_range(1.0, 1000.0))
      ->capture_default_str();
  sub->add_option("--bvh", o->bvh, "Play back a BVH clip instead of the default model")
      ->check(CLI::ExistingFile)
      ->excludes(ceilings);
  sub->add_option("--counts", o->counts, "Crowd sizes to measure (default: 1000,10000,100000 for gpu, 100,1000,5000 for cpu)")
      ->delimiter(',')
      ->check(integer_range(1, 1000000))
      ->each([o](const std::string&) { o->counts_given = true; })
      ->excludes(ceilings);
  sub->add_option("--frames", o->frames, "Frames per size, including warm-up")->check(integer_range(2, 100000))->capture_default_str();
  sub->add_option("--warmup", o->warmup, "Warm-up frames not measured")->check(integer_range(0, 1000))->capture_default_str();
  sub->add_option("--width", o->width, "Image width")->check(integer_range(16, 8192))->capture_default_str();
  sub->add_option("--height", o->height, "Image height")->check(integer_range(16, 8192))->capture_default_str();
  sub->add_option("--samples", o->samples, "MSAA samples")->check(CLI::IsMember({1, 2, 4, 8}))->capture_default_str();
  sub->add_option("--png-level", o->png_level, "PNG zlib level")->check(integer_range(0, 9))->capture_default_str();
  sub->add_option("--png-threads", o->png_threads, "PNG encoder threads")->check(integer_range(1, 64))->capture_default_str();
  sub->add_option("--device", o->device, "Vulkan device name (substring)");
  sub->add_option("--out", o->out, "Scratch folder for the PNG export pass")->check(non_empty_path())->capture_default_str();
  return {sub, [o] { return run_bench(*o); }};
}

}  // namespace crowdsynth
