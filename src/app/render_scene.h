#pragma once
// What `render` and `bench` draw: a mesh, the animation that fills every character's skin
// matrices for a time t, and a camera that follows the crowd. Built either from the learned
// synergy model (the default; embedded in the binary) or from a BVH clip played back in a loop.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <span>
#include <string>

#include "anim/skinned_mesh.h"
#include "render/camera.h"
#include "shared/render_layout.h"

namespace crowdsynth {

class OffscreenRenderer;

struct RenderScene {
  SkinnedMesh mesh;
  int joint_count = 0;
  int count = 0;
  float crowd_extent = 1.0f;  // metres across the starting formation
  std::string description;
  // Fills count x joint_count skin matrices for time t (s); returns the crowd's centroid.
  std::function<glm::vec3(double, std::span<gpu::SkinMatrix>)> evaluate;
  std::function<void(std::span<gpu::InstanceData>)> write_instances;
  std::shared_ptr<void> owner;  // keeps the animation's data alive
  // Optional camera path over time (s); when empty, camera(centroid) follows the crowd.
  std::function<Camera(double)> camera_path;
  // GPU-animated scenes: records and submits the frame at time t itself, after
  // renderer.begin_frame() (animation, culling and indirect draws stay on the GPU); evaluate and
  // write_instances are then unused and the renderer needs only one instance slot.
  std::function<void(OffscreenRenderer& renderer, double t)> submit;
  // Optional: advances the animation to time t without drawing (render --resume re-simulates the
  // frames already on disk with it). When empty, evaluate() into a scratch buffer does the same.
  std::function<void(double)> advance;

  // crowd_overview_camera (render/camera.h) on the centroid and crowd_extent.
  Camera camera(const glm::vec3& centroid) const;
};

// A looping BVH clip on a grid of `count` procedural humanoids (InputError for bad files).
RenderScene make_bvh_scene(const std::filesystem::path& bvh, int count, uint64_t seed);

// The learned model (a file, or the embedded default when `model` is empty): a grid of walkers
// in the styles named in `styles` (comma-separated; empty = every style in turn).
RenderScene make_model_scene(const std::filesystem::path& model, int count, uint64_t seed,
                             const std::string& styles);

// The embedded default model's bytes (generated from assets/default_model.csm at build time).
std::span<const uint8_t> default_model_bytes();

}  // namespace crowdsynth
