#include "anim/playback_crowd.h"

#include <cmath>
#include <random>
#include <stdexcept>

#include <glm/gtc/matrix_transform.hpp>

#include "anim/clothing_palette.h"
#include "anim/forward_kinematics.h"
#include "anim/skinning.h"

namespace crowdsynth {

PlaybackCrowd::PlaybackCrowd(const ClipPoses& clip, const SkinnedMesh& mesh,
                             const PlaybackCrowdDesc& desc)
    : clip_(clip), inverse_bind_(mesh.inverse_bind) {
  if (desc.count < 1) throw std::invalid_argument("crowd needs at least one character");
  const int joints = clip.skeleton.joint_count();
  if (static_cast<int>(mesh.inverse_bind.size()) != joints)
    throw std::invalid_argument("mesh is bound to " + std::to_string(mesh.inverse_bind.size()) +
                                " joints but the clip's skeleton has " + std::to_string(joints));
  std::mt19937_64 rng(desc.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int columns = std::max(1, static_cast<int>(std::ceil(std::sqrt(double(desc.count)))));
  const int rows = (desc.count + columns - 1) / columns;
  for (int i = 0; i < desc.count; ++i) {
    int c = i % columns, r = i / columns;
    float x = (c - 0.5f * (columns - 1)) * desc.spacing_across + float(unit(rng) - 0.5) * 0.3f;
    float z = (r - 0.5f * (rows - 1)) * desc.spacing_along + float(unit(rng) - 0.5) * 0.3f;
    Placement p;
    p.time_offset = unit(rng) * clip.duration();
    // Keep the formation: shift each character back by the root motion its time offset adds,
    // so at t = 0 every root stands on its grid point.
    glm::vec3 root;
    glm::mat4 loop;
    std::vector<glm::quat> scratch(joints);
    sample_clip(clip, p.time_offset, scratch, root, loop);
    glm::vec3 start = glm::vec3(loop * glm::vec4(root, 1.0f));
    p.transform = glm::translate(glm::mat4(1.0f), glm::vec3(x - start.x, 0.0f, z - start.z));
    p.tint_upper = glm::vec4(clothing_color(rng, kUpperClothing), 1.0f);
    p.tint_lower = glm::vec4(clothing_color(rng, kLowerClothing), 1.0f);
    placements_.push_back(p);
  }
  rotations_.resize(joints);
  translations_ = clip.skeleton.offsets;
  world_.resize(joints);
}

glm::vec3 PlaybackCrowd::evaluate(double t, std::span<gpu::SkinMatrix> out) {
  const int joints = joint_count();
  glm::vec3 centroid(0.0f);
  for (size_t i = 0; i < placements_.size(); ++i) {
    const Placement& p = placements_[i];
    glm::mat4 loop;
    sample_clip(clip_, t + p.time_offset, rotations_, translations_[0], loop);
    forward_kinematics(clip_.skeleton, rotations_, translations_, p.transform * loop, world_);
    centroid += glm::vec3(world_[0][3]);
    gpu::SkinMatrix* dst = out.data() + i * joints;
    for (int j = 0; j < joints; ++j) dst[j] = to_skin_matrix(world_[j] * inverse_bind_[j]);
  }
  return centroid / float(placements_.size());
}

void PlaybackCrowd::write_instances(std::span<gpu::InstanceData> out) const {
  for (size_t i = 0; i < placements_.size(); ++i) {
    out[i].tint_upper = placements_[i].tint_upper;
    out[i].tint_lower = placements_[i].tint_lower;
  }
}

}  // namespace crowdsynth
