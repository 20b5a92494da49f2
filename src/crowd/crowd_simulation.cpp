#include "crowd/crowd_simulation.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "crowd/scene_bodies.h"

namespace crowdsynth {
namespace {

constexpr float kNoGoal = std::numeric_limits<float>::quiet_NaN();
// Low-pass time constant of the turn blend, 0.3 s: about a third of a gait cycle, so the veer style
// fades in over a step rather than flickering with the heading rate's step-to-step noise.
constexpr double kTurnBlendTau = 0.3;
// The turn weights (one per side) pass kTurnBlendStages first-order stages of kTurnBlendTau /
// stages each (the same mean delay as one stage of kTurnBlendTau). With one stage a step in the
// heading rate made the weight's slope jump, so the joint angles' third difference spiked by
// (turn style - own style) / (tau dt^2): harmless between the CMU styles, whose DOFs differ
// little, but a 100STYLE walker blended with veer_left/right reached a p99 jerk 2.4-3.4x its
// straight-line walk (emotions scene). Three stages keep the weight's third derivative finite.
constexpr int kTurnBlendStages = 3;
// The pace (the slow-down rule's times the goal's) passes kPaceStages first-order stages of
// kTurnBlendTau / stages each. With one, a step of the pace target (the slow-down rule takes it at
// the steering rate) made the stride amplitude's slope jump: the knights' humanoid that slows to a
// stand as it veers right reached a p99 joint jerk 1.95x its straight walk (1,928 / 989 rad/s^3),
// 1.0x with two stages (1,059 / 1,059). Three stages were as smooth but stopped walkers later at
// their goals (crowd_arrival_test: 93 of 98 within 0.3 m at the end, two stages 98).
constexpr int kPaceStages = 2;
// How far on along its group head's path a following member heads (follow_trail.h): shorter
// let the members weave about the path, longer cut its corners (docs/tuning.md).
constexpr float kTrailLookahead = 2.5f;
// A follower's goal gain is kFollowGoalGain times the scene's: the path it follows was turned by
// a walker at the scene's gain (its tightest turn has the radius that gain gives), and at the
// same gain a follower rounds it wider, falls behind and runs to catch up (docs/tuning.md).
constexpr float kFollowGoalGain = 2.0f;
// `in` through `stages` first-order stages of factor `alpha` (stage: their values, updated);
// returns the last stage's.
float pass_stages(float* stage, int stages, float in, float alpha) {
  for (int k = 0; k < stages; ++k) {
    stage[k] += (in - stage[k]) * alpha;
    in = stage[k];
  }
  return in;
}
// The stride amplitude (CharacterControl::gait) at pace `pace`: 1 down to `slow_min`, where the
// cadence stops falling, then the stride shortens (pace / slow_min).
float stride_amplitude(float pace, float slow_min) { return std::clamp(pace / std::max(pace, slow_min), 0.0f, 1.0f); }
// Stopping at a goal (SceneGroup::on_arrival "stop"): the pace falls as (d - kStopAim) /
// kStopDistance within kStopDistance of the goal, so the walker's speed (pace x the style's)
// decays over about one stride (1 m, the default styles' stride is 1.1-1.4 m) and it comes to rest
// kStopAim short of it, well inside a 0.3 m arrival radius. A standing walker pushed out of the
// arrival radius walks back until it is within half of it (so a jostle does not start it at every
// step). Near the goal the pace is also scaled by the cosine of the angle between heading and goal
// (0 beyond 90 deg): a walker pushed past its goal turns about its planted foot before it steps
// back, instead of walking on while it turns.
constexpr float kStopDistance = 1.0f;  // metres
constexpr float kStopAim = 0.05f;      // metres
// Urgency of a late walker: once a walker on a route has walked kLateAfter times its ideal time
// (the route's length at its starting speed) without arriving, its urgency u grows linearly from
// 0 to 1 over kUrgencyTime seconds; its goal gain is then (1 + (kUrgencyMax - 1) u) times the
// base, so the goal outvotes the avoidance of the walkers around it, and its pace does not fall
// below kLatePace u, so it pushes on through walkers standing at their goals (the body
// separation moves them aside; pushed out of their arrival radius, they walk back). Without it,
// a walker whose goal lay inside a block of walkers standing on a 1 m lattice (0.41 m gaps for
// 0.59 m bodies) was stopped by the slow-down rule or turned away along the block's edge: in the
// 1,000-character head-on crossing 57 of 1,000 were not within 0.3 m of their goals at 150 s,
// all of them around or inside the block of arrived walkers. Measured there (steering at 20 Hz):
// the goal gain alone (then ramped up over 10 s) 95 not within 0.3 m, gain and pace 0
// (docs/scenes.md has the runs).
// 1.5 x the ideal time: the crossings' mean arrival is 1.4 x (passing the other block costs
// time), so only the tail is urged.
constexpr float kLateAfter = 1.5f;
constexpr float kUrgencyTime = 20.0f;  // seconds
constexpr float kUrgencyMax = 3.0f;
constexpr float kLatePace = 0.5f;

float direction_angle(glm::vec2 v) { return std::atan2(v.x, v.y); }

}  // namespace

int steer_interval(float steer_hz, double dt) {
  if (!(steer_hz > 0.0f) || !(dt > 0.0)) throw std::invalid_argument("simulation: steer_hz and dt must be > 0");
  const double steps = std::round(1.0 / (double(steer_hz) * dt));
  return int(std::clamp(steps, 1.0, 1e6));
}

namespace {

float style_turn_rate(const SynergyModel& model, int style) {
  if (style < 0) return 0.0f;
  const SynergyStyle& s = model.styles[size_t(style)];
  return std::fabs(s.curvature) * std::numbers::pi_v<float> / 180.0f / s.cycle_duration;
}

// The pace of a walker `dist` metres from the goal it stops at.
float stop_pace(float dist) { return std::clamp((dist - kStopAim) / kStopDistance, 0.0f, 1.0f); }

}  // namespace

double gait_order_parameter(std::span<const CharacterFeedback> feedback) {
  if (feedback.empty()) return 0.0;
  double re = 0.0, im = 0.0;
  for (const CharacterFeedback& f : feedback) {
    re += std::cos(2.0 * std::numbers::pi * f.phase);
    im += std::sin(2.0 * std::numbers::pi * f.phase);
  }
  return std::hypot(re, im) / double(feedback.size());
}

CrowdSimulation::CrowdSimulation(const Scene& scene, const SynergyModel& model, const CrowdSetup& setup,
                                 CrowdAnimation& animation, SimulationOptions options)
    : scene_(scene),
      model_(model),
      setup_(setup),
      anim_(animation),
      options_(options),
      navigation_(scene.navigation, options.threads),
      locomotion_(setup.count(), options.feedback_lag, float(scene.dt), options.smoothing),
      coupling_(scene, setup.group_of, model.oscillator, int(model.sources)),
      styles_(int(model.styles.size())),
      steer_every_(steer_interval(scene.navigation.steer_hz, scene.dt)) {
  const int n = setup.count();
  if (anim_.count() != n || anim_.style_count() != styles_)
    throw std::invalid_argument("simulation: the animation does not match the scene's characters or the model's styles");
  // A set-up made by hand (not make_crowd_setup) may leave the style jitter out: none.
  setup_.jitter_style.resize(size_t(n), -1);
  setup_.jitter_amount.resize(size_t(n), 0.0f);
  for (size_t i = 0; i < size_t(n); ++i)
    if (setup_.jitter_style[i] < -1 || setup_.jitter_style[i] >= styles_ || !(setup_.jitter_amount[i] >= 0.0f) ||
        !(setup_.jitter_amount[i] <= 1.0f))
      throw std::invalid_argument("simulation: character " + std::to_string(i) + " has a bad style jitter");
  navigation_.set_obstacles(scene.circles, scene.segments);
  separation_.set_obstacles(scene.circles, scene.segments);
  radius_ = scene_body_radii(scene);
  if (radius_.size() != size_t(n)) radius_.assign(size_t(n), scene.body_radius);  // a set-up made by hand
  // The turn styles: "left" turns increase the heading (positive curvature in the model).
  turn_rate_left_ = style_turn_rate(model, scene.turn_left);
  turn_rate_right_ = style_turn_rate(model, scene.turn_right);
  position_.resize(size_t(n));
  heading_.resize(size_t(n));
  velocity_.resize(size_t(n));
  next_.resize(size_t(n));
  for (int c = 0; c < n; ++c) {
    const CharacterControl& ctl = setup.controls[size_t(c)];
    position_[size_t(c)] = ctl.position;
    heading_[size_t(c)] = ctl.heading;
    // Until measured: the style's speed scaled by the cadence jitter.
    float speed = 0.0f;
    for (int s = 0; s < styles_; ++s) speed += setup.blends[size_t(c) * size_t(styles_) + size_t(s)] * model.styles[size_t(s)].speed;
    velocity_[size_t(c)] = speed * setup.cadence_factor[size_t(c)] * heading_forward(ctl.heading);
  }
  schedule_routes();
  size_streams();
  set_up_trails();
  posed_ = setup.controls;
  last_written_ = setup.controls;
  group_blend_.resize(scene.groups.size() * size_t(styles_));
  for (size_t g = 0; g < scene.groups.size(); ++g)
    emotion_blend(scene.groups[g], 0.0, std::span<float>(group_blend_.data() + g * size_t(styles_), size_t(styles_)));
  goal_override_.resize(scene.groups.size());
  style_change_.resize(scene.groups.size());
  for (StyleChange& c : style_change_) {
    c.from.resize(size_t(styles_));
    c.to.resize(size_t(styles_));
  }
  if (options.feedback_lag == 0) locomotion_.observe(anim_.feedback(), posed_);
  rebuild_coupling();
}

// The following groups' trails: each member walks its group head's (follow_trail.h).
void CrowdSimulation::set_up_trails() {
  const int n = count();
  std::vector<int> head(static_cast<size_t>(n), -1);
  std::vector<float> follow_distance(static_cast<size_t>(n), 1.0f), lateral(static_cast<size_t>(n), 0.0f);
  std::vector<glm::vec2> dirs(static_cast<size_t>(n));
  for (size_t i = 0; i < size_t(n); ++i) {
    dirs[i] = heading_forward(heading_[i]);
    const SceneGroup& g = scene_.groups[size_t(setup_.group_of[i])];
    follow_distance[i] = g.follow.distance;
    const int leader = setup_.leader[i];
    if (leader < 0) continue;
    // A chain's first member, a squad's leader: the head (leaders come first in their group).
    if (head[size_t(leader)] < 0) head[size_t(leader)] = leader;
    head[i] = g.behaviour == Behaviour::FollowChain ? head[size_t(leader)] : leader;
    if (g.behaviour == Behaviour::FollowLeader) lateral[i] = setup_.formation[i].x;
  }
  trails_.reset(head, follow_distance, lateral, position_, dirs);
}

// The ideal time of each walker's route (walkers with waypoints of their own, not looping):
// the route's length at the start speed; kNoGoal for the others.
void CrowdSimulation::schedule_routes() {
  const int n = count();
  schedule_.assign(size_t(n), kNoGoal);
  for (int c = 0; c < n; ++c) {
    const size_t i = size_t(c);
    const SceneGroup& g = scene_.groups[size_t(setup_.group_of[i])];
    const float speed = glm::length(velocity_[i]);
    if (g.goals.empty() || g.loop || setup_.leader[i] >= 0 || g.behaviour == Behaviour::Circle || !(speed > 0.0f)) continue;
    glm::vec2 at = position_[i];
    float length = 0.0f;
    for (const glm::vec2& w : g.goals) {
      const glm::vec2 goal = g.goals_relative ? position_[i] + w : w;
      length += glm::length(goal - at);
      at = goal;
    }
    schedule_[i] = length / speed;
  }
}

// The per-character streams at their start values.
void CrowdSimulation::size_streams() {
  const int n = count();
  goal_gain_.assign(size_t(n), scene_.navigation.goal_gain);
  urgency_.assign(size_t(n), 0.0f);
  rate_.assign(size_t(n), 0.0f);
  goal_heading_.assign(size_t(n), kNoGoal);
  turn_stage_.assign(size_t(n) * 2 * kTurnBlendStages, 0.0f);
  follow_.assign(size_t(n), 1.0f);
  follow_target_.assign(size_t(n), 1.0f);
  speed_.assign(size_t(n), 1.0f);
  speed_stage_.assign(size_t(n) * kPaceStages, 1.0f);
  speed_target_.assign(size_t(n), 1.0f);
  pace_in_.assign(size_t(n), 1.0f);
  goal_pace_.assign(size_t(n), 1.0f);
  standing_.assign(size_t(n), 0);
  waypoint_.assign(size_t(n), 0);
  reached_.assign(size_t(n), 0);
  laps_.assign(size_t(n), 0);
  arrival_.assign(size_t(n), std::numeric_limits<double>::quiet_NaN());
}

void CrowdSimulation::rebuild_coupling() {
  if (!coupling_.active()) {
    anim_.set_coupling(nullptr);
    return;
  }
  // Group and pair graphs are built once; neighbour graphs again every rebuild_every seconds as
  // characters move.
  const double t = time();
  const bool due = steps_ == 0 ||
                   (scene_.coupling.radius > 0.0f && t - last_rebuild_ >= scene_.coupling.rebuild_every - 1e-9);
  if (due) {
    coupling_.rebuild(position_);
    last_rebuild_ = t;
    anim_.set_coupling(&coupling_.graph());
  }
  // The start-up ramp (SceneCoupling::ramp): smoothstep from 0 at t = 0 to 1 at t = ramp; the
  // animation gets the new strength every step until it has reached 1.
  if (coupling_strength_ >= 1.0f && steps_ > 0) return;
  const double ramp = scene_.coupling.ramp;
  const double u = ramp > 0.0 ? std::clamp(t / ramp, 0.0, 1.0) : 1.0;
  coupling_strength_ = float(u * u * (3.0 - 2.0 * u));
  anim_.set_coupling_strength(coupling_strength_);
}

void CrowdSimulation::behaviour() {
  const double t = time();
  const int n = count();
  trails_.update(position_, heading_);
  for (int c = 0; c < n; ++c) {
    const size_t i = size_t(c);
    const SceneGroup& g = scene_.groups[size_t(setup_.group_of[i])];
    const glm::vec2 p = position_[i];
    follow_target_[i] = 1.0f;
    goal_pace_[i] = 1.0f;
    const bool stops = g.on_arrival == ArrivalMode::Stop;
    const int leader = setup_.leader[i];
    if (leader >= 0) {
      // On the group head's trail (follow_trail.h): a chain member at its distance to its
      // predecessor along it, a squad member at its formation slot (beside and behind the
      // leader on the trail), the follow distance's law on the gap along the trail.
      const glm::vec2 aim = trails_.aim(c, kTrailLookahead);
      const float dist = g.behaviour == Behaviour::FollowLeader
                             ? std::max(0.0f, g.follow.distance + float(trails_.along(leader) +
                                                                        double(setup_.formation[i].y) - trails_.along(c)))
                             : trails_.distance(c, leader);
      const glm::vec2 d = aim - p;
      const FollowSpec& f = g.follow;
      follow_target_[i] = std::clamp(1.0f + f.kappa * (dist - f.distance) / f.distance, f.min_factor, f.max_factor);
      // A follower walks at most at its leader's pace (the last step's, before its low-pass, so
      // that both pass it together) plus what its distance beyond its place allows (stop_pace):
      // behind a leader that slows to a stand it slows with it and stands at its follow
      // distance, instead of walking on past it at its slowest following cadence.
      goal_pace_[i] = std::min(1.0f, pace_in_[size_t(leader)] + stop_pace(std::max(0.0f, dist - f.distance)));
      goal_heading_[i] = glm::dot(d, d) > 1e-12f ? direction_angle(d) : kNoGoal;
      continue;
    }
    if (const std::optional<glm::vec2>& sent = goal_override_[size_t(setup_.group_of[i])]) {
      const glm::vec2 d = *sent - p;
      const bool arrived = glm::dot(d, d) < scene_.arrival_radius * scene_.arrival_radius;
      goal_heading_[i] = arrived ? kNoGoal : direction_angle(d);
      if (stops) goal_pace_[i] = arrived ? 0.0f : stop_pace(std::sqrt(glm::dot(d, d)));
      continue;
    }
    if (g.behaviour == Behaviour::Circle) {
      const CircleSpec& cs = g.circle;
      const glm::vec2 r = p - cs.center;
      const float len = std::sqrt(glm::dot(r, r));
      if (len < 1e-4f) {
        goal_heading_[i] = kNoGoal;
        continue;
      }
      const glm::vec2 u = r / len;
      // Tangent with increasing heading when direction = +1 (heading = radius angle + 90 deg).
      const glm::vec2 tangent = cs.direction * glm::vec2(u.y, -u.x);
      const glm::vec2 want = tangent - std::clamp(cs.radial_gain * (len - cs.radius), -2.0f, 2.0f) * u;
      goal_heading_[i] = direction_angle(want);
      continue;
    }
    waypoint_goal(i, g, t);
  }
}

// The goal heading and pace of character i of group g walking its waypoints: the next one, and
// at a last goal where the group stops, slowing down, standing and walking back when pushed off.
void CrowdSimulation::waypoint_goal(size_t i, const SceneGroup& g, double t) {
  const glm::vec2 p = position_[i];
  const bool stops = g.on_arrival == ArrivalMode::Stop;
  const int w = waypoint_[i];
  if (g.goals.empty() || w >= int(g.goals.size())) {
    goal_heading_[i] = kNoGoal;
    return;
  }
  const glm::vec2 goal = g.goals_relative ? setup_.controls[i].position + g.goals[size_t(w)] : g.goals[size_t(w)];
  const glm::vec2 d = goal - p;
  const bool last = w + 1 == int(g.goals.size());
  if (last && stops && !g.loop) {
    // The last goal of a walker that stops there: slow down on the way in, stand on it, walk
    // back when pushed well off it.
    const float dist = std::sqrt(glm::dot(d, d));
    uint8_t& st = standing_[i];  // 0 on the way, 1 standing, 2 walking back
    if (st == 0 && dist < scene_.arrival_radius) {
      st = 1;
      ++reached_[i];
      if (std::isnan(arrival_[i])) arrival_[i] = t;
    } else if (st == 1 && dist > scene_.arrival_radius) {
      st = 2;
    } else if (st == 2 && dist < 0.5f * scene_.arrival_radius) {
      st = 1;
    }
    if (st == 1) {
      goal_heading_[i] = kNoGoal;
      goal_pace_[i] = 0.0f;
      return;
    }
    goal_heading_[i] = direction_angle(d);
    float pace = stop_pace(dist);
    if (dist < kStopDistance) pace *= std::max(0.0f, std::cos(wrap_angle(goal_heading_[i] - heading_[i])));
    goal_pace_[i] = pace;
    return;
  }
  if (glm::dot(d, d) < scene_.arrival_radius * scene_.arrival_radius) {
    ++reached_[i];
    if (last && g.loop) ++laps_[i];
    if (last && std::isnan(arrival_[i])) arrival_[i] = t;
    waypoint_[i] = last ? (g.loop ? 0 : w + 1) : w + 1;
    goal_heading_[i] = kNoGoal;  // the next goal steers from the next step on
    return;
  }
  goal_heading_[i] = direction_angle(d);
}

// The heading rates and speed targets of this steering step, with late walkers' urgency.
void CrowdSimulation::steer(double t) {
  const int n = count();
  // Late walkers' urgency (kLateAfter).
  for (int c = 0; c < n; ++c) {
    const size_t i = size_t(c);
    const bool on_route = !std::isnan(schedule_[i]) && standing_[i] != 1 && !goal_override_[size_t(setup_.group_of[i])];
    urgency_[i] = on_route ? std::clamp((float(t) - kLateAfter * schedule_[i]) / kUrgencyTime, 0.0f, 1.0f) : 0.0f;
    goal_gain_[i] = scene_.navigation.goal_gain * (1.0f + (kUrgencyMax - 1.0f) * urgency_[i]);
    if (setup_.leader[i] >= 0) goal_gain_[i] *= kFollowGoalGain;
  }
  NavigationInput in{position_, heading_, velocity_, goal_heading_, goal_gain_};
  navigation_.heading_rates(in, rate_, options_.terms, speed_target_);
  for (size_t i = 0; i < size_t(n); ++i)
    if (urgency_[i] > 0.0f) speed_target_[i] = std::max(speed_target_[i], kLatePace * urgency_[i]);
}

// Character i's two turn styles (left, right) filtered through kTurnBlendStages low-pass stages
// towards their weights at heading rate `rate`; side_mu gets the last stages' values.
void CrowdSimulation::turn_stages(size_t i, float rate, float stage_alpha, float (&side_mu)[2]) {
  float target[2] = {0.0f, 0.0f};
  if (rate > 0.0f && turn_rate_left_ > 0.0f) target[0] = std::min(1.0f, rate / turn_rate_left_);
  if (rate < 0.0f && turn_rate_right_ > 0.0f) target[1] = std::min(1.0f, -rate / turn_rate_right_);
  // The turn styles are walking turns: below the pace at which the stride shortens (slow_min)
  // their weight falls with the stride amplitude, so a walker slowing to a stand, or turning on
  // the spot, stands and turns in its own style (the veer styles' mean poses stand on unequal
  // legs: the left and right soles of the crossing's veer_right walkers were 0.75 cm apart, now
  // 0.42).
  const float striding = stride_amplitude(speed_[i], scene_.navigation.slow_min);  // the last step's
  for (int side = 0; side < 2; ++side) {
    target[side] *= striding;
    side_mu[side] = pass_stages(turn_stage_.data() + (i * 2 + size_t(side)) * kTurnBlendStages,
                                kTurnBlendStages, target[side], stage_alpha);
  }
}

// Bodies apart: the separation's move of a root moves its anchor with it; the positions and
// controls take the separated roots.
void CrowdSimulation::separate_bodies(std::span<CharacterControl> controls) {
  const int n = count();
  if (options_.separate) separation_stats_ = separation_.separate(next_, radius_);
  for (int c = 0; c < n; ++c) {
    const size_t i = size_t(c);
    const glm::vec2 moved = next_[i] - controls[i].position;
    if (moved.x != 0.0f || moved.y != 0.0f) {
      locomotion_.shift_anchor(c, moved);
      for (FootPlant& p : controls[i].plant) p.target += moved;
    }
    position_[i] = next_[i];
    controls[i].position = next_[i];
  }
}

void CrowdSimulation::step() {
  const int n = count();
  const float dt = float(scene_.dt);
  const double t = time();
  behaviour();
  // Steering at its own rate (NavigationParams::steer_hz): the heading rates and paces of the last
  // evaluation are held in between.
  if (steps_ % steer_every_ == 0) steer(t);

  for (size_t g = 0; g < scene_.groups.size(); ++g)
    group_base_blend(g, t + scene_.dt, std::span<float>(group_blend_.data() + g * size_t(styles_), size_t(styles_)));
  const float turn_alpha = float(1.0 - std::exp(-scene_.dt / kTurnBlendTau));
  const float stage_alpha = float(1.0 - std::exp(-scene_.dt * kTurnBlendStages / kTurnBlendTau));
  const float pace_alpha = float(1.0 - std::exp(-scene_.dt * kPaceStages / kTurnBlendTau));
  std::span<CharacterControl> controls = anim_.controls();
  std::span<float> blends = anim_.blends();
  for (int c = 0; c < n; ++c) {
    const size_t i = size_t(c);
    const float rate = rate_[i];
    heading_[i] = wrap_angle(heading_[i] + dt * rate);
    // Style: the group's emotion blend with the turn style mixed in.
    float side_mu[2];  // left, right
    turn_stages(i, rate, stage_alpha, side_mu);
    const float mu = std::min(1.0f, side_mu[0] + side_mu[1]);  // the stages are linear: <= 1
    std::span<float> row = blends.subspan(i * size_t(styles_), size_t(styles_));
    const float* base = group_blend_.data() + size_t(setup_.group_of[i]) * size_t(styles_);
    // The character's own style jitter applies to the group's part, not to the turn style.
    const float keep = 1.0f - setup_.jitter_amount[i];
    for (int s = 0; s < styles_; ++s) row[size_t(s)] = (1.0f - mu) * keep * base[s];
    if (setup_.jitter_style[i] >= 0) row[size_t(setup_.jitter_style[i])] += (1.0f - mu) * setup_.jitter_amount[i];
    if (scene_.turn_left >= 0) row[size_t(scene_.turn_left)] += side_mu[0];
    if (scene_.turn_right >= 0) row[size_t(scene_.turn_right)] += side_mu[1];
    // Pace: the slow-down rule's and the goal's, low-passed (kPaceStages); the cadence falls
    // to slow_min of the style's, then the stride shortens (gait), so the speed is pace x the
    // style's and a pace of 0 stands (NavigationParams::slow_*).
    pace_in_[i] = speed_target_[i] * goal_pace_[i];
    speed_[i] = pass_stages(speed_stage_.data() + i * kPaceStages, kPaceStages, pace_in_[i], pace_alpha);
    const float cadence_pace = std::max(speed_[i], scene_.navigation.slow_min);
    const float gait = stride_amplitude(speed_[i], scene_.navigation.slow_min);
    // The follow factor too: unfiltered, a squad follower's cadence followed the distance to its
    // aim point step by step, the planted-foot extrapolation (locomotion) amplifies a
    // step-to-step alternation of the feet 7x into the root, and the loop through the distance
    // rang up to root jumps of +-0.14 m and 182 mm foot slips per step (following scene, 30.8 s).
    follow_[i] += (follow_target_[i] - follow_[i]) * turn_alpha;
    // Cadence: the blend's, times the character's jitter and the following factor.
    const float cadence = blend_cadence(model_, row) * setup_.cadence_factor[i] * follow_[i] * cadence_pace;
    // Velocity for the predictive term: the planned one, cadence x the blend's stride (style speed
    // x cycle duration) along the heading. The root's own velocity ripples with the gait (0.1 to
    // 1.6 m/s within a step for the straight style), and predicting from it throws co-walking
    // neighbours at each other.
    velocity_[i] = blend_stride(model_, row) * cadence * gait * heading_forward(heading_[i]);
    // Root from the planted foot (its smoothing starts at the planned velocity).
    FootPlant plant[2];
    const glm::vec2 next = locomotion_.place(c, heading_[i], position_[i], gait, plant, velocity_[i]);
    next_[i] = next;
    controls[i] = CharacterControl{next, heading_[i], cadence, gait, {plant[0], plant[1]}};
  }
  separate_bodies(controls);
  ++steps_;
  if (coupling_.active()) rebuild_coupling();
  anim_.step(scene_.dt);
  // The feedback is of this step (lag 0) or of the previous one (lag 1, whose controls are in
  // last_written_).
  if (options_.feedback_lag == 0) {
    std::copy(controls.begin(), controls.end(), posed_.begin());
  } else {
    posed_ = last_written_;
    std::copy(controls.begin(), controls.end(), last_written_.begin());
  }
  locomotion_.observe(anim_.feedback(), posed_);
}

void CrowdSimulation::group_base_blend(size_t group, double t, std::span<float> out) const {
  const StyleChange& c = style_change_[group];
  if (!c.active) {
    emotion_blend(scene_.groups[group], t, out);
    return;
  }
  const float mu = float(std::clamp((t - c.at) / c.over, 0.0, 1.0));
  for (size_t s = 0; s < out.size(); ++s) out[s] = mu * c.to[s] + (1.0f - mu) * c.from[s];
}

void CrowdSimulation::set_group_goal(int group, glm::vec2 goal) {
  goal_override_.at(size_t(group)) = goal;
}

std::optional<glm::vec2> CrowdSimulation::group_goal(int group) const { return goal_override_.at(size_t(group)); }

void CrowdSimulation::set_group_style(int group, std::span<const float> blend, double over) {
  StyleChange& c = style_change_.at(size_t(group));
  if (blend.size() != size_t(styles_))
    throw std::invalid_argument("set_group_style: the blend has " + std::to_string(blend.size()) +
                                " weights, the model has " + std::to_string(styles_) + " styles");
  if (!(over > 0.0)) throw std::invalid_argument("set_group_style: the change must last > 0 s");
  const std::span<const float> now = group_blend(group);
  std::copy(now.begin(), now.end(), c.from.begin());
  std::copy(blend.begin(), blend.end(), c.to.begin());
  c.at = time();
  c.over = over;
  c.active = true;
}

std::span<const float> CrowdSimulation::group_blend(int group) const {
  if (group < 0 || size_t(group) >= scene_.groups.size()) throw std::out_of_range("group_blend: no such group");
  return std::span<const float>(group_blend_.data() + size_t(group) * size_t(styles_), size_t(styles_));
}

}  // namespace crowdsynth
