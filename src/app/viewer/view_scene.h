#pragma once
// The scene `crowdsynth view` shows: the crowd simulation on the GPU animation (as `render`'s
// GPU scenes, app/scene_run.h) drawn by the GPU crowd renderer into an offscreen target without
// readback, whose resolved image the viewer copies to the window. The simulation is reachable
// for interactive changes (goals, styles).
#include <cstdint>
#include <memory>
#include <vector>

#include <vulkan/vulkan.h>

#include "anim/mesh_lod.h"
#include "crowd/scene_bodies.h"
#include "render/animated_crowd_renderer.h"
#include "anim/synergy_model.h"
#include "crowd/scene.h"
#include "crowd/scene_runner.h"
#include "render/camera.h"
#include "shared/render_layout.h"

namespace crowdsynth {
namespace vk {
class Context;
}
class GpuCrowdAnimation;
class AnimatedCrowdRenderer;
class OffscreenRenderer;

class ViewScene {
 public:
  // `model` and `scene` must outlive the view. Throws InputError for a scene the model cannot run;
  // Vulkan errors as VulkanError. width x height (pixels) and MSAA samples of the offscreen target.
  ViewScene(const vk::Context& ctx, const SynergyModel& model, const Scene& scene, uint32_t width, uint32_t height,
            uint32_t samples);
  ~ViewScene();

  CrowdSimulation& simulation() { return runner_->simulation(); }
  const CrowdSimulation& simulation() const { return runner_->simulation(); }
  int count() const { return scene_.count(); }
  // The scene's camera at t = 0 (its first camera key), else the framing `render` uses.
  Camera start_camera() const;

  // Draws the crowd at simulation time `t` (seconds; the simulation steps to it first, t must not
  // decrease) from `camera`. The frame's image (image()) ends in TRANSFER_SRC_OPTIMAL; transfer
  // commands submitted after this call may read it.
  void render(double t, const Camera& camera);
  // Rebuilds the offscreen target (and the renderer drawing into it) for a new size; waits for
  // the device.
  void resize(uint32_t width, uint32_t height);

  VkImage image() const;
  uint32_t width() const { return width_; }
  uint32_t height() const { return height_; }

 private:
  void build_target();

  const vk::Context& ctx_;
  const SynergyModel& model_;
  const Scene& scene_;
  uint32_t width_, height_, samples_;
  std::unique_ptr<SceneRunner> runner_;
  GpuCrowdAnimation* animation_ = nullptr;  // owned by runner_
  SkinnedMesh mesh_;
  SceneBodies bodies_;             // body types and sizes (make_scene_bodies)
  std::vector<CrowdMesh> meshes_;  // per body type; textures point into bodies_.textures
  std::vector<gpu::InstanceData> tints_;
  std::unique_ptr<OffscreenRenderer> offscreen_;
  std::unique_ptr<AnimatedCrowdRenderer> renderer_;
  int64_t frame_ = 0;
  float extent_ = 1.0f;
};

}  // namespace crowdsynth
