#include "crowd/crowd_metrics.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <cstdio>
#include <limits>

#include <nlohmann/json.hpp>

#include "io/readable_number.h"

namespace crowdsynth {
namespace {
constexpr int kSlipBins = 1000;       // 0.1 mm each
constexpr double kSlipBin = 1.0e-4;   // metres
constexpr float kSeparationSearch = 3.0f;  // metres: minimum separation looked for within this

double percentile(const std::vector<int64_t>& hist, int64_t total, double q) {
  if (total == 0) return 0.0;
  const int64_t want = int64_t(std::ceil(q * double(total)));
  int64_t seen = 0;
  for (size_t b = 0; b < hist.size(); ++b) {
    seen += hist[b];
    if (seen >= want) return double(b + 1) * kSlipBin;
  }
  return double(hist.size()) * kSlipBin;
}
}  // namespace

CrowdMetrics::CrowdMetrics(const CrowdSimulation& sim, double order_every)
    : dt_(sim.scene().dt), order_every_(order_every), grid_(kSeparationSearch) {
  const size_t n = size_t(sim.count());
  prev_pos_.assign(sim.positions().begin(), sim.positions().end());
  start_pos_ = prev_pos_;
  for (auto& f : prev_foot_) f.assign(n, glm::vec2(0.0f));
  prev_contacts_.assign(n, 0);
  prev_stance_.assign(n, -1);
  hist_anchor_.assign(kSlipBins + 1, 0);
  hist_contact_.assign(kSlipBins + 1, 0);
  r_.scene = sim.scene().name;
  r_.characters = int(n);
  r_.dt = dt_;
  r_.search_radius = kSeparationSearch;
  r_.min_separation = kSeparationSearch;
  r_.min_ankle_height = std::numeric_limits<double>::infinity();
  r_.min_gap = kSeparationSearch;
  // Ideal times: the route from the start through every waypoint at the starting speed.
  ideal_.assign(n, std::numeric_limits<double>::quiet_NaN());
  for (size_t c = 0; c < n; ++c) {
    const SceneGroup& g = sim.scene().groups[size_t(sim.setup().group_of[c])];
    if (g.goals.empty() || g.loop || sim.leaders()[c] >= 0 || g.behaviour == Behaviour::Circle) continue;
    const double speed = glm::length(sim.velocities()[c]);
    if (!(speed > 0.0)) continue;
    glm::vec2 at = start_pos_[c];
    double length = 0.0;
    for (const glm::vec2& w : g.goals) {
      const glm::vec2 goal = g.goals_relative ? start_pos_[c] + w : w;
      length += double(glm::length(goal - at));
      at = goal;
    }
    ideal_[c] = length / speed;
  }
  r_.order.reserve(size_t(sim.scene().duration / order_every) + 4);
  r_.coupling_active = sim.coupling().active();
  if (r_.coupling_active) r_.coupling_start = sim.coupling().report(n > 3000 ? 60 : 300);
  for (const SceneGroup& g : sim.scene().groups)
    r_.group_order.push_back({g.name, g.count, g.coupling.topology != GroupTopology::None, 0.0, -1.0});
  group_sums_.assign(3 * r_.group_order.size(), 0.0);
  r_.events_between.assign(r_.group_order.size() * r_.group_order.size(), 0);
  sample_order(sim, 0.0);
  next_order_ = order_every_;
}

void CrowdMetrics::sample_order(const CrowdSimulation& sim, double t) {
  const std::span<const CharacterFeedback> fb = sim.feedback();
  const double rr = gait_order_parameter(fb);
  r_.order.push_back({t, rr});
  if (rr >= 0.99 && r_.time_to_order_099 < 0.0) r_.time_to_order_099 = t;
  // Per group in one pass over the crowd: sums of exp(i 2 pi phase), as gait_order_parameter.
  const std::vector<int>& group_of = sim.setup().group_of;
  std::fill(group_sums_.begin(), group_sums_.end(), 0.0);
  for (size_t c = 0; c < fb.size() && c < group_of.size(); ++c) {
    const size_t g = size_t(group_of[c]);
    if (g >= r_.group_order.size()) continue;
    group_sums_[3 * g] += std::cos(2.0 * std::numbers::pi * fb[c].phase);
    group_sums_[3 * g + 1] += std::sin(2.0 * std::numbers::pi * fb[c].phase);
    group_sums_[3 * g + 2] += 1.0;
  }
  for (size_t g = 0; g < r_.group_order.size(); ++g) {
    GroupOrder& o = r_.group_order[g];
    const double members = group_sums_[3 * g + 2];
    o.count = int(members);
    o.final_order = members > 0.0 ? std::hypot(group_sums_[3 * g], group_sums_[3 * g + 1]) / members : 0.0;
    if (o.final_order >= 0.99 && o.time_to_order_099 < 0.0) o.time_to_order_099 = t;
  }
}

void CrowdMetrics::slip_sample(SlipStats& s, std::vector<int64_t>& hist, double d) {
  s.max = std::max(s.max, d);
  ++s.samples;
  hist[size_t(std::min<double>(kSlipBins, std::floor(d / kSlipBin)))]++;
}

void CrowdMetrics::observe(const CrowdSimulation& sim) {
  const size_t n = size_t(sim.count());
  const std::span<const glm::vec2> pos = sim.positions();
  // Collisions and separation (grid over the current positions).
  grid_.build(pos);
  const std::span<const int32_t> order = grid_.order();
  const std::span<const float> radius = sim.body_radii();
  const float search2 = kSeparationSearch * kSeparationSearch;
  const double t = sim.time();
  const bool lanes = t + 1e-9 >= next_order_;
  for (size_t i = 0; i < n; ++i) {
    grid_.for_each_row(pos[i], kSeparationSearch, [&](int32_t b, int32_t e) {
      for (int32_t k = b; k < e; ++k) {
        const size_t j = size_t(order[size_t(k)]);
        if (j <= i) continue;
        const glm::vec2 d = pos[j] - pos[i];
        const float d2 = glm::dot(d, d);
        if (d2 >= search2) continue;
        const double dist = std::sqrt(double(d2));
        if (dist < r_.min_separation || !r_.min_separation_found) {
          r_.min_separation = std::min(r_.min_separation_found ? r_.min_separation : dist, dist);
          r_.min_separation_found = true;
        }
        const float contact = radius[i] + radius[j];
        r_.min_gap = std::min(r_.min_gap, dist - double(contact));
        if (d2 < contact * contact) {
          const uint64_t key = uint64_t(i) << 32 | uint64_t(j);
          pairs_[0].insert(key);
          if (dist < double(contact) - 0.01) pairs_[1].insert(key);
          if (dist < 0.5 * double(contact)) pairs_[2].insert(key);
          ++r_.collision_pair_steps;
          const glm::vec2 dp = prev_pos_[j] - prev_pos_[i];
          if (glm::dot(dp, dp) >= contact * contact) {
            ++r_.collision_events;
            const size_t groups = r_.group_order.size();
            const std::vector<int>& group_of = sim.setup().group_of;
            if (i < group_of.size() && j < group_of.size()) {
              const size_t a = size_t(std::min(group_of[i], group_of[j])), b = size_t(std::max(group_of[i], group_of[j]));
              if (b < groups) ++r_.events_between[a * groups + b];
            }
          }
        }
      }
    });
  }
  if (lanes) lane_sample(sim);
  for (size_t i = 0; i < n; ++i) path_ += double(glm::length(pos[i] - prev_pos_[i]));
  std::copy(pos.begin(), pos.end(), prev_pos_.begin());

  feet_sample(sim);
  have_prev_ = true;
  if (lanes) {
    sample_order(sim, t);
    next_order_ += order_every_;
  }
}

// Feet: slip and penetration, in the world frame of the controls that posed them.
void CrowdMetrics::feet_sample(const CrowdSimulation& sim) {
  const size_t n = size_t(sim.count());
  const std::span<const CharacterFeedback> fb = sim.feedback();
  const std::span<const CharacterControl> posed = sim.posed();
  for (size_t c = 0; c < n; ++c) {
    const glm::vec3 model[2] = {fb[c].left_foot, fb[c].right_foot};
    const glm::vec2 drawn[2] = {fb[c].left_drawn, fb[c].right_drawn};  // the plants applied
    const int stance = sim.locomotion().stance(int(c));
    for (int f = 0; f < 2; ++f) {
      r_.min_ankle_height = std::min(r_.min_ankle_height, double(model[f].y));
      const glm::vec2 w = world_of(posed[c], glm::vec3(drawn[f].x, model[f].y, drawn[f].y));
      if (have_prev_) {
        const uint32_t bit = f == 0 ? kLeftStance : kRightStance;
        const double d = glm::length(w - prev_foot_[f][c]);
        if ((fb[c].contacts & bit) && (prev_contacts_[c] & bit)) {
          slip_sample(r_.contact_slip, hist_contact_, d);
          sum_contact_ += d;
        }
        if (stance == f && prev_stance_[c] == f) {
          slip_sample(r_.anchored_slip, hist_anchor_, d);
          sum_anchor_ += d;
        }
      }
      prev_foot_[f][c] = w;
    }
    prev_contacts_[c] = fb[c].contacts;
    prev_stance_[c] = int8_t(stance);
  }
}

void CrowdMetrics::lane_sample(const CrowdSimulation& sim) {
  // The grid of this step's positions (observe built it); neighbours within kLaneRadius.
  constexpr float kLaneRadius = 2.0f;
  const std::span<const glm::vec2> pos = sim.positions();
  const std::span<const float> heading = sim.headings();
  const std::span<const int32_t> order = grid_.order();
  for (size_t i = 0; i < pos.size(); ++i) {
    int same = 0, other = 0;
    grid_.for_each_row(pos[i], kLaneRadius, [&](int32_t b, int32_t e) {
      for (int32_t k = b; k < e; ++k) {
        const size_t j = size_t(order[size_t(k)]);
        const glm::vec2 d = pos[j] - pos[i];
        if (j == i || glm::dot(d, d) >= kLaneRadius * kLaneRadius) continue;
        (std::cos(heading[j] - heading[i]) >= 0.0f ? same : other) += 1;
      }
    });
    if (other == 0) continue;
    lane_sum_ += double(same) / double(same + other);
    ++r_.lane_samples;
  }
}

void CrowdMetrics::observe_dofs(std::span<const float> dofs, std::span<const uint8_t> angle) {
  if (angle.empty() || dofs.size() % angle.size() != 0) return;
  for (auto& h : dof_hist_)
    if (h.size() != dofs.size()) h.assign(dofs.size(), 0.0f);
  if (dof_frames_ >= 3) {
    const double inv = 1.0 / (dt_ * dt_ * dt_);
    const size_t per = angle.size();
    for (size_t k = 0; k < dofs.size(); ++k) {
      if (!angle[k % per]) continue;
      const double j = std::fabs(double(dofs[k]) - 3.0 * dof_hist_[0][k] + 3.0 * dof_hist_[1][k] - dof_hist_[2][k]) * inv;
      r_.max_jerk = std::max(r_.max_jerk, j);
      jerk_sum_ += j;
      ++jerk_n_;
    }
    r_.jerk_measured = true;
  }
  // Shift: hist[0] = newest.
  std::swap(dof_hist_[2], dof_hist_[1]);
  std::swap(dof_hist_[1], dof_hist_[0]);
  std::copy(dofs.begin(), dofs.end(), dof_hist_[0].begin());
  dof_frames_ = std::min(dof_frames_ + 1, 3);
}

MetricsReport CrowdMetrics::report(const CrowdSimulation& sim, int lambda2_iterations) const {
  MetricsReport r = r_;
  r.seconds = sim.time();
  r.steps = sim.steps();
  r.arrival_times.assign(sim.arrival_times().begin(), sim.arrival_times().end());
  double sum = 0.0;
  for (int c = 0; c < sim.count(); ++c) {
    const SceneGroup& g = sim.scene().groups[size_t(sim.setup().group_of[size_t(c)])];
    const bool has_goal = !g.goals.empty() && sim.leaders()[size_t(c)] < 0 && g.behaviour != Behaviour::Circle;
    r.with_goal += has_goal;
    r.looping += has_goal && g.loop;
    r.waypoints_reached += sim.waypoints_reached()[size_t(c)];
    r.reached_any += sim.waypoints_reached()[size_t(c)] > 0;
    r.laps += sim.laps()[size_t(c)];
    const double a = r.arrival_times[size_t(c)];
    if (!std::isnan(a)) {
      ++r.arrivals;
      sum += a;
      r.max_arrival = std::max(r.max_arrival, a);
    }
  }
  r.mean_arrival = r.arrivals ? sum / r.arrivals : 0.0;
  // When 95 % of the characters with goals had arrived; the ideal times of those who arrived;
  // who stands within 0.3 m of the last goal now.
  std::vector<double> times;
  double ideal = 0.0;
  int ideal_n = 0;
  for (int c = 0; c < sim.count(); ++c) {
    const double a = r.arrival_times[size_t(c)];
    if (!std::isnan(a)) times.push_back(a);
    if (!std::isnan(a) && !std::isnan(ideal_[size_t(c)])) {
      ideal += ideal_[size_t(c)];
      ++ideal_n;
    }
    if (std::isnan(ideal_[size_t(c)])) continue;
    const SceneGroup& g = sim.scene().groups[size_t(sim.setup().group_of[size_t(c)])];
    const glm::vec2 goal = g.goals_relative ? start_pos_[size_t(c)] + g.goals.back() : g.goals.back();
    r.near_goal += glm::length(sim.positions()[size_t(c)] - goal) <= 0.3f;
  }
  std::sort(times.begin(), times.end());
  const size_t need = size_t(std::ceil(0.95 * double(r.with_goal)));
  if (r.with_goal > 0 && times.size() >= need) r.arrival_95 = times[need - 1];
  r.mean_ideal = ideal_n ? ideal / ideal_n : 0.0;
  r.pairs_within_contact = int64_t(pairs_[0].size());
  r.pairs_within_target = int64_t(pairs_[1].size());
  r.pairs_within_radius = int64_t(pairs_[2].size());
  r.lane_fraction = r.lane_samples ? lane_sum_ / double(r.lane_samples) : -1.0;
  r.final_order = r.order.empty() ? 0.0 : r.order.back().second;
  r.anchored_slip.mean = r.anchored_slip.samples ? sum_anchor_ / double(r.anchored_slip.samples) : 0.0;
  r.contact_slip.mean = r.contact_slip.samples ? sum_contact_ / double(r.contact_slip.samples) : 0.0;
  r.anchored_slip.p99 = percentile(hist_anchor_, r.anchored_slip.samples, 0.99);
  r.contact_slip.p99 = percentile(hist_contact_, r.contact_slip.samples, 0.99);
  if (!std::isfinite(r.min_ankle_height)) r.min_ankle_height = 0.0;
  r.max_penetration = std::max(0.0, -r.min_ankle_height);
  r.mean_jerk = jerk_n_ ? jerk_sum_ / double(jerk_n_) : 0.0;
  r.contact_events = sim.locomotion().contact_events();
  r.mean_speed = sim.count() && r.seconds > 0 ? path_ / sim.count() / r.seconds : 0.0;
  if (r.coupling_active) r.coupling_end = sim.coupling().report(lambda2_iterations);
  return r;
}

namespace {
constexpr size_t kComponentsListed = 16;  // the largest components, by size, in the JSON

nlohmann::json coupling_json(const CouplingReport& c) {
  nlohmann::json j = {{"edges", c.edges},        {"lambda2", c.lambda2},         {"lambda2_residual", c.lambda2_residual},
                      {"lambda2_exact", c.lambda2_exact}, {"contraction_margin", c.margin}, {"substep_bound_s", c.substep_bound},
                      {"weight_scale", c.weight_scale}};
  nlohmann::json list = nlohmann::json::array();
  for (size_t k = 0; k < std::min(kComponentsListed, c.components.size()); ++k) {
    const ComponentReport& p = c.components[k];
    list.push_back({{"size", p.size}, {"first", p.first}, {"lambda2", p.lambda2}, {"lambda2_exact", p.lambda2_exact},
                    {"contraction_margin", p.margin}});
  }
  j["components"] = {{"count", c.components.size()}, {"positive_margin", c.components_positive},
                     {"uncoupled_characters", c.uncoupled}, {"min_contraction_margin", c.min_component_margin},
                     {"largest", list}};
  return j;
}
nlohmann::json ground_json(const StyleGroundReport& g) {
  nlohmann::json j = {{"style", g.style},
          {"stance_sole_p5_m", g.stance_sole_p5},
          {"stance_sole_min_m", g.stance_sole_min},
          {"lowest_sole_m", g.lowest_sole},
          {"stance_samples", g.stance_samples},
          {"swing_clearance_p50_m", g.swing_clearance_p50},
          {"swing_clearance_min_m", g.swing_clearance_min},
          {"swings_clearing", g.swings_clearing},
          {"swings", g.swings},
          {"toe_slide_per_stance_mean_m", g.slide_mean},
          {"toe_slide_per_stance_p95_m", g.slide_p95},
          {"stances", g.stances},
          {"pelvis_ripple", g.pelvis_ripple},
          {"pelvis_windows", g.windows},
          {"pelvis_ripple_all", g.pelvis_ripple_all},
          {"pelvis_windows_all", g.windows_all},
          {"heel_strike_deg", g.heel_strike_deg},
          {"flat_foot_pitch_deg", g.flat_pitch_deg},
          {"strikes", g.strikes},
          {"sole_asymmetry_m", g.sole_asymmetry},
          {"toe_asymmetry_m", g.toe_asymmetry},
          {"jerk", {{"samples", g.jerk_samples}, {"p95", g.jerk_p95}, {"p99", g.jerk_p99}, {"max", g.jerk_max},
                    {"p99_straight", g.jerk_p99_straight}, {"p99_turning", g.jerk_p99_turning},
                    {"turning_samples", g.jerk_turning_samples}}}};
  if (!g.body.empty()) j["body"] = g.body;
  return j;
}
nlohmann::json slip_json(const SlipStats& s) {
  return {{"max_m", s.max}, {"mean_m", s.mean}, {"p99_m", s.p99}, {"samples", s.samples}};
}
}  // namespace

std::string metrics_json(const MetricsReport& r, bool with_series) {
  nlohmann::json j;
  j["scene"] = r.scene;
  j["characters"] = r.characters;
  j["seconds"] = r.seconds;
  j["steps"] = r.steps;
  j["dt"] = r.dt;
  j["collisions"] = {{"events", r.collision_events}, {"pair_steps", r.collision_pair_steps}};
  nlohmann::json between = nlohmann::json::array();
  const size_t groups = r.group_order.size();
  for (size_t a = 0; a < groups; ++a)
    for (size_t b = a; b < groups && r.events_between.size() == groups * groups; ++b)
      if (r.events_between[a * groups + b] > 0)
        between.push_back({{"groups", {r.group_order[a].name, r.group_order[b].name}},
                           {"events", r.events_between[a * groups + b]}});
  j["collisions"]["between_groups"] = between;
  j["collisions"]["distinct_pairs"] = {{"closer_than_contact", r.pairs_within_contact},
                                       {"closer_than_contact_minus_1cm", r.pairs_within_target},
                                       {"closer_than_half_contact", r.pairs_within_radius}};
  j["min_separation_m"] = r.min_separation_found ? nlohmann::json(r.min_separation) : nlohmann::json(nullptr);
  j["min_gap_m"] = r.min_separation_found ? nlohmann::json(r.min_gap) : nlohmann::json(nullptr);
  j["lanes"] = {{"same_way_fraction", r.lane_fraction < 0 ? nlohmann::json(nullptr) : nlohmann::json(r.lane_fraction)},
                {"samples", r.lane_samples}};
  j["separation_search_radius_m"] = r.search_radius;
  j["goals"] = {{"with_goal", r.with_goal},   {"arrivals", r.arrivals},
                {"mean_time_s", r.mean_arrival}, {"max_time_s", r.max_arrival},
                {"time_to_95_percent_s", r.arrival_95 < 0 ? nlohmann::json(nullptr) : nlohmann::json(r.arrival_95)},
                {"mean_ideal_time_s", r.mean_ideal}, {"within_0_3_m_at_end", r.near_goal},
                {"looping", r.looping},       {"waypoints_reached", r.waypoints_reached},
                {"reached_a_waypoint", r.reached_any}, {"laps", r.laps}};
  if (with_series) {
    nlohmann::json times = nlohmann::json::array();
    for (double a : r.arrival_times) times.push_back(std::isnan(a) ? nlohmann::json(nullptr) : nlohmann::json(a));
    j["goals"]["arrival_times_s"] = times;
  }
  j["order_parameter"] = {{"final", r.final_order},
                          {"time_to_0_99_s", r.time_to_order_099 < 0 ? nlohmann::json(nullptr) : nlohmann::json(r.time_to_order_099)}};
  if (with_series) {
    nlohmann::json series = nlohmann::json::array();
    for (const auto& [t, v] : r.order) series.push_back({t, v});
    j["order_parameter"]["series"] = series;
  }
  nlohmann::json group_order = nlohmann::json::array();
  for (const GroupOrder& g : r.group_order)
    group_order.push_back({{"group", g.name}, {"characters", g.count}, {"coupled", g.coupled}, {"final", g.final_order},
                      {"time_to_0_99_s", g.time_to_order_099 < 0 ? nlohmann::json(nullptr) : nlohmann::json(g.time_to_order_099)}});
  j["order_parameter"]["groups"] = group_order;
  j["foot_slip"] = {{"anchored", slip_json(r.anchored_slip)}, {"contact", slip_json(r.contact_slip)}};
  j["ground_penetration_m"] = r.max_penetration;
  j["min_ankle_height_m"] = r.min_ankle_height;
  j["contact_events"] = r.contact_events;
  j["mean_speed_mps"] = r.mean_speed;
  j["max_joint_jerk"] = r.jerk_measured ? nlohmann::json(r.max_jerk) : nlohmann::json(nullptr);
  j["mean_joint_jerk"] = r.jerk_measured ? nlohmann::json(r.mean_jerk) : nlohmann::json(nullptr);
  nlohmann::json feet = nlohmann::json::array();
  for (const StyleGroundReport& g : r.ground) feet.push_back(ground_json(g));
  j["skinned_feet"] = feet;
  if (r.coupling_active) j["coupling"] = {{"start", coupling_json(r.coupling_start)}, {"end", coupling_json(r.coupling_end)}};
  return j.dump(2) + "\n";
}

namespace {

// metrics_summary's lines per group: collision events between groups, lanes, order parameter.
void append_group_lines(const MetricsReport& r, std::string& s) {
  char buf[4096];
  const size_t groups = r.group_order.size();
  if (groups > 1 && r.collision_events > 0 && r.events_between.size() == groups * groups) {
    s += "collision events by groups:";
    bool first = true;
    for (size_t a = 0; a < groups; ++a)
      for (size_t b = a; b < groups; ++b)
        if (const int64_t e = r.events_between[a * groups + b]; e > 0) {
          s += (first ? " " : "; ") + r.group_order[a].name + (a == b ? "" : " x " + r.group_order[b].name) + " " +
               std::to_string(e);
          first = false;
        }
    s += "\n";
  }
  if (r.lane_fraction >= 0) {
    std::snprintf(buf, sizeof(buf), "lanes: %.3f of the neighbours within 2 m walk the same way (%lld samples)\n",
                  r.lane_fraction, (long long)r.lane_samples);
    s += buf;
  }
  if (r.group_order.size() > 1) {
    s += "order parameter per group:";
    for (size_t g = 0; g < r.group_order.size(); ++g) {
      const GroupOrder& o = r.group_order[g];
      std::snprintf(buf, sizeof(buf), "%s %s %.3f%s%s", g ? ";" : "", o.name.c_str(), o.final_order,
                    o.coupled ? " (coupled" : "", !o.coupled ? "" : o.time_to_order_099 < 0 ? ", never 0.99)" : "");
      s += buf;
      if (o.coupled && o.time_to_order_099 >= 0) {
        std::snprintf(buf, sizeof(buf), ", 0.99 at %.1f s)", o.time_to_order_099);
        s += buf;
      }
    }
    s += "\n";
  }
}

// metrics_summary's lines per style of the skinned feet.
void append_ground_lines(const MetricsReport& r, std::string& s) {
  char buf[4096];
  if (!r.ground.empty())
    s += "skinned feet per style (cm; slide per stance; ripple (max-min)/mean per 1 s; jerk rad/s^3):\n";
  for (const StyleGroundReport& g : r.ground) {
    std::snprintf(buf, sizeof(buf),
                  "  %s: stance sole p5 %.1f min %.1f; swing clearance p50 %.1f min %.1f (%lld of %lld clear); "
                  "L-R sole %.2f toe %.2f; toe slide %.1f; pelvis ripple %.2f (over %lld s steady; %.2f over all %lld s); "
                  "heel strike %+.1f deg; "
                  "jerk p95 %.0f p99 %.0f max %.0f, p99 turning/straight %.0f/%.0f\n",
                  (g.body.empty() ? g.style : g.style + " (" + g.body + ")").c_str(), g.stance_sole_p5 * 100, g.stance_sole_min * 100, g.swing_clearance_p50 * 100,
                  g.swing_clearance_min * 100, (long long)std::llround(g.swings_clearing * double(g.swings)),
                  (long long)g.swings, g.sole_asymmetry * 100, g.toe_asymmetry * 100,
                  g.slide_mean * 100, g.pelvis_ripple, (long long)g.windows, g.pelvis_ripple_all,
                  (long long)g.windows_all, g.heel_strike_deg, g.jerk_p95, g.jerk_p99, g.jerk_max,
                  g.jerk_p99_turning, g.jerk_p99_straight);
    s += buf;
  }
}

// metrics_summary's coupling lines, when the scene couples its characters.
void append_coupling_lines(const MetricsReport& r, std::string& s) {
  char buf[4096];
  if (r.coupling_active) {
    std::snprintf(buf, sizeof(buf),
                  "coupling: %d edges, lambda2 %.4g (%s), contraction margin %.3g (start %.3g), weight scale %.3g\n",
                  r.coupling_end.edges, r.coupling_end.lambda2, r.coupling_end.lambda2_exact ? "exact" : "Lanczos estimate",
                  r.coupling_end.margin, r.coupling_start.margin, r.coupling_end.weight_scale);
    s += buf;
    const CouplingReport& c = r.coupling_end;
    if (!c.components.empty()) {
      std::snprintf(buf, sizeof(buf),
                    "coupling per component: %zu components (largest %d characters, margin %.3g), %d with margin > 0, "
                    "min margin %.3g; %d characters uncoupled\n",
                    c.components.size(), c.components[0].size, c.components[0].margin, c.components_positive,
                    c.min_component_margin, c.uncoupled);
      s += buf;
    }
  }
}

}  // namespace

std::string metrics_summary(const MetricsReport& r) {
  char buf[4096];
  std::snprintf(buf, sizeof(buf),
                "scene %s: %d characters, %.1f s (%lld steps)\n"
                "collisions: %lld events, %lld pair-steps; min separation %s%.3f m (gap %+.3f m); distinct pairs "
                "closer than r_i + r_j %lld, than r_i + r_j - 1 cm %lld, than (r_i + r_j) / 2 %lld\n"
                "goals: %d/%d arrived, mean %.1f s (ideal %.1f s), 95 %% by %s, max %.1f s; %d within 0.3 m at the end; "
                "%lld waypoints reached by %d, %lld laps (%d looping)\n"
                "order parameter: final %.3f, r >= 0.99 at %s\n"
                "foot slip (anchored): max %.2f mm, mean %.3f mm, p99 %.2f mm per step; contact feet max %.2f mm\n"
                "ground penetration %.1f mm; mean speed %.2f m/s; max joint jerk %s\n",
                r.scene.c_str(), r.characters, r.seconds, (long long)r.steps, (long long)r.collision_events,
                (long long)r.collision_pair_steps, r.min_separation_found ? "" : ">= ", r.min_separation, r.min_gap,
                (long long)r.pairs_within_contact, (long long)r.pairs_within_target, (long long)r.pairs_within_radius,
                r.arrivals, r.with_goal, r.mean_arrival, r.mean_ideal,
                r.arrival_95 < 0 ? "never" : (std::to_string(int(std::lround(r.arrival_95))) + " s").c_str(), r.max_arrival,
                r.near_goal, (long long)r.waypoints_reached, r.reached_any,
                (long long)r.laps, r.looping, r.final_order,
                r.time_to_order_099 < 0 ? "never" : (readable_number(r.time_to_order_099) + " s").c_str(),
                r.anchored_slip.max * 1e3, r.anchored_slip.mean * 1e3, r.anchored_slip.p99 * 1e3, r.contact_slip.max * 1e3,
                r.max_penetration * 1e3, r.mean_speed,
                r.jerk_measured ? (readable_number(r.max_jerk) + " rad/s^3").c_str()
                                : "not measured (needs the CPU animation's DOFs)");
  std::string s = buf;
  append_group_lines(r, s);
  append_ground_lines(r, s);
  append_coupling_lines(r, s);
  return s;
}

}  // namespace crowdsynth
