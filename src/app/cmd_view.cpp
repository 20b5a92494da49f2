// `crowdsynth view`: a window showing a scene live, the same GPU crowd renderer as `render`
// drawing offscreen, blitted to a swapchain image under two text lines (app/viewer/view_status.h: fps
// and frame time, character count, time, selected group and style). Mouse: orbit (left drag),
// pan (right/middle drag), zoom (wheel), click the ground to send the selected group there.
// Keys: app/viewer/view_input.h. --frames, --script, --screenshot and --state-out make it scriptable
// (tests run it under Xvfb).
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <span>
#include <thread>
#include <vector>

#include "app/command.h"
#include "app/output_check.h"
#include "app/scene_run.h"
#include "app/viewer/view_input.h"
#include "app/viewer/view_present.h"
#include "app/viewer/view_scene.h"
#include "app/viewer/view_script.h"
#include "app/viewer/view_state.h"
#include "app/viewer/view_status.h"
#include "app/viewer/view_window.h"
#include "base/input_error.h"
#include "io/png_writer.h"
#include "vk/context.h"
#include "vk/swapchain.h"

namespace crowdsynth {
namespace {

struct ViewOptions {
  std::string scene, model, script, screenshot, state_out, device;
  int count = 0;
  int width = 1280, height = 720, samples = 4;
  int64_t frames = 0;
  double frame_dt = 0.0;
  bool vsync = false, validation = false;
};

// Seconds a style key's change takes: the ~1 s of the scenes' emotion keys (assets/scenes).
constexpr double kStyleChangeSeconds = 1.0;
// Wall-clock frame time is clamped to this, so a stall (window drag, breakpoint) does not make
// the crowd jump ahead.
constexpr double kMaxFrameSeconds = 0.25;

// The style of the group's blend with the largest weight.
int dominant_style(std::span<const float> blend) {
  int best = 0;
  for (size_t s = 1; s < blend.size(); ++s)
    if (blend[s] > blend[size_t(best)]) best = int(s);
  return best;
}

// One frame's input: the window's events and the script's events due at frame `presented`, handed
// to the controls; the goal and style they ask for go to the selected group. `events` and
// `onehot` are scratch kept by the caller, so the frame allocates nothing.
void take_view_input(ViewWindow& window, std::span<const ScriptedEvent> script, size_t& next_scripted,
                     int64_t presented, std::vector<ViewEvent>& events, std::vector<float>& onehot,
                     ViewControls& controls, CrowdSimulation& sim) {
  events.clear();
  window.poll(events);
  bool resized = false;
  for (; next_scripted < script.size() && script[next_scripted].frame <= presented; ++next_scripted) {
    const ViewEvent& e = script[next_scripted].event;
    if (e.type == ViewEvent::Type::Resize) {
      window.set_size(int(e.x), int(e.y));
      resized = true;
    }
    events.push_back(e);
  }
  if (resized) window.poll(events);  // the window system's answer (its new framebuffer size)
  const VkExtent2D size = window.framebuffer_size();
  for (const ViewEvent& e : events) controls.handle(e, float(size.width), float(size.height));
  if (std::optional<glm::vec2> goal = controls.take_goal()) sim.set_group_goal(controls.selected_group(), *goal);
  if (std::optional<int> style = controls.take_style()) {
    std::fill(onehot.begin(), onehot.end(), 0.0f);
    onehot[size_t(*style)] = 1.0f;
    sim.set_group_style(controls.selected_group(), onehot, kStyleChangeSeconds);
  }
}

// The status lines' values for the frame: the selected group, its dominant style and the
// smoothed frame time `frame_ms`.
ViewStatus view_status(const ViewScene& view, const Scene& scene, std::span<const std::string> styles,
                       const ViewControls& controls, double frame_ms) {
  const CrowdSimulation& sim = view.simulation();
  const int g = controls.selected_group();
  ViewStatus now;
  now.frame_ms = frame_ms;  // fps and ms are one measurement
  now.characters = view.count();
  now.time = sim.time();
  now.time_scale = controls.time_scale();
  now.paused = controls.paused();
  now.group = g;
  now.groups = int(scene.groups.size());
  now.group_name = scene.groups[size_t(g)].name;
  now.style = styles[size_t(dominant_style(sim.group_blend(g)))];
  return now;
}

// The viewer's wall clock: frame times from one present to the next, their smoothed value for
// the status lines and the window title, and the span the rate printed at exit covers.
struct ViewClock {
  using Clock = std::chrono::steady_clock;
  Clock::time_point last = Clock::now(), first_presented{}, end{}, last_title{};
  double smoothed_ms = 0.0;
  std::array<char, 160> title{};

