// `crowdsynth simulate`: runs a scene without rendering and reports its metrics.
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "app/command.h"
#include "app/scene_run.h"
#include "crowd/scene_runner.h"
#include "anim/humanoid_mesh.h"
#include "crowd/scene_bodies.h"
#include "gpu/gpu_crowd_animation.h"
#include "io/atomic_file.h"
#include "vk/context.h"

namespace crowdsynth {
namespace {

struct SimulateOptions {
  std::string scene;
  std::string model;
  std::string metrics;
  std::string animation = "cpu";
  std::string device;
  double seconds = -1.0;
  int count = 0;
  int threads = 1;
  bool series = false;
};

int run_simulate(const SimulateOptions& o) {
  const SynergyModel model = load_model_or_default(o.model);
  const Scene scene = load_scene_or_default(o.scene, model, o.count);
  SimulationOptions sim;
  sim.threads = o.threads;
  // --animation gpu: the walking runs in Vulkan compute (GpuCrowdAnimation), its feedback one step
  // late. The context is declared before the runner, so it is destroyed after the animation.
  std::optional<vk::Context> context;
  AnimationFactory factory;
  if (o.animation == "gpu") {
    vk::ContextOptions copts;
    copts.device_name = o.device;
    context.emplace(vk::options_from_environment(copts));
    std::fprintf(stderr, "device: %s\n", context->info().name.c_str());
    sim.feedback_lag = 1;
    const vk::Context* ctx = &*context;
    factory = [ctx, &model, &scene](const CrowdSetup& setup, std::span<const glm::mat4>) -> std::unique_ptr<CrowdAnimation> {
      // The groups' characters and sizes, as the CPU animation and the renderer use them.
      const CrowdBodies bodies = make_scene_bodies(scene, model, make_humanoid_mesh(model.skeleton)).bodies;
      return std::make_unique<GpuCrowdAnimation>(*ctx, model, bodies, setup.controls, setup.blends, setup.phase);
    };
  }
  SceneRunner runner(scene, model, /*measure=*/true, sim, factory);
  const double seconds = o.seconds > 0.0 ? o.seconds : scene.duration;
  const auto t0 = std::chrono::steady_clock::now();
  runner.run_until(seconds);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const MetricsReport report = runner.report(scene.count() > 3000 ? 60 : 300);
  std::printf("%s", metrics_summary(report).c_str());
  std::fprintf(stderr, "simulated %.1f s in %.1f s wall (%s animation)\n", report.seconds, wall, o.animation.c_str());
  if (context && context->validation_message_count() > 0) {
    std::fprintf(stderr, "crowdsynth: error: %llu Vulkan validation messages\n",
                 static_cast<unsigned long long>(context->validation_message_count()));
    return kExitFailure;
  }
  if (!o.metrics.empty()) {
    const std::string json = metrics_json(report, o.series);
    write_file_atomic(o.metrics, std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(json.data()), json.size()));
    std::printf("wrote metrics to %s\n", o.metrics.c_str());
  }
  return kExitOk;
}

}  // namespace

Command add_simulate_command(CLI::App& parent) {
  auto o = std::make_shared<SimulateOptions>();
  CLI::App* sub = parent.add_subcommand("simulate", "Run a crowd scene without rendering and report its metrics");
  sub->add_option("--scene", o->scene, "Scene file (JSON, docs/scenes.md; default: the embedded default scene)")
      ->check(CLI::ExistingFile);
  sub->add_option("--model", o->model, "Synergy model file (default: the embedded default model)")->check(CLI::ExistingFile);
  sub->add_option("--metrics", o->metrics, "Write the metrics as JSON to this file");
  sub->add_option("--seconds", o->seconds, "Simulated seconds (default: the scene's duration)")->check(CLI::Range(1e-3, 36000.0));
  sub->add_option("--count", o->count, "Rescale the scene's groups to about this many characters")->check(CLI::Range(1, 1000000));
  sub->add_option("--threads", o->threads, "Navigation threads (results do not depend on it)")->check(CLI::Range(1, 64))->capture_default_str();
  sub->add_option("--animation", o->animation,
                  "cpu (the CPU reference animation; measures the joint-angle jerk) or gpu (Vulkan compute, feedback "
                  "one step late; the jerk is not measured)")
      ->check(CLI::IsMember({"gpu", "cpu"}))
      ->capture_default_str();
  sub->add_option("--device", o->device, "With --animation gpu: Vulkan device name (substring), e.g. llvmpipe");
  sub->add_flag("--series", o->series, "Include the order-parameter series and per-character arrival times in the JSON");
  return {sub, [o] { return run_simulate(*o); }};
}

}  // namespace crowdsynth
