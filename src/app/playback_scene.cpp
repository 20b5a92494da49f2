#include "app/playback_scene.h"

#include <cmath>

#include "anim/humanoid_mesh.h"
#include "io/bvh.h"

namespace crowdsynth {

PlaybackScene make_playback_scene(const std::filesystem::path& bvh, int count, uint64_t seed) {
  PlaybackScene s;
  s.clip = clip_poses_from_bvh(load_bvh(bvh));
  s.mesh = make_humanoid_mesh(s.clip.skeleton);
  PlaybackCrowdDesc desc;
  desc.count = count;
  desc.seed = seed;
  s.crowd = std::make_unique<PlaybackCrowd>(s.clip, s.mesh, desc);
  s.crowd_extent = std::sqrt(float(count)) * 0.5f * (desc.spacing_across + desc.spacing_along);
  return s;
}

Camera PlaybackScene::camera(const glm::vec3& centroid) const {
  // Front-left, slightly above: the walkers come towards the camera (they walk along +Z).
  const float distance = std::max(6.0f, 1.6f * crowd_extent + 4.0f);
  return orbit_camera(glm::vec3(centroid.x, 0.9f, centroid.z), distance, 145.0f, 20.0f, 40.0f);
}

}  // namespace crowdsynth
