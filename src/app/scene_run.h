#pragma once
// Scenes in the CLI: loading (a file, or the embedded assets/scenes/default.json) and the
// RenderScene of a scene for `render` (the crowd simulation driving the GPU animation, or the
// CPU one).
#include <cstdint>
#include <span>
#include <string>

#include "anim/synergy_model.h"
#include "app/render_scene.h"
#include "crowd/scene.h"

namespace crowdsynth {
namespace vk {
class Context;
}

// The model file, or the embedded default model when `path` is empty (InputError when bad).
SynergyModel load_model_or_default(const std::string& path);
// The scene file, or the embedded default scene when `path` is empty; resolved against the model's
// styles. count > 0 rescales the groups (scale_scene). InputError naming the file and field.
Scene load_scene_or_default(const std::string& path, const SynergyModel& model, int count = 0);

// A scene rendered through the CPU animation: evaluate(t) advances the simulation to t in whole
// scene steps (t must not decrease). The camera follows the scene's keys, else the crowd.
RenderScene make_scene_render(const std::string& scene_path, const std::string& model_path, int count);

// The same scene on the GPU animation (GpuCrowdAnimation, culling and LOD, indirect draws): the
// RenderScene's submit() steps the simulation to t (the animation's feedback one step late) and
// records the frame. The model and scene are loaded before any Vulkan work, so bad files are
// reported first.
RenderScene make_gpu_scene_render(const vk::Context& ctx, const std::string& scene_path, const std::string& model_path,
                                  int count);

// The embedded default scene's bytes (generated from assets/scenes/default.json at build time).
std::span<const uint8_t> default_scene_bytes();

}  // namespace crowdsynth
