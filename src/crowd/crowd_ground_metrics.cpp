#include "crowd/crowd_ground_metrics.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "crowd/crowd_setup.h"

namespace crowdsynth {
namespace {

// Turning: heading rate above 0.15 rad/s (8.6 deg/s). A walker following a 10 m radius at
// 1.3 m/s turns 0.13 rad/s; the shipped scenes' avoidance and route corners turn faster, the
// straight walkers' heading noise stays below 0.05 rad/s.
constexpr double kTurningRate = 0.15;

// The style names once per body type (FootGroundStats' index: type x styles + style).
std::vector<std::string> names_of(const SynergyModel& model, size_t types) {
  std::vector<std::string> names;
  for (size_t t = 0; t < types; ++t)
    for (const SynergyStyle& s : model.styles) names.push_back(s.name);
  return names;
}

// With several body types, each group's type name; with one, none.
std::vector<std::string> bodies_of(const SynergyModel& model, const std::vector<std::string>& types) {
  std::vector<std::string> names;
  if (types.size() > 1)
    for (const std::string& t : types) names.insert(names.end(), model.styles.size(), t);
  return names;
}

}  // namespace

CrowdGroundMetrics::CrowdGroundMetrics(const CpuCrowdAnimation& anim, const std::vector<SkinnedMesh>& meshes,
                                       const std::vector<std::string>& names, double dt)
    : stats_(names_of(anim.model(), names.size()), size_t(anim.count()), dt, bodies_of(anim.model(), names)),
      dt_(dt) {
  const CrowdBodies& bodies = anim.bodies();
  if (meshes.size() != bodies.types.size() || names.size() != bodies.types.size())
    throw std::invalid_argument("ground metrics: " + std::to_string(meshes.size()) + " meshes and " +
                                std::to_string(names.size()) + " names for " + std::to_string(bodies.types.size()) +
                                " body types");
  for (const SkinnedMesh& m : meshes) soles_.push_back(make_sole_points(m, anim.model().skeleton));
  for (const DofChannel& d : anim.model().dofs)
    angle_.push_back(d.learned && (d.kind == DofKind::JointRotation || d.kind == DofKind::RootRotation));
  prev_heading_.assign(size_t(anim.count()), 0.0f);
}

void CrowdGroundMetrics::observe(const CpuCrowdAnimation& anim) {
  const int n = anim.count();
  const int joints = anim.model().skeleton.joint_count();
  const size_t styles = size_t(anim.style_count());
  const std::span<const float> blends = anim.blends();
  const std::span<const CharacterControl> controls = anim.controls();
  const std::span<const gpu::SkinMatrix> skins = anim.skin_matrices();
  const std::span<const glm::mat4> world = anim.world_joints();
  const std::span<const CharacterFeedback> fb = anim.feedback();
  const std::span<const float> dofs = anim.dofs();
  const size_t per = angle_.size();
  const bool jerk = dof_frames_ >= 3 && per > 0;
  const double inv = 1.0 / (dt_ * dt_ * dt_);
  SoleSample s;
  const SynergyModel& model = anim.model();
  for (int c = 0; c < n; ++c) {
    int style = 0;
    const std::span<const float> row = blends.subspan(size_t(c) * styles, styles);
    for (size_t k = 1; k < styles; ++k)
      if (row[k] > row[size_t(style)]) style = int(k);
    // The commanded ground speed (the simulation's planned velocity: the blend's stride times the
    // cadence and the stride amplitude; the body's size left out, a constant factor): the
    // ripple's steady windows are those in which it holds.
    const CharacterControl& ctl = controls[size_t(c)];
    const float pace = blend_stride(model, row) * ctl.cadence_hz * ctl.gait;
    const uint32_t type = anim.bodies().characters[size_t(c)].type;
    style += int(type * styles);
    skin_sole_points(soles_[type], skins.subspan(size_t(c) * size_t(joints), size_t(joints)), s);
    const glm::vec3 pelvis(world[size_t(c) * size_t(joints)][3]);
    stats_.observe(size_t(c), style, s, fb[size_t(c)].contacts, glm::vec2(pelvis.x, pelvis.z), pace);
    double turn = 0.0;
    if (have_heading_) {
      turn = std::remainder(double(controls[size_t(c)].heading) - prev_heading_[size_t(c)], 2.0 * std::numbers::pi);
      turn = std::fabs(turn) / dt_;
    }
    prev_heading_[size_t(c)] = controls[size_t(c)].heading;
    if (!jerk) continue;
    const bool turning = turn > kTurningRate;
    for (size_t d = 0; d < per; ++d) {
      if (!angle_[d]) continue;
      const size_t k = size_t(c) * per + d;
      const double j = std::fabs(double(dofs[k]) - 3.0 * dof_hist_[0][k] + 3.0 * dof_hist_[1][k] - dof_hist_[2][k]) * inv;
      stats_.observe_jerk(style, turning, j);
    }
  }
  have_heading_ = true;
  for (auto& h : dof_hist_)
    if (h.size() != dofs.size()) h.assign(dofs.size(), 0.0f);
  std::swap(dof_hist_[2], dof_hist_[1]);
  std::swap(dof_hist_[1], dof_hist_[0]);
  std::copy(dofs.begin(), dofs.end(), dof_hist_[0].begin());
  dof_frames_ = std::min(dof_frames_ + 1, 3);
}

}  // namespace crowdsynth
