// `crowdsynth render`: renders a crowd offscreen to a PNG sequence (resumable, see
// app/frame_folder.h) or streams it to ffmpeg as a video. SIGINT/SIGTERM stop after the frames
// in flight: a PNG sequence keeps its complete frames (exit 130/143), a video is discarded.
// --frames A:B renders frames A .. B-1 only (a render farm's share, docs/farm.md), from a
// recorded state (--state, nothing simulated) or by simulating the frames before A first.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string_view>
#include <string>

#include "anim/clip_playback.h"
#include "app/command.h"
#include "app/frame_folder.h"
#include "app/frame_stats.h"
#include "app/interrupt.h"
#include "app/output_check.h"
#include "app/progress.h"
#include "app/render_scene.h"
#include "app/scene_run.h"
#include "base/input_error.h"
#include "io/atomic_file.h"
#include "io/bvh.h"
#include "io/bvh_playback.h"
#include "io/png_writer.h"
#include "io/video_writer.h"
#include "render/crowd_renderer.h"
#include "render/offscreen_renderer.h"
#include "vk/check.h"
#include "vk/context.h"

namespace crowdsynth {
namespace {

struct RenderOptions {
  std::string bvh;
  std::string scene;
  std::string state;
  std::string frames_text = "90";
  bool fps_given = false;
  std::string animation = "gpu";
  bool count_given = false;
  bool out_given = false;
  std::string model;
  std::string styles;
  int count = 100;
  int64_t first = 0;   // --frames A:B: [first, frames); --frames N: [0, N)
  int64_t frames = 90;
  bool range = false;  // A:B given (the folder is shared with other ranges)
  std::string out = "out/render";
  std::string video;
  bool resume = false;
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

std::string number_text(double v) {
  char s[40];
  std::snprintf(s, sizeof(s), "%.17g", v);
  return s;
}

// What decides the bytes of the frames: a resumed sequence must match all of it.
RenderSettings render_settings(const RenderOptions& o, const std::string& device) {
  auto input = [](const std::string& path, const char* absent) {
    return path.empty() ? std::string(absent) : path + " (" + file_fingerprint(path) + ")";
  };
  return {{"crowdsynth", CROWDSYNTH_VERSION},
          {"bvh", input(o.bvh, "none")},
          {"scene", o.state.empty() ? input(o.scene, "embedded default") : std::string("none")},
          {"state", input(o.state, "none")},
          {"model", input(o.model, "embedded default")},
          {"styles", o.styles},
          {"animation", o.animation},
          {"count", o.count_given ? std::to_string(o.count) : "default"},
          {"width", std::to_string(o.width)},
          {"height", std::to_string(o.height)},
          {"fps", number_text(o.fps)},
          {"samples", std::to_string(o.samples)},
          {"seed", std::to_string(o.seed)},
          {"png_level", std::to_string(o.png_level)},
          {"device", device}};
}

// --frames N (frames 0 .. N-1) or A:B (frames A .. B-1, half-open as a Python slice; A < B).
void parse_frames(RenderOptions& o) {
  const std::string& t = o.frames_text;
  if (t.empty()) {  // --state without --frames: every recorded frame (set once the file is read)
    o.first = 0;
    o.frames = 0;
    return;
  }
  auto number = [&](const std::string& part) -> int64_t {
    if (part.empty() || part.size() > 8 || part.find_first_not_of("0123456789") != std::string::npos)
      throw InputError("--frames: expected N or A:B (whole numbers, frames A .. B-1), got '" + t + "'");
    return std::stoll(part);
  };
  const size_t colon = t.find(':');
  if (colon == std::string::npos) {
    o.first = 0;
    o.frames = number(t);
    if (o.frames < 1 || o.frames > 10000000) throw InputError("--frames: " + t + " is not in [1, 10000000]");
    return;
  }
  o.range = true;
  o.first = number(t.substr(0, colon));
  o.frames = number(t.substr(colon + 1));
  if (o.first >= o.frames)
    throw InputError("--frames " + t + ": the range A:B renders frames A .. B-1 and needs A < B");
  if (o.frames > 10000000) throw InputError("--frames " + t + ": B is past 10000000");
}

// The flags that need neither a file nor the device: --frames, and what --state and --video
// cannot be combined with (--video also needs an even size and ffmpeg). Returns the output folder.
std::filesystem::path check_render_flags(RenderOptions& o) {
  parse_frames(o);
  if (!o.state.empty()) {
    if (!o.scene.empty() || !o.bvh.empty() || !o.styles.empty())
      throw InputError("--state cannot be combined with --scene, --bvh or --styles (the recording is the scene)");
    if (o.count_given) throw InputError("--state cannot be combined with --count (the recording has its characters)");
    if (o.animation != "gpu") throw InputError("--state draws on the GPU animation; --animation " + o.animation + " cannot be combined with it");
  }
  const bool video = !o.video.empty();
  if (video && o.resume) throw InputError("--video and --resume cannot be combined (resume continues a PNG sequence)");
  if (video && o.out_given) throw InputError("--video and --out cannot be combined (a video is written instead of PNGs)");
  const std::filesystem::path out(video ? std::filesystem::path(o.video).parent_path() : std::filesystem::path(o.out));
  if (video) {
    video_container(o.video);  // bad extension: InputError before any work
    check_replaceable_output(o.video, "--video");  // a link, FIFO or device: refused before any work too
    if (o.width % 2 || o.height % 2)
      throw InputError("--video needs an even --width and --height (H.264 yuv420p), not " + std::to_string(o.width) +
                       "x" + std::to_string(o.height));
    if (find_program("ffmpeg").empty())
      throw std::runtime_error("--video needs ffmpeg, which is not on PATH (install it, e.g. with tools/setup, or "
                               "render a PNG sequence without --video)");
  }
  return out;
}

// The scene and the device it is drawn on: the context first, so that it is destroyed after the
// scene's GPU objects (load_render fills it in).
struct LoadedRender {
  std::optional<vk::Context> context;
  std::optional<RenderScene> built;
  bool from_state = false;
};

// --state's recording (its fps and frames checked against the flags), or the GPU-animated scene:
// both need the device first.
void load_device_scene(RenderOptions& o, vk::Context& ctx, bool from_state, std::optional<RenderScene>& built) {
  if (from_state) {
    StateRender state = make_state_render(ctx, o.state, o.model);
    if (o.fps_given && o.fps != state.fps)
      throw InputError("--fps " + number_text(o.fps) + ": " + o.state + " was recorded at " + number_text(state.fps) +
                       " fps (leave --fps out)");
    o.fps = state.fps;
    if (o.frames == 0) o.frames = int64_t(state.frames);
    if (uint64_t(o.frames) > state.frames)
      throw InputError("--frames " + o.frames_text + ": " + o.state + " has " + std::to_string(state.frames) +
                       " frames (0 .. " + std::to_string(state.frames - 1) + ")");
    state.check_frames(o.first, o.frames);  // every frame of the range is valid before anything is written
    built = std::move(state.scene);
  } else {
    try {
      built = make_gpu_scene_render(ctx, o.scene, o.model, o.count_given ? o.count : 0);
    } catch (const InputError& e) {
      // A rescaled scene's limits (buffer sizes, placement) are --count's doing: say so.
      if (o.count_given && std::string_view(e.what()).rfind("--count", 0) != 0)
        throw InputError("--count " + std::to_string(o.count) + ": " + e.what());
      throw;
    }
  }
}

// Every input loaded (where the path allows, before any Vulkan work, so that a bad file is
// reported first) and the device opened; then the output folder, so that bad input leaves
// nothing behind.
void load_render(RenderOptions& o, const std::filesystem::path& out, LoadedRender& loaded) {
  const bool video = !o.video.empty();
  std::optional<vk::Context>& context = loaded.context;
  std::optional<RenderScene>& built = loaded.built;
  // --bvh: a clip on a grid; --scene (or no crowd flag at all: the embedded default scene): the
  // crowd simulation; --model/--styles alone: the model's walkers on a grid (as before scenes).
  if (!o.bvh.empty() && !o.scene.empty()) throw InputError("--bvh and --scene cannot be combined");
  const bool grid = !o.model.empty() || !o.styles.empty();
  const bool from_state = !o.state.empty();
  const bool scene_run = !from_state && o.bvh.empty() && (!o.scene.empty() || !grid);
  const bool gpu_scene = from_state || (scene_run && o.animation == "gpu");
  // The GPU scene needs the device first (its animation lives there); the others are built first so
  // that a bad input file is reported before any Vulkan work.
  // The --bvh and --model/--styles grids: their file is read first (a bad one is reported before
  // any Vulkan work), the crowd is built only once the device has accepted its size (below).
  const bool cpu_grid = !gpu_scene && !scene_run;
  const int grid_joints = !cpu_grid ? 0
                          : !o.bvh.empty() ? clip_poses_from_bvh(load_bvh(o.bvh)).skeleton.joint_count()
                                           : load_model_or_default(o.model).skeleton.joint_count();
  // Both scene paths: the scene loads and its characters are placed before the device is opened,
  // and the CPU-animated scene is built only once the device has accepted its size (below).
  const ScenePrecheck scene_check =
      scene_run ? precheck_scene(o.scene, o.model, o.count_given ? o.count : 0) : ScenePrecheck{};
  // An output folder no file can be made in (a read-only mount, /proc) is refused before any
  // Vulkan work (the folder itself is made only once every input has loaded, below).
  check_folder_writable(out, video ? "--video: cannot write " + o.video
                                   : "cannot create output folder " + out.string());
  vk::ContextOptions copts;
  copts.device_name = o.device;
  copts.validation = o.validation;
  context.emplace(vk::options_from_environment(copts));
  vk::Context& ctx = *context;
  // `what` names what set the count: "--count N" by default.
  auto refuse_cpu_crowd = [&](int count, int joints, std::string what = {}) {
    const uint64_t limit = CrowdRenderer::max_instances(ctx, joints);
    if (what.empty()) what = "--count " + std::to_string(count);
    if (uint64_t(count) > limit)
      throw InputError(what + ": at most " + std::to_string(limit) +
                       " characters fit this device's " +
                       std::to_string(ctx.info().max_storage_buffer_range >> 20) +
                       " MiB storage-buffer range with " + std::to_string(joints) +
                       " joints each (the skin matrices of a CPU-animated crowd)");
  };
  if (cpu_grid) {
    refuse_cpu_crowd(o.count, grid_joints);  // before building 200,000 walkers (3 s, 300 MB)
    built = !o.bvh.empty() ? make_bvh_scene(o.bvh, o.count, o.seed) : make_model_scene(o.model, o.count, o.seed, o.styles);
  }
  // The CPU-animated paths (--bvh, --styles/--model grids, --animation cpu) upload every
  // character's skin matrices into one storage buffer: refused before the crowd is built.
  if (scene_run && !gpu_scene) {
    // A rescaled scene's refusal names --count; a scene's own count names the scene.
    refuse_cpu_crowd(scene_check.characters, scene_check.joints,
                     o.count_given
                         ? std::string()
                         : (o.scene.empty() ? std::string("embedded default scene") : o.scene) +
                               ": " + std::to_string(scene_check.characters) + " characters");
    built = make_scene_render(o.scene, o.model, o.count_given ? o.count : 0);
  }
  if (from_state || gpu_scene) load_device_scene(o, ctx, from_state, built);
  // The output folder only once every input has loaded: bad input leaves nothing behind.
  {
    std::error_code ec;
    if (!out.empty()) std::filesystem::create_directories(out, ec);
    if (ec || (!out.empty() && !std::filesystem::is_directory(out)))
      throw std::runtime_error("cannot create output folder " + out.string() + (ec ? ": " + ec.message() : ""));
  }
  loaded.from_state = from_state;
}

// The PNG folder of a sequence (not a video); returns the first frame to render, or nothing when
// --resume finds every frame of the run already written.
std::optional<int64_t> prepare_png_folder(const RenderOptions& o, const std::filesystem::path& out,
                                          const vk::Context& ctx) {
  // A fresh run replaces an earlier sequence; --resume checks that the folder's
  // sequence was made with the same settings and continues at its first missing frame.
  // A range run shares the folder with the other ranges: it touches only its own frames and
  // keeps its settings in render_A_B.json.
  const std::string manifest = o.range ? "render_" + std::to_string(o.first) + "_" + std::to_string(o.frames) + ".json"
                                       : std::string("render.json");
  auto first_missing = [&] {
    std::error_code ec;
    int64_t f = o.first;
    while (f < o.frames && std::filesystem::is_regular_file(frame_path(out, f), ec)) ++f;
    return f;
  };
  // The range's partly written frames, and with `complete` its finished ones too; returns how
  // many finished frames were removed.
  auto remove_range = [&](bool complete) {
    int n = 0;
    for (int64_t f = o.first; f < o.frames; ++f) {
      std::error_code ec;
      const std::filesystem::path p = frame_path(out, f);
      if (complete) n += std::filesystem::remove(p, ec) ? 1 : 0;
      std::filesystem::remove(p.string() + ".tmp", ec);
    }
    return n;
  };
  int64_t first = o.first;
  const RenderSettings settings = render_settings(o, ctx.info().name);
  {
    // A run killed while it wrote its manifest leaves <manifest>.tmp (write_file_atomic's
    // temporary): a stale temporary of every kind goes, on --resume as on a fresh run.
    std::error_code ec;
    const std::filesystem::path stale = out / (manifest + ".tmp");
    if (std::filesystem::is_regular_file(stale, ec) && std::filesystem::remove(stale, ec))
      std::fprintf(stderr, "removed the stale %s\n", stale.c_str());
  }
  if (o.resume) {
    check_render_manifest(out, settings, manifest);
    if (o.range) {
      remove_range(/*complete=*/false);
    } else if (int n = remove_partial_frames(out)) {
      std::fprintf(stderr, "removed %d partly written frames in %s\n", n, out.c_str());
    }
    first = first_missing();
    if (first == o.frames) {
      std::printf("nothing to resume: all %lld frames are in %s\n", static_cast<long long>(o.frames - o.first),
                  std::filesystem::absolute(out).c_str());
      return std::nullopt;
    }
  } else {
    if (int n = o.range ? remove_range(/*complete=*/true) : remove_frames(out))
      std::fprintf(stderr, "removed %d frames of an earlier run in %s\n", n, out.c_str());
    write_render_manifest(out, settings, manifest);
  }
  return first;
}

// Resume: the simulation is deterministic, so stepping it through the frames before `first` (same
// times, same order, nothing drawn) leaves it where the interrupted run was.
void resimulate(const RenderOptions& o, RenderScene& scene, int64_t first) {
  std::fprintf(stderr, "%s at frame %lld: re-simulating the frames before it\n", first > o.first ? "resuming" : "starting",
               static_cast<long long>(first));
  std::vector<gpu::SkinMatrix> scratch;
  if (!scene.advance) scratch.resize(size_t(scene.count) * size_t(scene.joint_count));
  for (int64_t f = 0; f < first && !interrupt_signal(); ++f) {
    if (scene.advance)
      scene.advance(f / o.fps);
    else
      scene.evaluate(f / o.fps, scratch);
  }
}

// The message of a run that lost its device at frame `f`, having completed `done` frames.
void report_device_lost(const RenderOptions& o, const std::filesystem::path& out, int64_t f, const char* what,
                        int64_t first, int64_t done) {
  if (!o.video.empty())
    std::fprintf(stderr, "crowdsynth: error: the Vulkan device was lost at frame %lld (%s); no video written\n",
                 static_cast<long long>(f), what);
  else if (done == 0)
    std::fprintf(stderr, "crowdsynth: error: the Vulkan device was lost at frame %lld (%s); no frame was completed\n",
                 static_cast<long long>(f), what);
  else
    std::fprintf(stderr,
                 "crowdsynth: error: the Vulkan device was lost at frame %lld (%s); frames %lld-%lld are complete "
                 "in %s (continue with the same command and --resume)\n",
                 static_cast<long long>(f), what, static_cast<long long>(o.first),
                 static_cast<long long>(first + done - 1), out.c_str());
}

// The message of a run interrupted by `sig` after `done` frames.
void report_interrupted(const RenderOptions& o, const std::filesystem::path& out, int sig, int64_t first,
                        int64_t done) {
  if (!o.video.empty())
    std::fprintf(stderr, "crowdsynth: interrupted by %s after %lld frames; no video written\n", signal_name(sig),
                 static_cast<long long>(done));
  else
    std::fprintf(stderr,
                 "crowdsynth: interrupted by %s; frames %lld-%lld are complete in %s (continue with the same "
                 "command and --resume)\n",
                 signal_name(sig), static_cast<long long>(o.first), static_cast<long long>(first + done - 1),
                 out.c_str());
}

// Renders frames [first, o.frames) of `scene` into the writers; the exit code.
int render_frames(const RenderOptions& o, const std::filesystem::path& out, vk::Context& ctx, RenderScene& scene,
                  bool from_state, int64_t first) {
  const bool video = !o.video.empty();
  const int count = scene.count;
  OffscreenRendererDesc rdesc{uint32_t(o.width), uint32_t(o.height), uint32_t(o.samples),
                              scene.submit ? 1u : uint32_t(count)};
  OffscreenRenderer renderer(ctx, scene.mesh, scene.joint_count, rdesc);
  if (!scene.submit)
    for (uint32_t s = 0; s < OffscreenRenderer::kFramesInFlight; ++s) scene.write_instances(renderer.crowd().instances(s));

  InterruptScope interrupts;
  if (first > 0 && !from_state) resimulate(o, scene, first);

  std::optional<PngSequenceWriter> pngs;
  std::optional<VideoWriter> movie;
  if (video)
    movie.emplace(o.video, VideoSettings{o.width, o.height, o.fps});
  else
    pngs.emplace(o.width, o.height, o.png_level, o.png_threads);
  Progress progress(video ? "render (video)" : "render", o.frames - first);
  SceneLook look;
  int64_t done = 0;
  FrameStats stats(size_t(o.frames - first));
  auto hand_over = [&](FinishedFrame&& f) {
    stats.add_gpu(f.gpu);
    if (movie)
      movie->submit(std::move(f.rgba));
    else
      pngs->submit(frame_path(out, f.index), std::move(f.rgba));
    progress.update(++done);
  };
  const auto t0 = std::chrono::steady_clock::now();
  int64_t f = first;
  // A lost device (VK_ERROR_DEVICE_LOST from a submission or a wait) ends the run: the frames
  // already handed to the writers are completed, the ones in flight are gone.
  try {
  for (; f < o.frames && !interrupt_signal(); ++f) {
    if (auto finished = renderer.begin_frame(f)) hand_over(std::move(*finished));
    const auto t_frame = std::chrono::steady_clock::now();
    if (scene.submit) {
      scene.submit(renderer, f / o.fps);
    } else {
      glm::vec3 centroid = scene.evaluate(f / o.fps, renderer.crowd().skin_matrices(renderer.slot()));
      const Camera camera = scene.camera_path ? scene.camera_path(f / o.fps) : scene.camera(centroid);
      renderer.submit_frame(camera, look, uint32_t(count));
    }
    stats.add_cpu(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_frame).count());
  }
  // The frames in flight are finished and written even when interrupted.
  for (FinishedFrame& fin : renderer.finish()) hand_over(std::move(fin));
  } catch (const vk::VulkanError& e) {
    if (e.result() != VK_ERROR_DEVICE_LOST) throw;
    if (pngs) pngs->finish();
    if (movie) movie->abandon();
    progress.finish();
    report_device_lost(o, out, f, e.what(), first, done);
    return kExitFailure;
  }
  const int sig = interrupt_signal();
  if (pngs) pngs->finish();
  if (movie && sig) movie->abandon();
  if (movie && !sig) movie->finish();
  progress.finish();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (ctx.validation_message_count() > 0) {
    std::fprintf(stderr, "crowdsynth: error: %llu Vulkan validation messages\n",
                 static_cast<unsigned long long>(ctx.validation_message_count()));
    return kExitFailure;
  }
  if (sig) {
    report_interrupted(o, out, sig, first, done);
    return interrupted_exit_code(sig);
  }
  std::printf("wrote %lld frames to %s (%.1f ms per frame)\n", static_cast<long long>(done),
              std::filesystem::absolute(video ? std::filesystem::path(o.video) : out).c_str(),
              done ? 1e3 * seconds / double(done) : 0.0);
  if (const std::string s = stats.summary(); !s.empty()) std::printf("%s\n", s.c_str());
  return kExitOk;
}

int run_render(RenderOptions& o) {
  const std::filesystem::path out = check_render_flags(o);
  LoadedRender loaded;  // (vk::Context is not movable)
  load_render(o, out, loaded);
  int64_t first = o.first;
  if (o.video.empty()) {
    const std::optional<int64_t> missing = prepare_png_folder(o, out, *loaded.context);
    if (!missing) return kExitOk;
    first = *missing;
  }
  const vk::Context& ctx = *loaded.context;
  const RenderScene& scene = *loaded.built;
  std::fprintf(stderr, "device: %s; %s; %d characters, %zu triangles each, %d joints; %dx%d, %dx MSAA\n",
               ctx.info().name.c_str(), scene.description.c_str(), scene.count, scene.mesh.triangle_count(),
               scene.joint_count, o.width, o.height, o.samples);
  return render_frames(o, out, *loaded.context, *loaded.built, loaded.from_state, first);
}

}  // namespace

Command add_render_command(CLI::App& parent) {
  auto o = std::make_shared<RenderOptions>();
  CLI::App* sub = parent.add_subcommand("render", "Render a crowd offscreen to a PNG sequence or a video");
  sub->add_option("--model", o->model, "Synergy model file (default: the embedded default model)")->check(CLI::ExistingFile);
  sub->add_option("--styles", o->styles, "Comma-separated model styles, assigned in turn (default: all)")->check(name_list());
  sub->add_option("--animation", o->animation,
                  "Scenes: gpu (compute passes, culling and LOD; the default) or cpu (the CPU reference animation, "
                  "every character drawn at full detail)")
      ->check(CLI::IsMember({"gpu", "cpu"}))
      ->capture_default_str();
  sub->add_option("--scene", o->scene, "Crowd scene (JSON, docs/scenes.md); the default without --bvh/--model/--styles is the embedded default scene")->check(CLI::ExistingFile);
  sub->add_option("--bvh", o->bvh, "Play back a BVH clip (looping) instead of the model")->check(CLI::ExistingFile);
  sub->add_option("--count", o->count, "Number of characters (with a scene: rescales its groups to about this many)")->check(integer_range(1, 1000000))->capture_default_str();
  sub->add_option("--frames", o->frames_text,
                  "N: frames 0 .. N-1 (default 90; with --state: all recorded frames); A:B: frames A .. B-1 only, "
                  "named as in the full sequence (a render farm's share; docs/farm.md)");
  sub->add_option("--state", o->state, "Render a recording of `simulate --out` (no simulation; docs/farm.md)")
      ->check(CLI::ExistingFile);
  sub->add_option("--out", o->out, "Output folder for frame_NNNNN.png (and render.json, the settings --resume checks)")->check(non_empty_path())->capture_default_str();
  sub->add_option("--video", o->video,
                  "Write a video through ffmpeg instead of PNG frames: H.264 (.mp4, .mov or .mkv) or VP9 (.webm), yuv420p BT.709 at --fps")->check(non_empty_path());
  sub->add_flag("--resume", o->resume,
                "Continue an interrupted PNG sequence in --out (same settings) at its first missing frame");
  sub->add_option("--width", o->width, "Image width")->check(integer_range(16, 8192))->capture_default_str();
  sub->add_option("--height", o->height, "Image height")->check(integer_range(16, 8192))->capture_default_str();
  sub->add_option("--fps", o->fps, "Frames per second of animation time")->check(finite_range(1.0, 1000.0))->capture_default_str();
  sub->add_option("--samples", o->samples, "MSAA samples (1, 2, 4, 8)")->check(CLI::IsMember({1, 2, 4, 8}))->capture_default_str();
  sub->add_option("--device", o->device, "Vulkan device name (substring), e.g. llvmpipe");
  sub->add_option("--seed", o->seed, "Seed for placement, time offsets and tints")->check(seed_value())->capture_default_str();
  sub->add_option("--png-level", o->png_level, "PNG zlib level")->check(integer_range(0, 9))->capture_default_str();
  sub->add_option("--png-threads", o->png_threads, "PNG encoder threads")->check(integer_range(1, 64))->capture_default_str();
  sub->add_flag("--validation", o->validation, "Enable Vulkan validation layers (fail on any message)");
  return {sub, [o, sub] {
            o->count_given = sub->count("--count") > 0;
            o->out_given = sub->count("--out") > 0;
            o->fps_given = sub->count("--fps") > 0;
            RenderOptions run = *o;
            if (sub->count("--frames") == 0) run.frames_text = run.state.empty() ? "90" : "";
            return run_render(run);
          }};
}

}  // namespace crowdsynth
