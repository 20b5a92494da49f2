// `crowdsynth render`: renders a crowd offscreen to a PNG sequence.
#include <cstdio>
#include <filesystem>
#include <optional>
#include <regex>
#include <string>

#include "app/command.h"
#include "app/render_scene.h"
#include "app/scene_run.h"
#include "app/progress.h"
#include "io/input_error.h"
#include "io/png_writer.h"
#include "render/offscreen_renderer.h"
#include "vk/context.h"

namespace crowdsynth {
namespace {

struct RenderOptions {
  std::string bvh;
  std::string scene;
  std::string animation = "gpu";
  bool count_given = false;
  std::string model;
  std::string styles;
  int count = 100;
  int frames = 90;
  std::string out = "out/render";
  int width = 1280;
  int height = 720;
  double fps = 30.0;
  int samples = 4;
  std::string device;
  uint64_t seed = 1;
  int png_level = 3;
  int png_threads = 2;
  bool validation = false;
};

// Removes frame_NNNNN.png files (and stale .tmp) a previous run left, so the folder holds
// exactly this run's sequence. Other files are left alone.
int remove_old_frames(const std::filesystem::path& dir) {
  static const std::regex pattern(R"(frame_\d{5,}\.png(\.tmp)?)");
  int removed = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.is_regular_file() && std::regex_match(e.path().filename().string(), pattern)) {
      std::filesystem::remove(e.path());
      ++removed;
    }
  }
  return removed;
}

std::filesystem::path frame_path(const std::filesystem::path& dir, int64_t index) {
  char name[32];
  std::snprintf(name, sizeof(name), "frame_%05lld.png", static_cast<long long>(index));
  return dir / name;
}

int run_render(const RenderOptions& o) {
  // --bvh: a clip on a grid; --scene (or no crowd flag at all: the embedded default scene): the
  // crowd simulation; --model/--styles alone: the model's walkers on a grid (as before scenes).
  if (!o.bvh.empty() && !o.scene.empty()) throw InputError("--bvh and --scene cannot be combined");
  const bool grid = !o.model.empty() || !o.styles.empty();
  const bool scene_run = o.bvh.empty() && (!o.scene.empty() || !grid);
  const bool gpu_scene = scene_run && o.animation == "gpu";
  // The GPU scene needs the device first (its animation lives there); the others are built first so
  // that a bad input file is reported before any Vulkan work.
  std::optional<vk::Context> context;  // declared first: destroyed after the scene's GPU objects
  std::optional<RenderScene> built;
  if (!gpu_scene)
    built = !o.bvh.empty() ? make_bvh_scene(o.bvh, o.count, o.seed)
            : scene_run    ? make_scene_render(o.scene, o.model, o.count_given ? o.count : 0)
                           : make_model_scene(o.model, o.count, o.seed, o.styles);
  vk::ContextOptions copts;
  copts.device_name = o.device;
  copts.validation = o.validation;
  context.emplace(vk::options_from_environment(copts));
  vk::Context& ctx = *context;
  if (gpu_scene) built = make_gpu_scene_render(ctx, o.scene, o.model, o.count_given ? o.count : 0);
  // The output folder only once every input has loaded: bad input leaves nothing behind.
  const std::filesystem::path out(o.out);
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec || !std::filesystem::is_directory(out))
    throw std::runtime_error("cannot create output folder " + out.string() + (ec ? ": " + ec.message() : ""));
  RenderScene& scene = *built;
  const int count = scene.count;
  std::fprintf(stderr, "device: %s; %s; %d characters, %zu triangles each, %d joints; %dx%d, %dx MSAA\n",
               ctx.info().name.c_str(), scene.description.c_str(), count, scene.mesh.triangle_count(),
               scene.joint_count, o.width, o.height, o.samples);

  OffscreenRendererDesc rdesc{uint32_t(o.width), uint32_t(o.height), uint32_t(o.samples),
                              scene.submit ? 1u : uint32_t(count)};
  OffscreenRenderer renderer(ctx, scene.mesh, scene.joint_count, rdesc);
  if (!scene.submit)
    for (uint32_t s = 0; s < OffscreenRenderer::kFramesInFlight; ++s) scene.write_instances(renderer.crowd().instances(s));

  if (int n = remove_old_frames(out)) std::fprintf(stderr, "removed %d frames of an earlier run in %s\n", n, out.c_str());
  PngSequenceWriter writer(o.width, o.height, o.png_level, o.png_threads);
  Progress progress("render", o.frames);
  SceneLook look;
  int64_t done = 0;
  auto hand_over = [&](FinishedFrame&& f) {
    writer.submit(frame_path(out, f.index), std::move(f.rgba));
    progress.update(++done);
  };
  for (int64_t f = 0; f < o.frames; ++f) {
    if (auto finished = renderer.begin_frame(f)) hand_over(std::move(*finished));
    if (scene.submit) {
      scene.submit(renderer, f / o.fps);
      continue;
    }
    glm::vec3 centroid = scene.evaluate(f / o.fps, renderer.crowd().skin_matrices(renderer.slot()));
    const Camera camera = scene.camera_path ? scene.camera_path(f / o.fps) : scene.camera(centroid);
    renderer.submit_frame(camera, look, uint32_t(count));
  }
  for (FinishedFrame& f : renderer.finish()) hand_over(std::move(f));
  writer.finish();
  progress.finish();
  if (ctx.validation_message_count() > 0) {
    std::fprintf(stderr, "crowdsynth: error: %llu Vulkan validation messages\n",
                 static_cast<unsigned long long>(ctx.validation_message_count()));
    return kExitFailure;
  }
  std::printf("wrote %d frames to %s\n", o.frames, std::filesystem::absolute(out).c_str());
  return kExitOk;
}

}  // namespace

