#include "anim/synthesized_walk.h"

#include <cmath>
#include <stdexcept>

#include "anim/skinned_mesh.h"

namespace crowdsynth {

SynthesizedWalk synthesize_walk(const SynergyModel& model, std::span<const float> blend,
                                int frame_count, double frame_time, SynergyCrowd::Drive drive) {
  if (frame_count < 1) throw std::invalid_argument("synthesize_walk: frame_count must be >= 1");
  if (!(frame_time > 0.0) || !std::isfinite(frame_time))
    throw std::invalid_argument("synthesize_walk: frame_time must be positive and finite");
  if (blend.size() != model.styles.size())
    throw std::invalid_argument("synthesize_walk: blend has " + std::to_string(blend.size()) +
                                " weights, the model " + std::to_string(model.styles.size()) +
                                " styles");
  if (drive == SynergyCrowd::Drive::Oscillators && model.lut.resolution == 0)
    throw std::invalid_argument("synthesize_walk: the model has no LUT, so no oscillator drive");
  const int joints = model.skeleton.joint_count();
  // SynergyCrowd skins too; only its poses are used here, so the mesh is a bare bind pose.
  SkinnedMesh bind_only;
  bind_only.inverse_bind.assign(static_cast<size_t>(joints), glm::mat4(1.0f));
  SynergyWalker walker;
  walker.blend.assign(blend.begin(), blend.end());
  walker.follow_curvature = true;
  SynergyCrowd crowd(model, bind_only, {walker}, drive);

  SynthesizedWalk out;
  out.frame_count = frame_count;
  out.frame_time = frame_time;
  out.local_rotations.resize(static_cast<size_t>(frame_count) * joints);
  out.root_positions.resize(static_cast<size_t>(frame_count));
  for (int f = 0; f < frame_count; ++f) {
    const double t = f * frame_time;
    crowd.advance_to(t);
    glm::mat4 root_transform(1.0f);
    glm::vec3 root_translation(0.0f);
    crowd.pose(
        0, t,
        std::span<glm::quat>(out.local_rotations).subspan(static_cast<size_t>(f) * joints, joints),
        root_transform, root_translation);
    out.root_positions[f] = glm::vec3(root_transform * glm::vec4(root_translation, 1.0f));
  }
  return out;
}

}  // namespace crowdsynth
