#pragma once
// Scenes in the CLI: loading (a file, or the embedded assets/scenes/default.json) and the
// RenderScene of a scene for `render` (the crowd simulation driving the GPU animation, or the
// CPU one).
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>

#include "anim/synergy_model.h"
#include "app/render_scene.h"
#include "crowd/camera_path.h"
#include "crowd/scene.h"
#include "crowd/scene_bodies.h"
#include "crowd/scene_runner.h"

namespace crowdsynth {
namespace vk {
class Context;
}
class GpuCrowdAnimation;

// The model file, or the embedded default model when `path` is empty (InputError when bad).
SynergyModel load_model_or_default(const std::string& path);
// Refuses `characters` GPU-animated characters of `model` beyond what the device holds
// (GpuCrowdAnimation::max_characters), before any crowd is built: InputError "<flag>: at most N
// characters fit this device (...)". `flag` names what set the count ("--count 200000").
void check_gpu_crowd_fits(const vk::Context& ctx, const SynergyModel& model, uint64_t characters,
                          const std::string& flag);
// The scene file, or the embedded default scene when `path` is empty; resolved against the model's
// styles. count > 0 rescales the groups (scale_scene). InputError naming the file and field.
Scene load_scene_or_default(const std::string& path, const SynergyModel& model, int count = 0);

// What a scene run will hold, found before any Vulkan work and without building the crowd: the
// model and scene load (InputError for bad files) and the characters are placed
// (make_crowd_setup: a placement that cannot hold its group). count > 0 rescales the scene, and
// its refusals then start "--count N: ". So a crowd over the device's limits is refused before
// it is built, and a bad scene before the device is opened.
struct ScenePrecheck {
  int characters = 0;
  int joints = 0;  // the model skeleton's
};
ScenePrecheck precheck_scene(const std::string& scene_path, const std::string& model_path,
                             int count);

// FNV-1a 64 of the model file's bytes (the embedded default model's when `path` is empty): what a
// state file records and `render --state` checks its --model against.
uint64_t model_fingerprint(const std::string& path);
// FNV-1a 64 of the scene file's bytes (or the embedded default scene's) and the --count rescale.
uint64_t scene_fingerprint(const std::string& path, int count);

// The camera of a running scene: its keys, the character it follows (a critically damped spring
// advanced with every simulation step, so the path does not depend on the frame rate), or the
// crowd's centroid framed from front-left. InputError when the follow character is not in the
// (possibly rescaled) scene.
class SceneCameraRig {
 public:
  SceneCameraRig(const Scene& scene, const CrowdSetup& setup);
  // After one simulation step of dt seconds that left the characters at `positions`.
  void step(double dt, std::span<const glm::vec2> positions);
  // The camera at time t (the simulation's current time for follow and crowd framing).
  Camera at(double t, std::span<const glm::vec2> positions) const;

 private:
  const SceneCamera& spec_;
  float crowd_extent_ = 1.0f;
  std::optional<FollowCamera> follow_;
};

// Steps the runner until its time reaches t (as SceneRunner::run_until), stepping the camera rig
// with every simulation step.
void run_scene_until(SceneRunner& runner, SceneCameraRig& rig, double t);

// A scene on the GPU animation (feedback one step late) with its camera: what `render --scene`
// draws and `simulate --out` records, built the same way by both. Not movable (the runner keeps
// references into it).
struct GpuSceneRun {
  SynergyModel model;
  Scene scene;
  std::unique_ptr<SceneRunner> runner;
  GpuCrowdAnimation* animation = nullptr;  // owned by the runner
  SceneBodies bodies;                      // body types (meshes, textures) and per-character sizes
  std::unique_ptr<SceneCameraRig> rig;

  void run_until(double t) { run_scene_until(*runner, *rig, t); }
  Camera camera(double t) const { return rig->at(t, runner->simulation().positions()); }
};
// Loads the model and scene (InputError for bad files, before any Vulkan work) and starts the run.
std::unique_ptr<GpuSceneRun> make_gpu_scene_run(const vk::Context& ctx, const std::string& scene_path,
                                                const std::string& model_path, int count);

// A scene rendered through the CPU animation: evaluate(t) advances the simulation to t in whole
// scene steps (t must not decrease). The camera follows the scene's keys, else the crowd.
RenderScene make_scene_render(const std::string& scene_path, const std::string& model_path, int count);

// The same scene on the GPU animation (GpuCrowdAnimation, culling and LOD, indirect draws): the
// RenderScene's submit() steps the simulation to t (the animation's feedback one step late) and
// records the frame. The model and scene are loaded before any Vulkan work, so bad files are
// reported first.
RenderScene make_gpu_scene_render(const vk::Context& ctx, const std::string& scene_path, const std::string& model_path,
                                  int count);

// A recorded scene (`simulate --out`, io/crowd_state.h) on the GPU animation's mix and FK passes:
// frame f of the recording is drawn at time f / fps (the RenderScene's submit() picks the frame
// nearest t * fps), with its recorded camera, controls, blends and oscillator state, and without
// simulating anything, each character wearing its recorded body (type and sizes; the character
// files are loaded from the paths the state file records, crowd/scene_bodies.h). InputError when
// the state file is bad, was recorded with another model (its fingerprint or sizes differ from
// `model_path`'s), or a character file is missing or builds another body than it recorded.
struct StateRender {
  RenderScene scene;
  double fps = 30.0;
  uint64_t frames = 0;
  // Reads and validates frames [first, end) (InputError naming the file, frame and field).
  std::function<void(int64_t first, int64_t end)> check_frames;
};
StateRender make_state_render(const vk::Context& ctx, const std::string& state_path, const std::string& model_path);

// The embedded default scene's bytes (generated from assets/scenes/default.json at build time).
std::span<const uint8_t> default_scene_bytes();

}  // namespace crowdsynth