  // Called after frame number `presented` (1-based) is presented; returns its wall-clock
  // duration in seconds, clamped to kMaxFrameSeconds.
  double frame_presented(int64_t presented) {
    const Clock::time_point done = Clock::now();
    const double last_frame_ms = std::chrono::duration<double, std::milli>(done - last).count();
    last = end = done;
    // Smoothed over about 10 frames (the weight 0.1); the first frame (pipeline warm-up, often
    // ten times a later one) is left out, as in the rate printed at exit.
    if (presented > 1) smoothed_ms = smoothed_ms > 0.0 ? 0.9 * smoothed_ms + 0.1 * last_frame_ms : last_frame_ms;
    if (presented == 1) first_presented = done;
    return std::min(kMaxFrameSeconds, last_frame_ms * 1e-3);
  }

  // Puts the smoothed rate into the window title, at most twice a second.
  void update_title(ViewWindow& window, int characters) {
    if (smoothed_ms <= 0.0 || end - last_title <= std::chrono::milliseconds(500)) return;
    std::snprintf(title.data(), title.size(), "crowdsynth view - %.1f fps - %d characters", 1e3 / smoothed_ms,
                  characters);
    window.set_title(title.data());
    last_title = end;
  }

  // Seconds from the first presented frame to the last.
  double seconds() const { return std::chrono::duration<double>(end - first_presented).count(); }
};

// The device options for a window's swapchain, from the flags and the environment.
vk::ContextOptions view_context_options(const ViewOptions& o, const ViewWindow& window) {
  vk::ContextOptions copts;
  copts.device_name = o.device;
  copts.validation = o.validation;
  copts.instance_extensions = window.required_instance_extensions();
  copts.swapchain = true;
  return vk::options_from_environment(copts);
}

// Waits for the frame in swapchain slot `slot` and writes the screenshot the presenter copied.
void write_screenshot(const std::string& path, vk::Swapchain& swapchain, uint32_t slot, ViewPresenter& presenter) {
  swapchain.wait(slot);
  uint32_t w = 0, h = 0;
  const std::vector<uint8_t> rgba = presenter.read_screenshot(w, h);
  write_png(path, rgba, int(w), int(h), 3);
}

// After the loop: the state file, the validation verdict and the summary line.
int finish_view(const ViewOptions& o, const vk::Context& ctx, const ViewScene& view,
                const std::vector<std::string>& styles, const ViewControls& controls, int64_t presented,
                double seconds) {
  if (!o.state_out.empty()) write_view_state(o.state_out, view.simulation(), styles, controls, presented);
  if (ctx.validation_message_count() > 0) {
    std::fprintf(stderr, "crowdsynth: error: %llu Vulkan validation messages\n",
                 static_cast<unsigned long long>(ctx.validation_message_count()));
    return kExitFailure;
  }
  // The first frame (pipeline warm-up) is not in the rate.
  std::printf("viewed %lld frames: %.1f fps over the last %lld (%.1f ms a frame), %ux%u, %d characters\n",
              static_cast<long long>(presented), presented > 1 ? double(presented - 1) / seconds : 0.0,
              static_cast<long long>(presented - 1), presented > 1 ? 1e3 * seconds / double(presented - 1) : 0.0,
              view.width(), view.height(), view.count());
  if (!o.screenshot.empty()) std::printf("wrote %s\n", std::filesystem::absolute(o.screenshot).c_str());
  return kExitOk;
}

int run_view(const ViewOptions& o) {
  // Inputs first: bad files and flags exit 2 before any window or Vulkan work.
  const std::vector<ScriptedEvent> script = o.script.empty() ? std::vector<ScriptedEvent>{} : load_view_script(o.script, o.frames);
  if (!o.screenshot.empty()) check_output_file(o.screenshot, "--screenshot");
  if (!o.state_out.empty()) check_output_file(o.state_out, "--state-out");
  const SynergyModel model = load_model_or_default(o.model);
  const Scene scene = load_scene_or_default(o.scene, model, o.count);
  const std::vector<std::string> styles = style_names(model);

  ViewWindow window(o.width, o.height, "crowdsynth view");
  vk::Context ctx(view_context_options(o, window));
  // The crowd against the device's limits before it is built (the GPU animation's buffers).
  check_gpu_crowd_fits(ctx, model, uint64_t(scene.count()),
                       o.count > 0 ? "--count " + std::to_string(o.count) : scene.source);
  VkExtent2D size = window.framebuffer_size();
  ViewScene view(ctx, model, scene, std::max(1u, size.width), std::max(1u, size.height), uint32_t(o.samples));
  vk::Swapchain swapchain(ctx, window.create_surface(ctx.instance()), size, vk::SwapchainDesc{o.vsync});
  if (!o.screenshot.empty() && !swapchain.readable())
    throw std::runtime_error("--screenshot: the window's swapchain images cannot be read back on this device");
  ViewPresenter presenter(ctx);
  ViewControls controls(CameraController(view.start_camera()), int(scene.groups.size()), int(styles.size()));
  std::fprintf(stderr, "device: %s; scene %s: %d characters in %zu groups; %ux%u, %dx MSAA, %s\n",
               ctx.info().name.c_str(), scene.name.empty() ? scene.source.c_str() : scene.name.c_str(), view.count(),
               scene.groups.size(), size.width, size.height, o.samples, o.vsync ? "vsync" : "no vsync");

  std::vector<ViewEvent> events;
  events.reserve(4096);
  std::vector<float> onehot(styles.size(), 0.0f);
  size_t next_scripted = 0;
  double sim_t = 0.0;
  TextBand metrics(1, ViewPresenter::kTextScale);  // glyph widths for fitting the status lines
  ViewStatusLines status;
  int64_t presented = 0;
  ViewClock clock;
  for (;;) {
    CrowdSimulation& sim = view.simulation();
    take_view_input(window, script, next_scripted, presented, events, onehot, controls, sim);
    size = window.framebuffer_size();
    const bool last_frame = controls.quit_requested() || window.close_requested() ||
                            (o.frames > 0 && presented + 1 >= o.frames);

    // The frame shows the simulation at sim_t: steps asked for while paused are taken first; the
    // clock advances after the frame (so frame 0 shows t = 0, as `render` does).
    if (controls.paused()) {
      if (controls.pending_steps() > 0) sim_t = double(sim.steps() + controls.pending_steps()) * scene.dt;
      controls.take_steps();
    }
    sim_t = std::max(sim_t, sim.time());

    std::optional<vk::SwapchainFrame> frame = swapchain.acquire(size);
    if (!frame) {  // minimised or recreated: try again shortly
      if (last_frame && presented > 0) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      continue;
    }
    view.resize(frame->extent.width, frame->extent.height);
    view.render(sim_t, controls.camera().camera());
    format_view_status(view_status(view, scene, styles, controls, clock.smoothed_ms), metrics, frame->extent.width,
                       status);
    const bool shot = last_frame && !o.screenshot.empty();
    presenter.record(*frame, swapchain.bgra(), view.image(), view.width(), view.height(), status.first_view(),
                     status.second_view(), shot);
    swapchain.present(*frame);
    ++presented;

    // Frame time: from one present to the next (everything the loop does).
    const double wall_dt = clock.frame_presented(presented);
    if (!controls.paused()) sim_t += (o.frame_dt > 0.0 ? o.frame_dt : wall_dt) * controls.time_scale();
    clock.update_title(window, view.count());
    if (last_frame) {
      if (shot) write_screenshot(o.screenshot, swapchain, frame->slot, presenter);
      break;
    }
  }
  ctx.wait_idle();
  return finish_view(o, ctx, view, styles, controls, presented, clock.seconds());
}

}  // namespace

Command add_view_command(CLI::App& parent) {
  auto o = std::make_shared<ViewOptions>();
  CLI::App* sub = parent.add_subcommand("view", "Show a scene live in a window (orbit, pan, zoom, send groups, change styles)");
  sub->add_option("--scene", o->scene, "Crowd scene (JSON, docs/scenes.md; default: the embedded default scene)")
      ->check(CLI::ExistingFile);
  sub->add_option("--model", o->model, "Synergy model file (default: the embedded default model)")->check(CLI::ExistingFile);
  sub->add_option("--count", o->count, "Rescale the scene's groups to about this many characters")->check(integer_range(1, 1000000));
  sub->add_option("--width", o->width, "Window width")->check(integer_range(16, 8192))->capture_default_str();
  sub->add_option("--height", o->height, "Window height")->check(integer_range(16, 8192))->capture_default_str();
  sub->add_option("--samples", o->samples, "MSAA samples (1, 2, 4, 8)")->check(CLI::IsMember({1, 2, 4, 8}))->capture_default_str();
  sub->add_option("--frames", o->frames, "Quit after this many frames (0: when the window is closed or on Escape/Q)")
      ->check(integer_range(0, 1000000000))->capture_default_str();
  sub->add_option("--frame-dt", o->frame_dt, "Simulated seconds per frame (0: the wall-clock frame time)")
      ->check(finite_range(0.0, 1.0))->capture_default_str();
  // No ExistingFile check: load_view_script reports a missing file or a folder as it reports a bad line.
  sub->add_option("--script", o->script, "Timed input events (docs/viewer.md), e.g. 'at frame 5 click 640 360'");
  sub->add_option("--screenshot", o->screenshot, "Write the last presented frame as PNG")->check(non_empty_path());
  sub->add_option("--state-out", o->state_out, "Write the final view and simulation state as JSON (goals, styles, camera)")->check(non_empty_path());
  sub->add_flag("--vsync", o->vsync, "Wait for vertical sync (FIFO presentation)");
  sub->add_option("--device", o->device, "Vulkan device name (substring), e.g. llvmpipe");
  sub->add_flag("--validation", o->validation, "Enable Vulkan validation layers (fail on any message)");
  return {sub, [o] { return run_view(*o); }};
}

}  // namespace crowdsynth