Command add_render_command(CLI::App& parent) {
  auto o = std::make_shared<RenderOptions>();
  CLI::App* sub = parent.add_subcommand("render", "Render a crowd offscreen to a PNG sequence");
  sub->add_option("--model", o->model, "Synergy model file (default: the embedded default model)")->check(CLI::ExistingFile);
  sub->add_option("--styles", o->styles, "Comma-separated model styles, assigned in turn (default: all)");
  sub->add_option("--animation", o->animation,
                  "Scenes: gpu (compute passes, culling and LOD; the default) or cpu (the CPU reference animation, "
                  "every character drawn at full detail)")
      ->check(CLI::IsMember({"gpu", "cpu"}))
      ->capture_default_str();
  sub->add_option("--scene", o->scene, "Crowd scene (JSON, docs/scenes.md); the default without --bvh/--model/--styles is the embedded default scene")->check(CLI::ExistingFile);
  sub->add_option("--bvh", o->bvh, "Play back a BVH clip (looping) instead of the model")->check(CLI::ExistingFile);
  sub->add_option("--count", o->count, "Number of characters (with a scene: rescales its groups to about this many)")->check(CLI::Range(1, 1000000))->capture_default_str();
  sub->add_option("--frames", o->frames, "Number of frames")->check(CLI::Range(1, 10000000))->capture_default_str();
  sub->add_option("--out", o->out, "Output folder for frame_NNNNN.png")->capture_default_str();
  sub->add_option("--width", o->width, "Image width")->check(CLI::Range(16, 8192))->capture_default_str();
  sub->add_option("--height", o->height, "Image height")->check(CLI::Range(16, 8192))->capture_default_str();
  sub->add_option("--fps", o->fps, "Frames per second of animation time")->check(CLI::Range(1.0, 1000.0))->capture_default_str();
  sub->add_option("--samples", o->samples, "MSAA samples (1, 2, 4, 8)")->check(CLI::IsMember({1, 2, 4, 8}))->capture_default_str();
  sub->add_option("--device", o->device, "Vulkan device name (substring), e.g. llvmpipe");
  sub->add_option("--seed", o->seed, "Seed for placement, time offsets and tints")->capture_default_str();
  sub->add_option("--png-level", o->png_level, "PNG zlib level")->check(CLI::Range(0, 9))->capture_default_str();
  sub->add_option("--png-threads", o->png_threads, "PNG encoder threads")->check(CLI::Range(1, 64))->capture_default_str();
  sub->add_flag("--validation", o->validation, "Enable Vulkan validation layers (fail on any message)");
  return {sub, [o, sub] {
            o->count_given = sub->count("--count") > 0;
            return run_render(*o);
          }};
}

}  // namespace crowdsynth
