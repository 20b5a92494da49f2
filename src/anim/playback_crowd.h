#pragma once
// N characters playing one clip on a grid, each with its own time offset and tint: the
// foundation's crowd. evaluate() writes every character's skin matrices for time t.
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "anim/clip_playback.h"
#include "anim/skinned_mesh.h"
#include "shared/render_layout.h"

namespace crowdsynth {

struct PlaybackCrowdDesc {
  int count = 100;
  float spacing_across = 1.5f;   // metres between neighbours side by side (x)
  float spacing_along = 2.2f;    // metres between rows (z, the walking direction)
  uint64_t seed = 1;             // time offsets, tints and small placement jitter
};

class PlaybackCrowd {
 public:
  // Throws std::invalid_argument for count < 1 or a mesh whose inverse_bind does not match the
  // clip's skeleton.
  PlaybackCrowd(const ClipPoses& clip, const SkinnedMesh& mesh, const PlaybackCrowdDesc& desc);

  int count() const { return static_cast<int>(placements_.size()); }
  int joint_count() const { return clip_.skeleton.joint_count(); }

  // Skin matrices of every character at time t: out[i * joint_count + j]; returns the centroid
  // of the characters' root positions (for the camera). Allocates nothing.
  glm::vec3 evaluate(double t, std::span<gpu::SkinMatrix> out);
  // Per-character tints (linear RGB multipliers), fixed by the seed.
  void write_instances(std::span<gpu::InstanceData> out) const;

 private:
  struct Placement {
    glm::mat4 transform;
    double time_offset;
    glm::vec4 tint_upper;
    glm::vec4 tint_lower;
  };
  const ClipPoses& clip_;
  std::vector<glm::mat4> inverse_bind_;
  std::vector<Placement> placements_;
  // Scratch for one character (sized once).
  std::vector<glm::quat> rotations_;
  std::vector<glm::vec3> translations_;
  std::vector<glm::mat4> world_;
};

}  // namespace crowdsynth
