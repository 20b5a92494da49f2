#include "anim/crowd_animation.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <glm/gtc/matrix_transform.hpp>

#include "anim/forward_kinematics.h"
#include "anim/skinning.h"
#include "anim/synergy_mixing.h"

namespace crowdsynth {
namespace {

int require_joint(const Skeleton& skeleton, const char* name) {
  for (int j = 0; j < skeleton.joint_count(); ++j)
    if (skeleton.names[j] == name) return j;
  throw std::invalid_argument(std::string("the model's skeleton has no joint \"") + name + "\"");
}

// Share of the cycle in a contact window [begin, end) of phases (wrapping when begin > end).
float window_share(float begin, float end) {
  const float share = end - begin;
  return share >= 0.0f ? share : share + 1.0f;
}

}  // namespace

ContactRule contact_rule(const SynergyModel& model) {
  ContactRule rule;
  if (model.styles.empty() || model.samples == 0) return rule;
  const Skeleton& skeleton = model.skeleton;
  const int joints = skeleton.joint_count();
  const int feet[2] = {require_joint(skeleton, "lfoot"), require_joint(skeleton, "rfoot")};
  const size_t learned = model.learned_count();
  std::vector<float> weights(learned * model.sources), means(learned), dofs(model.dofs.size());
  std::vector<float> blend(model.styles.size(), 0.0f);
  blend[0] = 1.0f;
  blend_styles(model, blend, weights, means);
  std::vector<double> source_time(model.sources);
  std::vector<glm::quat> rotations(joints);
  std::vector<glm::vec3> translations = skeleton.offsets;
  std::vector<glm::mat4> world(joints);
  std::vector<float> heights;
  for (uint32_t t = 0; t < model.samples; ++t) {
    std::fill(source_time.begin(), source_time.end(), double(t));
    mix_sources(model, weights, means, source_time, dofs);
    translations[0] = glm::vec3(0.0f, pose_from_dofs(model, dofs, 0.0f, rotations), 0.0f);
    forward_kinematics(skeleton, rotations, translations, glm::mat4(1.0f), world);
    for (int f : feet) heights.push_back(world[f][3][1]);
  }
  const SynergyStyle& s = model.styles[0];
  const float share = 0.5f * (window_share(s.left_contact_begin, s.left_contact_end) +
                              window_share(s.right_contact_begin, s.right_contact_end));
  std::sort(heights.begin(), heights.end());
  const size_t k = std::min(heights.size() - 1, static_cast<size_t>(share * float(heights.size())));
  rule.stance_height = heights[k];
  rule.ankle_height = heights[k / 2];
  return rule;
}

std::vector<float> standing_root_offsets(const SynergyModel& model, const ContactRule& rule) {
  std::vector<float> out(model.styles.size(), 0.0f);
  bool has_height = false;
  for (const DofChannel& c : model.dofs) has_height |= c.kind == DofKind::RootHeight && c.learned;
  if (!has_height) return out;
  const Skeleton& skeleton = model.skeleton;
  const int joints = skeleton.joint_count();
  const int feet[2] = {require_joint(skeleton, "lfoot"), require_joint(skeleton, "rfoot")};
  // The toes, where the skeleton has them: a planted foot lies flat along its rest direction, so
  // a planted toe joint is at the ankle's height plus its rest offset.
  int toes[2] = {-1, -1};
  for (int j = 0; j < joints; ++j) {
    if (skeleton.names[j] == "ltoes" && skeleton.parents[j] == feet[0]) toes[0] = j;
    if (skeleton.names[j] == "rtoes" && skeleton.parents[j] == feet[1]) toes[1] = j;
  }
  std::vector<float> dofs(model.dofs.size());
  std::vector<glm::quat> rotations(joints);
  std::vector<glm::vec3> translations = skeleton.offsets;
  std::vector<glm::mat4> world(joints);
  for (size_t s = 0; s < model.styles.size(); ++s) {
    size_t learned = 0;
    for (size_t d = 0; d < model.dofs.size(); ++d)
      dofs[d] = model.dofs[d].learned ? model.styles[s].means[learned++] : model.dofs[d].fill;
    translations[0] = glm::vec3(0.0f, pose_from_dofs(model, dofs, 0.0f, rotations), 0.0f);
    forward_kinematics(skeleton, rotations, translations, glm::mat4(1.0f), world);
    // The rise that lifts the most sunken of ankles and toes to its planted height.
    float rise = -1e30f;
    for (int f = 0; f < 2; ++f) {
      rise = std::max(rise, rule.ankle_height - world[feet[f]][3][1]);
      if (toes[f] >= 0)
        rise = std::max(rise, rule.ankle_height + skeleton.offsets[toes[f]].y - world[toes[f]][3][1]);
    }
    out[s] = rise;
  }
  return out;
}

CrowdStart crowd_start(const SynergyModel& model, std::span<const SynergyWalker> walkers) {
  CrowdStart out;
  for (const SynergyWalker& w : walkers) {
    if (w.blend.size() != model.styles.size()) throw std::invalid_argument("walker blend size != style count");
    float total = 0.0f, duration = 0.0f;
    for (float b : w.blend) total += std::max(0.0f, b);
    for (size_t s = 0; s < model.styles.size(); ++s) {
      const float b = total > 0.0f ? std::max(0.0f, w.blend[s]) / total : (s == 0 ? 1.0f : 0.0f);
      duration += b * model.styles[s].cycle_duration;
    }
    out.controls.push_back({w.start, w.heading, 1.0f / duration});
    out.blends.insert(out.blends.end(), w.blend.begin(), w.blend.end());
    out.phase.push_back(w.phase);
    out.tints.push_back({w.tint_upper, w.tint_lower});
  }
  return out;
}

CpuCrowdAnimation::CpuCrowdAnimation(const SynergyModel& model, std::span<const glm::mat4> inverse_bind,
                                     std::span<const CharacterControl> controls, std::span<const float> blends,
                                     std::span<const float> phase)
    : CpuCrowdAnimation(model, [&] {
        const int joints = model.skeleton.joint_count();
        if (static_cast<int>(inverse_bind.size()) != joints)
          throw std::invalid_argument("mesh is bound to " + std::to_string(inverse_bind.size()) +
                                      " joints, the model's skeleton has " + std::to_string(joints));
        return uniform_bodies(model.skeleton, inverse_bind, controls.size());
      }(), controls, blends, phase) {}

CpuCrowdAnimation::CpuCrowdAnimation(const SynergyModel& model, const CrowdBodies& bodies,
                                     std::span<const CharacterControl> controls, std::span<const float> blends,
                                     std::span<const float> phase)
    : model_(model),
      bodies_(bodies),
      controls_(controls.begin(), controls.end()),
      blends_(blends.begin(), blends.end()),
      drive_(model,
             [&] {
               std::vector<float> cadence;
               for (const CharacterControl& c : controls) cadence.push_back(c.cadence_hz);
               return cadence;
             }(),
             phase),
      rule_(contact_rule(model)),
      standing_(standing_root_offsets(model, rule_)) {
  for (size_t d = 0; d < model.dofs.size(); ++d)
    if (model.dofs[d].kind == DofKind::RootHeight && model.dofs[d].learned) root_height_dof_ = int(d);
  const int joints = model.skeleton.joint_count();
  bodies_.validate(model.skeleton, controls_.size());
  if (blends_.size() != controls_.size() * model.styles.size())
    throw std::invalid_argument("blends must hold one weight per character and style");
  left_foot_ = require_joint(model.skeleton, "lfoot");
  right_foot_ = require_joint(model.skeleton, "rfoot");
  for (int f = 0; f < 2; ++f) {
    legs_[f] = leg_or_none(model.skeleton, f);
    if (legs_[f].ankle >= 0) below_[f] = joints_below(model.skeleton, legs_[f].ankle);
    toes_[f] = toe_points(model.skeleton, legs_[f]);
  }
  const size_t n = controls_.size();
  feedback_.resize(n);
  skins_.resize(n * joints);
  dofs_.resize(n * model.dofs.size());
  world_.resize(n * joints);
  weights_.resize(model.learned_count() * model.sources);
  means_.resize(model.learned_count());
  rotations_.resize(joints);
  translations_ = model.skeleton.offsets;
  for (int c = 0; c < count(); ++c) pose_character(c);
}

float checked_coupling_strength(float strength) {
  if (!(strength >= 0.0f && strength <= 1.0f))
    throw std::invalid_argument("coupling strength " + std::to_string(strength) + " is not in [0, 1]");
  return strength;
}

void CpuCrowdAnimation::set_coupling(const CouplingGraph* graph) {
  if (graph && graph->nodes() != count())
    throw std::invalid_argument("coupling graph has " + std::to_string(graph->nodes()) + " nodes for " +
                                std::to_string(count()) + " characters");
  coupling_ = graph;
  scaled_stale_ = true;
  apply_coupling();
}

void CpuCrowdAnimation::set_coupling_strength(float strength) {
  coupling_strength_ = checked_coupling_strength(strength);
  apply_coupling();
}

void CpuCrowdAnimation::apply_coupling() {
  if (coupling_ == nullptr || coupling_strength_ == 1.0f) {
    drive_.set_coupling(coupling_);
    return;
  }
  if (scaled_stale_) {  // the strength alone changes every step of a ramp: weights only
    scaled_.offsets.assign(coupling_->offsets.begin(), coupling_->offsets.end());
    scaled_.neighbours.assign(coupling_->neighbours.begin(), coupling_->neighbours.end());
    scaled_.weights.resize(coupling_->neighbours.size());
    scaled_stale_ = false;
  }
  for (size_t e = 0; e < scaled_.weights.size(); ++e)
    scaled_.weights[e] = (coupling_->weights.empty() ? 1.0f : coupling_->weights[e]) * coupling_strength_;
  drive_.set_coupling(&scaled_);
}

void CpuCrowdAnimation::step(double dt) {
  OscillatorState<float>& state = drive_.state();
  const double factor = 2.0 * std::numbers::pi * model_.lut.period_factor;
  for (int c = 0; c < count(); ++c) {
    assert(valid_control(controls_[c]));
    state.w0[c] = static_cast<float>(factor * controls_[c].cadence_hz);
  }
  drive_.advance(dt);
  for (int c = 0; c < count(); ++c) pose_character(c);
}

void CpuCrowdAnimation::pose_character(int c) {
  const int joints = model_.skeleton.joint_count();
  const size_t styles = model_.styles.size();
  const CharacterControl& control = controls_[c];
  std::span<float> dofs(dofs_.data() + size_t(c) * model_.dofs.size(), model_.dofs.size());
  blend_styles(model_, std::span<const float>(blends_.data() + size_t(c) * styles, styles), weights_, means_);
  // The stride amplitude scales the blended source weights (the GPU mix pass: the same product).
  if (control.gait != 1.0f)
    for (float& w : weights_) w *= control.gait;
  drive_.mix(c, weights_, means_, dofs);
  if (control.gait != 1.0f && root_height_dof_ >= 0) {
    // The standing pose's root rise (standing_root_offsets), blended as the means are.
    const std::span<const float> blend(blends_.data() + size_t(c) * styles, styles);
    float total = 0.0f, rise = 0.0f;
    for (float b : blend) total += std::max(0.0f, b);
    for (size_t s = 0; s < styles; ++s)
      rise += (total > 0.0f ? std::max(0.0f, blend[s]) / total : (s == 0 ? 1.0f : 0.0f)) * standing_[s];
    dofs[size_t(root_height_dof_)] += (1.0f - control.gait) * rise;
  }
  const float height = pose_from_dofs(model_, dofs, control.heading, rotations_);
  const CharacterBody& body = bodies_.characters[c];
  const BodyType& type = bodies_.types[body.type];
  std::copy(type.skeleton.offsets.begin(), type.skeleton.offsets.end(), translations_.begin());
  translations_[0] = glm::vec3(control.position.x, body_root_height(type, height), control.position.y);
  std::span<glm::mat4> world(world_.data() + size_t(c) * joints, joints);
  forward_kinematics(type.skeleton, rotations_, translations_, glm::mat4(1.0f), world);
  // The ankles as the model poses them, then the plants (in the unscaled pose: the size below
  // moves a target given in the world to where it is drawn).
  const glm::vec3 model_feet[2] = {glm::vec3(world[left_foot_][3]), glm::vec3(world[right_foot_][3])};
  for (int f = 0; f < 2; ++f)
    if (control.plant[f].weight > 0.0f)
      plant_foot(legs_[f], below_[f], body_unscaled_ground(control, body, control.plant[f].target),
                 control.plant[f].weight, world);
  // Every foot's ground contact (the sole's heel and toe kept out of the floor) and an unplanted
  // foot's swing clearance, whose floors are the type's: a planted ankle's height plus the ball's
  // and tip's rest offsets.
  const float ankle_floor = type.root_height_scale * rule_.ankle_height + type.root_height_offset;
  for (int f = 0; f < 2; ++f) {
    FootGround g;  // a skeleton without a ball still has its heel held (as anim_fk.comp does)
    g.points[0] = toes_[f].ball;
    g.points[1] = toes_[f].tip;
    if (toes_[f].ball >= 0) {
      g.floors[0] = ankle_floor + type.skeleton.offsets[size_t(toes_[f].ball)].y;
      g.floors[1] = toes_[f].tip >= 0 ? g.floors[0] + type.skeleton.offsets[size_t(toes_[f].tip)].y : 0.0f;
    }
    g.heel = type.heel[size_t(f)];
    g.toe = type.toe[size_t(f)];
    g.ankle_floor = ankle_floor;
    clear_foot(legs_[f], below_[f], g, control.plant[f].clear, world);
  }
  const glm::mat4 size = body_scale_matrix(control, body);  // identity at scale 1
  if (body.height_scale != 1.0f || body.width_scale != 1.0f)
    for (glm::mat4& m : world) m = size * m;
  gpu::SkinMatrix* skin = skins_.data() + size_t(c) * joints;
  for (int j = 0; j < joints; ++j) skin[j] = to_skin_matrix(world[j] * type.inverse_bind[j]);

  // Feet in the heading frame: undo the root's ground position and heading.
  const float cs = std::cos(control.heading), sn = std::sin(control.heading);
  auto to_heading_frame = [&](glm::vec3 world_point) {
    const glm::vec3 p = world_point - glm::vec3(control.position.x, 0.0f, control.position.y);
    // Inverse of rotateY(heading): x' = cos x - sin z, z' = sin x + cos z.
    return glm::vec3(cs * p.x - sn * p.z, p.y, sn * p.x + cs * p.z);
  };
  CharacterFeedback& fb = feedback_[c];
  fb.left_foot = to_heading_frame(glm::vec3(size * glm::vec4(model_feet[0], 1.0f)));
  fb.right_foot = to_heading_frame(glm::vec3(size * glm::vec4(model_feet[1], 1.0f)));
  const glm::vec3 left_drawn = to_heading_frame(glm::vec3(world[left_foot_][3]));
  const glm::vec3 right_drawn = to_heading_frame(glm::vec3(world[right_foot_][3]));
  fb.left_drawn = glm::vec2(left_drawn.x, left_drawn.z);
  fb.right_drawn = glm::vec2(right_drawn.x, right_drawn.z);
  fb.phase = static_cast<float>(drive_.phase(c));
  const float stance = body_stance_height(type, body, rule_.stance_height);
  fb.contacts = (fb.left_foot.y < stance ? kLeftStance : 0u) | (fb.right_foot.y < stance ? kRightStance : 0u);
}

}  // namespace crowdsynth
