#pragma once
// The foundation's scene: a BVH clip played back by a grid crowd of procedural humanoids,
// with a camera that follows the crowd. Shared by `render` and `bench`.
#include <filesystem>
#include <memory>

#include "anim/clip_playback.h"
#include "anim/playback_crowd.h"
#include "anim/skinned_mesh.h"
#include "render/camera.h"

namespace crowdsynth {

struct PlaybackScene {
  ClipPoses clip;
  SkinnedMesh mesh;
  std::unique_ptr<PlaybackCrowd> crowd;
  float crowd_extent = 1.0f;  // metres across the grid

  // Camera looking at the crowd's centroid from the front-left, distance scaled to the crowd.
  Camera camera(const glm::vec3& centroid) const;
};

// Loads the clip (InputError for bad files), builds the mesh and places `count` characters.
PlaybackScene make_playback_scene(const std::filesystem::path& bvh, int count, uint64_t seed);

}  // namespace crowdsynth
