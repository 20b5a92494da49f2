#include "app/viewer/view_scene.h"

#include <algorithm>
#include <optional>
#include <span>

#include "anim/humanoid_mesh.h"
#include "crowd/camera_path.h"
#include "gpu/gpu_crowd_animation.h"
#include "render/animated_crowd_renderer.h"
#include "render/animated_passes.h"
#include "render/camera.h"
#include "render/offscreen_renderer.h"
#include "vk/context.h"

namespace crowdsynth {

ViewScene::ViewScene(const vk::Context& ctx, const SynergyModel& model, const Scene& scene, uint32_t width,
                     uint32_t height, uint32_t samples)
    : ctx_(ctx), model_(model), scene_(scene), width_(width), height_(height), samples_(samples) {
  SimulationOptions options;
  options.feedback_lag = 1;  // the GPU animation's feedback is one step late
  mesh_ = make_humanoid_mesh(model.skeleton);
  // The scene's body types (humanoid, glTF characters) and sizes, as `render --scene` draws them.
  bodies_ = make_scene_bodies(scene, model, mesh_);
  runner_ = std::make_unique<SceneRunner>(
      scene, model, /*measure=*/false, options,
      [this](const CrowdSetup& setup, std::span<const glm::mat4>) -> std::unique_ptr<CrowdAnimation> {
        auto a = std::make_unique<GpuCrowdAnimation>(ctx_, model_, bodies_.bodies, setup.controls, setup.blends,
                                                     setup.phase);
        animation_ = a.get();
        return a;
      });
  for (size_t t = 0; t < bodies_.meshes.size(); ++t)
    meshes_.push_back({build_mesh_lods(bodies_.meshes[t]), &bodies_.textures[t]});
  const CrowdSetup& setup = runner_->setup();
  for (size_t i = 0; i < setup.tint_upper.size(); ++i) tints_.push_back({setup.tint_upper[i], setup.tint_lower[i]});
  extent_ = formation_extent(setup);
  build_target();
}

ViewScene::~ViewScene() {
  ctx_.wait_idle();
  renderer_.reset();
  offscreen_.reset();
}

void ViewScene::build_target() {
  renderer_.reset();
  offscreen_.reset();
  OffscreenRendererDesc desc{width_, height_, samples_, 1};
  desc.readback = false;
  offscreen_ = std::make_unique<OffscreenRenderer>(ctx_, mesh_, model_.skeleton.joint_count(), desc);
  renderer_ = std::make_unique<AnimatedCrowdRenderer>(ctx_, offscreen_->crowd(), meshes_, *animation_, tints_,
                                                      offscreen_->crowd_desc());
  frame_ = 0;
}

void ViewScene::resize(uint32_t width, uint32_t height) {
  if (width == width_ && height == height_) return;
  ctx_.wait_idle();
  width_ = width;
  height_ = height;
  build_target();
}

Camera ViewScene::start_camera() const {
  // The scene's camera at t = 0: its keys (as `render` interpolates them), or the follow camera
  // on its character's start; the viewer's orbit controller takes over from there.
  const SceneCamera& sc = scene_.camera;
  std::optional<CameraPose> pose;
  const std::span<const glm::vec2> start = runner_->simulation().positions();
  if (!sc.keys.empty())
    pose = camera_keys_at(sc.keys, sc.interpolation, 0.0);
  else if (sc.follow && sc.follow_spec.character >= 0 && size_t(sc.follow_spec.character) < start.size())
    pose = FollowCamera(sc.follow_spec, start[size_t(sc.follow_spec.character)]).pose();
  if (pose) {
    Camera c;
    c.position = pose->position;
    c.target = pose->target;
    c.fov_y_degrees = pose->fov_y_degrees;
    return c;
  }
  glm::vec2 sum(0.0f);
  for (const glm::vec2& p : runner_->simulation().positions()) sum += p;
  sum /= float(std::max(1, runner_->simulation().count()));
  return crowd_overview_camera(glm::vec3(sum.x, 0.0f, sum.y), extent_);
}

void ViewScene::render(double t, const Camera& camera) {
  (void)offscreen_->begin_frame(frame_++);  // no readback: nothing to collect
  runner_->run_until(t);
  const uint32_t slot = offscreen_->slot();
  const SceneLook look;
  renderer_->set_frame(slot, camera, width_, height_, look);
  // The animation ran in its own submissions (one per simulation step): no pass of its own here.
  offscreen_->submit_frame(look, animated_crowd_passes(*renderer_));
}

VkImage ViewScene::image() const { return offscreen_->resolved_image(); }

}  // namespace crowdsynth
