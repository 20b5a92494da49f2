// `crowdsynth simulate`: runs a scene without rendering and reports its metrics, or (--out)
// records the state every output frame needs for `render --state` (io/crowd_state.h).
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <cstring>
#include <cerrno>
#include <string_view>
#include <string>

#include "anim/humanoid_mesh.h"
#include "app/command.h"
#include "app/interrupt.h"
#include "app/output_check.h"
#include "app/progress.h"
#include "app/scene_run.h"
#include "base/input_error.h"
#include "crowd/scene_bodies.h"
#include "crowd/scene_runner.h"
#include "gpu/gpu_crowd_animation.h"
#include "io/atomic_file.h"
#include "io/crowd_state.h"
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
  std::string out;
  double fps = 30.0;
  int64_t frames = 0;  // 0: seconds x fps
  bool validation = false;
  bool fps_given = false;
};

// --out's flags against the others, the output path and the model and scene files, all before any
// Vulkan work; InputError naming the flag or file.
void check_record_inputs(const SimulateOptions& o, bool animation_given) {
  if (animation_given && o.animation != "gpu")
    throw InputError("--out records the GPU animation (what render draws); --animation " + o.animation +
                     " cannot be combined with it");
  if (!o.metrics.empty()) throw InputError("--out and --metrics cannot be combined (record first, measure separately)");
  if (o.series) throw InputError("--series needs --metrics, not --out");
  if (o.threads != 1) throw InputError("--threads does not apply to --out (the recording runs on one thread)");
  // A missing or unwritable folder (a read-only mount, /proc) is reported before any Vulkan work.
  check_output_file(o.out, "--out");
  // Bad model or scene files are reported before any Vulkan work.
  const SynergyModel model = load_model_or_default(o.model);
  (void)load_scene_or_default(o.scene, model, o.count);
}

// The recording's header: sizes from the run, `frames` frames at --fps, and the fingerprints
// render --state checks its --model and --scene against.
CrowdStateHeader record_header(const SimulateOptions& o, const GpuSceneRun& run, int64_t frames) {
  CrowdStateHeader h;
  h.characters = uint32_t(run.scene.count());
  h.styles = uint32_t(run.model.styles.size());
  h.sources = run.model.sources;
  h.joints = uint32_t(run.model.skeleton.joint_count());
  h.frames = uint64_t(frames);
  h.fps = o.fps;
  h.model_fingerprint = model_fingerprint(o.model);
  h.scene_fingerprint = scene_fingerprint(o.scene, o.count);
  return h;
}

// Each character's upper and lower tint, as the scene set them up.
std::vector<CrowdStateTint> record_tints(const CrowdSetup& setup, int characters) {
  std::vector<CrowdStateTint> tints(static_cast<size_t>(characters));
  for (size_t c = 0; c < tints.size(); ++c) tints[c] = {setup.tint_upper[c], setup.tint_lower[c]};
  return tints;
}

// Runs the scene to `t` and fills `frame` with its controls, blends, oscillator state and camera.
void capture_record_frame(GpuSceneRun& run, double t, CrowdStateFrame& frame) {
  run.run_until(t);
  GpuCrowdAnimation& a = *run.animation;
  a.drain();
  GpuCrowdAnimation::Snapshot snap = a.snapshot();
  std::span<CharacterControl> controls = a.controls();
  frame.gait.resize(controls.size());
  frame.plants.resize(8 * controls.size());
  for (size_t c = 0; c < controls.size(); ++c) {
    frame.controls[c] = glm::vec4(controls[c].position, controls[c].heading, controls[c].cadence_hz);
    frame.gait[c] = controls[c].gait;
    for (size_t f = 0; f < 2; ++f) {
      const FootPlant& p = controls[c].plant[f];
      frame.plants[8 * c + 4 * f] = p.target.x;
      frame.plants[8 * c + 4 * f + 1] = p.target.y;
      frame.plants[8 * c + 4 * f + 2] = p.weight;
      frame.plants[8 * c + 4 * f + 3] = p.clear;
    }
  }
  frame.blends.assign(a.blends().begin(), a.blends().end());
  frame.y = std::move(snap.y);
  frame.ydot = std::move(snap.ydot);
  const Camera camera = run.camera(t);
  frame.camera_position = camera.position;
  frame.camera_target = camera.target;
  frame.camera_fov_degrees = camera.fov_y_degrees;
}

