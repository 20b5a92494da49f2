#include "crowd/scene_recording.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace crowdsynth {

SceneKeyframes scene_keyframes(double dt, double seconds, double fps) {
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw std::invalid_argument("scene_keyframes: dt must be positive");
  if (!(seconds > 0.0) || !std::isfinite(seconds))
    throw std::invalid_argument("scene_keyframes: seconds must be positive");
  if (!(fps > 0.0) || !std::isfinite(fps))
    throw std::invalid_argument("scene_keyframes: fps must be positive");
  const double steps_per_frame = 1.0 / (fps * dt);
  // A relative 1e-9 slack so that fps == 1 / dt, computed in doubles, is accepted.
  if (steps_per_frame < 1.0 - 1e-9)
    throw std::invalid_argument("scene_keyframes: fps is above the simulation step rate");
  const int64_t last = std::llround(seconds * fps);
  SceneKeyframes keys;
  keys.steps.reserve(size_t(last + 1));
  keys.times.reserve(size_t(last + 1));
  for (int64_t k = 0; k <= last; ++k) {
    const int64_t step = std::llround(double(k) * steps_per_frame);
    keys.steps.push_back(step);
    keys.times.push_back(static_cast<float>(double(step) * dt));
  }
  return keys;
}

std::vector<GltfCharacterTrack> record_scene(SceneRunner& runner, std::span<const int> characters,
                                             const SceneKeyframes& keys) {
  const CpuCrowdAnimation* cpu = runner.cpu_animation();
  if (!cpu)
    throw std::invalid_argument("record_scene: the scene does not run on the CPU animation");
  if (keys.steps.empty() || runner.simulation().steps() > keys.steps.front())
    throw std::invalid_argument("record_scene: the run is already past the first keyframe");
  const int count = runner.simulation().count();
  const Skeleton& skeleton = cpu->model().skeleton;
  const int joints = skeleton.joint_count();
  const CrowdSetup& setup = runner.setup();
  std::vector<GltfCharacterTrack> tracks(characters.size());
  for (size_t i = 0; i < characters.size(); ++i) {
    const int c = characters[i];
    if (c < 0 || c >= count)
      throw std::invalid_argument("record_scene: character " + std::to_string(c) +
                                  " is not in the scene (0 .. " + std::to_string(count - 1) + ")");
    tracks[i].name = "c" + std::to_string(c);
    tracks[i].tint_upper = setup.tint_upper[size_t(c)];
    tracks[i].tint_lower = setup.tint_lower[size_t(c)];
    const CharacterBody& body = cpu->bodies().characters[size_t(c)];
    if (body.width_scale != 1.0f)
      throw std::invalid_argument("record_scene: character " + std::to_string(c) +
                                  " has a width scale (a non-uniform size): not recordable");
    tracks[i].scale = body.height_scale;
    tracks[i].local_rotations.reserve(keys.steps.size() * size_t(joints));
    tracks[i].root_translations.reserve(keys.steps.size());
  }
  for (const int64_t step : keys.steps) {
    while (runner.simulation().steps() < step) runner.step();
    const std::span<const glm::mat4> world = cpu->world_joints();
    for (size_t i = 0; i < characters.size(); ++i) {
      const glm::mat4* w = world.data() + size_t(characters[i]) * size_t(joints);
      // The world joints carry the body's size transform (anim/crowd_bodies.h): h R_j.
      const float inv = 1.0f / tracks[i].scale;
      for (int j = 0; j < joints; ++j) {
        const int p = skeleton.parents[size_t(j)];
        const glm::mat3 r = p < 0 ? inv * glm::mat3(w[j])
                                  : glm::transpose(inv * glm::mat3(w[p])) * (inv * glm::mat3(w[j]));
        tracks[i].local_rotations.push_back(glm::normalize(glm::quat_cast(r)));
      }
      tracks[i].root_translations.push_back(glm::vec3(w[0][3]));
    }
  }
  return tracks;
}

}  // namespace crowdsynth
