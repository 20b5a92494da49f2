#include "primitives/stance_floor.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "anim/forward_kinematics.h"
#include "anim/synergy_mixing.h"

namespace crowdsynth::learn {
namespace {

// As retarget.cpp's kStanceAnklePercentile: the flat-foot part of stance of the lower foot.
constexpr double kStancePercentile = 0.10;

int joint_of(const Skeleton& s, const char* name) {
  for (int j = 0; j < s.joint_count(); ++j)
    if (s.names[j] == name) return j;
  throw std::invalid_argument(std::string("stance floor: the model's skeleton has no joint \"") + name + "\"");
}

}  // namespace

std::vector<double> level_stance_floor(SynergyModel& model, double target) {
  int root = -1;
  for (size_t d = 0, learned = 0; d < model.dofs.size(); ++d) {
    if (!model.dofs[d].learned) continue;
    if (model.dofs[d].kind == DofKind::RootHeight) root = int(learned);
    ++learned;
  }
  if (root < 0) throw std::invalid_argument("stance floor: the model does not learn the root height");
  const Skeleton& sk = model.skeleton;
  const int feet[2] = {joint_of(sk, "lfoot"), joint_of(sk, "rfoot")};
  const size_t learned = model.learned_count();
  std::vector<float> weights(learned * model.sources), means(learned), dofs(model.dofs.size());
  std::vector<double> source_time(model.sources);
  std::vector<glm::quat> rotations(size_t(sk.joint_count()));
  std::vector<glm::vec3> translations = sk.offsets;
  std::vector<glm::mat4> world(size_t(sk.joint_count()));
  std::vector<double> shifts;
  for (size_t s = 0; s < model.styles.size(); ++s) {
    std::vector<float> blend(model.styles.size(), 0.0f);
    blend[s] = 1.0f;
    blend_styles(model, blend, weights, means);
    std::vector<double> lower;
    for (uint32_t t = 0; t < model.samples; ++t) {
      std::fill(source_time.begin(), source_time.end(), double(t));
      mix_sources(model, weights, means, source_time, dofs);
      translations[0] = glm::vec3(0.0f, pose_from_dofs(model, dofs, 0.0f, rotations), 0.0f);
      forward_kinematics(sk, rotations, translations, glm::mat4(1.0f), world);
      lower.push_back(std::min(world[size_t(feet[0])][3][1], world[size_t(feet[1])][3][1]));
    }
    std::sort(lower.begin(), lower.end());
    const double h = lower[std::min(lower.size() - 1, size_t(kStancePercentile * double(lower.size())))];
    const double shift = target - h;
    model.styles[s].means[size_t(root)] += float(shift);
    shifts.push_back(shift);
  }
  return shifts;
}

}  // namespace crowdsynth::learn