// --out: the scene on the GPU animation exactly as `render --scene` runs it (make_gpu_scene_run),
// one state record per output frame f at t = f / fps, taken after the simulation reached t.
int run_record(const SimulateOptions& o, bool animation_given) {
  check_record_inputs(o, animation_given);
  vk::ContextOptions copts;
  copts.device_name = o.device;
  copts.validation = o.validation;
  vk::Context ctx(vk::options_from_environment(copts));
  std::fprintf(stderr, "device: %s\n", ctx.info().name.c_str());
  {
    const SynergyModel model = load_model_or_default(o.model);
    const Scene scene = load_scene_or_default(o.scene, model, o.count);
    check_gpu_crowd_fits(ctx, model, uint64_t(scene.count()),
                         o.count > 0 ? "--count " + std::to_string(o.count) : scene.source);
  }
  std::unique_ptr<GpuSceneRun> run = make_gpu_scene_run(ctx, o.scene, o.model, o.count);
  const double seconds = o.seconds > 0.0 ? o.seconds : run->scene.duration;
  const int64_t frames = o.frames > 0 ? o.frames : std::max<int64_t>(1, int64_t(std::floor(seconds * o.fps + 1e-6)));
  const int n = run->scene.count();
  // Body types and sizes (version 2): render --state rebuilds the bodies from these.
  CrowdStateWriter writer(o.out, record_header(o, *run, frames), record_tints(run->runner->setup(), n),
                          record_bodies(run->bodies));
  CrowdStateFrame frame;
  frame.controls.resize(size_t(n));
  InterruptScope interrupts;
  Progress progress("record", frames);
  const auto t0 = std::chrono::steady_clock::now();
  for (int64_t f = 0; f < frames; ++f) {
    if (interrupt_signal()) {
      std::fprintf(stderr, "crowdsynth: interrupted by %s; no state file written\n", signal_name(interrupt_signal()));
      return interrupted_exit_code(interrupt_signal());
    }
    capture_record_frame(*run, double(f) / o.fps, frame);  // t as render's frame loop
    writer.add(frame);
    progress.update(f + 1);
  }
  progress.finish();
  if (ctx.validation_message_count() > 0) {
    std::fprintf(stderr, "crowdsynth: error: %llu Vulkan validation messages\n",
                 static_cast<unsigned long long>(ctx.validation_message_count()));
    return kExitFailure;
  }
  writer.finish();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("wrote %lld frames of %d characters at %g fps to %s (%llu bytes, %.1f s wall)\n",
              static_cast<long long>(frames), n, o.fps, o.out.c_str(),
              static_cast<unsigned long long>(std::filesystem::file_size(o.out)), wall);
  return kExitOk;
}

int run_simulate(const SimulateOptions& o) {
  if (o.out.empty() && o.frames > 0) throw InputError("--frames needs --out (the number of recorded frames)");
  if (o.out.empty() && o.fps_given) throw InputError("--fps needs --out (the recording's frame rate)");
  if (!o.metrics.empty()) check_output_file(o.metrics, "--metrics");  // before the simulation, not after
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
    check_gpu_crowd_fits(*context, model, uint64_t(scene.count()),
                         o.count > 0 ? "--count " + std::to_string(o.count) : scene.source);
    sim.feedback_lag = 1;
    const vk::Context* ctx = &*context;
    factory = [ctx, &model, &scene](const CrowdSetup& setup, std::span<const glm::mat4>) -> std::unique_ptr<CrowdAnimation> {
      // The groups' characters and sizes, as the CPU animation and the renderer use them.
      const CrowdBodies bodies = make_scene_bodies(scene, model, make_humanoid_mesh(model.skeleton)).bodies;
      return std::make_unique<GpuCrowdAnimation>(*ctx, model, bodies, setup.controls, setup.blends, setup.phase);
    };
  }
  std::optional<SceneRunner> built;
  try {
    built.emplace(scene, model, /*measure=*/true, sim, factory);
  } catch (const InputError& e) {
    // A rescaled scene's limits (placement, buffer sizes) are --count's doing: say so.
    if (o.count > 0 && std::string_view(e.what()).rfind("--count", 0) != 0)
      throw InputError("--count " + std::to_string(o.count) + ": " + e.what());
    throw;
  }
  SceneRunner& runner = *built;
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
  sub->add_option("--metrics", o->metrics, "Write the metrics as JSON to this file")->check(non_empty_path());
  sub->add_option("--seconds", o->seconds, "Simulated seconds (default: the scene's duration)")->check(finite_range(1e-3, 36000.0));
  sub->add_option("--count", o->count, "Rescale the scene's groups to about this many characters")->check(integer_range(1, 1000000));
  sub->add_option("--threads", o->threads, "Navigation threads (results do not depend on it)")->check(integer_range(1, 64))->capture_default_str();
  sub->add_option("--animation", o->animation,
                  "cpu (the CPU reference animation; measures the joint-angle jerk) or gpu (Vulkan compute, feedback "
                  "one step late; the jerk is not measured)")
      ->check(CLI::IsMember({"gpu", "cpu"}))
      ->capture_default_str();
  sub->add_option("--device", o->device, "With --animation gpu: Vulkan device name (substring), e.g. llvmpipe");
  sub->add_flag("--series", o->series, "Include the order-parameter series and per-character arrival times in the JSON");
  sub->add_option("--out", o->out,
                  "Record the state of every output frame to this file for `render --state` (docs/farm.md); runs the "
                  "GPU animation as render does and writes no metrics")->check(non_empty_path());
  sub->add_option("--fps", o->fps, "With --out: output frames per second of scene time")
      ->check(finite_range(1.0, 1000.0))
      ->capture_default_str();
  sub->add_option("--frames", o->frames, "With --out: number of frames (default: --seconds or the duration x --fps)")
      ->check(integer_range(1, 10000000));
  sub->add_flag("--validation", o->validation, "With --out: enable Vulkan validation layers (fail on any message)");
  return {sub, [o, sub] {
            o->fps_given = sub->count("--fps") > 0;
            if (!o->out.empty()) return run_record(*o, sub->count("--animation") > 0);
            return run_simulate(*o);
          }};
}

}  // namespace crowdsynth
