#include "anim/synergy_crowd.h"

#include <cmath>
#include <random>
#include <stdexcept>

#include <glm/gtc/matrix_transform.hpp>

#include "anim/clothing_palette.h"
#include "anim/forward_kinematics.h"
#include "anim/skinning.h"
#include "anim/synergy_mixing.h"

namespace crowdsynth {

SynergyCrowd::SynergyCrowd(const SynergyModel& model, const SkinnedMesh& mesh, std::vector<SynergyWalker> walkers,
                           Drive drive)
    : model_(model), inverse_bind_(mesh.inverse_bind), walkers_(std::move(walkers)) {
  if (walkers_.empty()) throw std::invalid_argument("synergy crowd needs at least one walker");
  const int joints = model.skeleton.joint_count();
  if (static_cast<int>(inverse_bind_.size()) != joints)
    throw std::invalid_argument("mesh is bound to " + std::to_string(inverse_bind_.size()) +
                                " joints, the model's skeleton has " + std::to_string(joints));
  const size_t learned = model.learned_count();
  for (const SynergyWalker& w : walkers_) {
    if (w.blend.size() != model.styles.size()) throw std::invalid_argument("walker blend size != style count");
    Derived d;
    d.weights.resize(learned * model.sources);
    d.means.resize(learned);
    blend_styles(model, w.blend, d.weights, d.means);
    float total = 0.0f, duration = 0.0f, speed = 0.0f, curvature = 0.0f;
    for (size_t s = 0; s < model.styles.size(); ++s) total += std::max(0.0f, w.blend[s]);
    for (size_t s = 0; s < model.styles.size(); ++s) {
      const float b = total > 0 ? std::max(0.0f, w.blend[s]) / total : (s == 0);
      duration += b * model.styles[s].cycle_duration;
      speed += b * model.styles[s].speed;
      curvature += b * model.styles[s].curvature;
    }
    d.cycle_duration = duration;
    d.speed = speed;
    d.yaw_rate = w.follow_curvature ? glm::radians(curvature) / duration : 0.0f;
    derived_.push_back(std::move(d));
  }
  if (drive == Drive::Oscillators) {
    std::vector<float> cadence, phase;
    for (size_t i = 0; i < walkers_.size(); ++i) {
      cadence.push_back(1.0f / derived_[i].cycle_duration);
      phase.push_back(walkers_[i].phase);
    }
    drive_ = std::make_unique<OscillatorDrive>(model, cadence, phase);
  }
  dofs_.resize(model.dofs.size());
  source_time_.resize(model.sources);
  rotations_.resize(joints);
  translations_ = model.skeleton.offsets;
  world_.resize(joints);
}

void SynergyCrowd::pose(int i, double t, std::span<glm::quat> rotations, glm::mat4& root_transform,
                        glm::vec3& root_translation) {
  const SynergyWalker& w = walkers_[i];
  const Derived& d = derived_[i];
  if (drive_) {
    drive_->mix(i, d.weights, d.means, dofs_);
  } else {
    const double phase = w.phase + t / d.cycle_duration;
    const double cycle_pos = (phase - std::floor(phase)) * model_.samples;
    for (double& st : source_time_) st = cycle_pos;
    mix_sources(model_, d.weights, d.means, source_time_, dofs_);
  }
  // Heading and position along a straight line or a circular arc (constant yaw rate).
  const double heading = w.heading + d.yaw_rate * t;
  glm::vec2 p = w.start;
  if (std::abs(d.yaw_rate) < 1e-6f) {
    p += float(d.speed * t) * glm::vec2(std::sin(w.heading), std::cos(w.heading));
  } else {
    const double r = d.speed / d.yaw_rate;
    p += glm::vec2(float(r * (std::cos(w.heading) - std::cos(heading))), float(r * (std::sin(heading) - std::sin(w.heading))));
  }
  const float height = pose_from_dofs(model_, dofs_, static_cast<float>(heading), rotations);
  root_translation = glm::vec3(0.0f, height, 0.0f);
  root_transform = glm::translate(glm::mat4(1.0f), glm::vec3(p.x, 0.0f, p.y));
}

void SynergyCrowd::advance_to(double t) {
  if (!drive_) return;
  if (t > drive_time_) drive_->advance(t - drive_time_);
  drive_time_ = std::max(drive_time_, t);
}

glm::vec3 SynergyCrowd::evaluate(double t, std::span<gpu::SkinMatrix> out) {
  advance_to(t);
  const int joints = joint_count();
  glm::vec3 centroid(0.0f);
  for (int i = 0; i < count(); ++i) {
    glm::mat4 root;
    pose(i, t, rotations_, root, translations_[0]);
    forward_kinematics(model_.skeleton, rotations_, translations_, root, world_);
    centroid += glm::vec3(world_[0][3]);
    gpu::SkinMatrix* dst = out.data() + size_t(i) * joints;
    for (int j = 0; j < joints; ++j) dst[j] = to_skin_matrix(world_[j] * inverse_bind_[j]);
  }
  return centroid / float(count());
}

void SynergyCrowd::write_instances(std::span<gpu::InstanceData> out) const {
  for (size_t i = 0; i < walkers_.size(); ++i) {
    out[i].tint_upper = walkers_[i].tint_upper;
    out[i].tint_lower = walkers_[i].tint_lower;
  }
}

std::vector<SynergyWalker> synergy_grid(const SynergyModel& model, int count, const std::vector<int>& styles,
                                        uint64_t seed, float spacing) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  const int columns = std::max(1, static_cast<int>(std::ceil(std::sqrt(double(count)))));
  const int rows = (count + columns - 1) / columns;
  std::vector<SynergyWalker> out;
  for (int i = 0; i < count; ++i) {
    SynergyWalker w;
    const int c = i % columns, r = i / columns;
    const float jitter_x = (unit(rng) - 0.5f) * 0.3f;  // separate statements: fixed draw order
    const float jitter_z = (unit(rng) - 0.5f) * 0.3f;
    w.start = glm::vec2((c - 0.5f * (columns - 1)) * spacing + jitter_x,
                        (r - 0.5f * (rows - 1)) * spacing * 1.3f + jitter_z);
    w.phase = unit(rng);
    w.blend.assign(model.styles.size(), 0.0f);
    const int style = styles.empty() ? 0 : styles[size_t(i) % styles.size()];
    w.blend.at(static_cast<size_t>(style)) = 1.0f;
    w.tint_upper = glm::vec4(clothing_color(rng, kUpperClothing), 1.0f);
    w.tint_lower = glm::vec4(clothing_color(rng, kLowerClothing), 1.0f);
    out.push_back(std::move(w));
  }
  return out;
}

}  // namespace crowdsynth
