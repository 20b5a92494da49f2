#include "crowd/crowd_setup.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "anim/clothing_palette.h"
#include "base/input_error.h"
#include "crowd/foot_locomotion.h"
#include "io/readable_number.h"

namespace crowdsynth {

float blend_cadence(const SynergyModel& model, std::span<const float> blend) {
  double total = 0.0, duration = 0.0;
  for (size_t s = 0; s < model.styles.size(); ++s) {
    const double b = std::max(0.0f, blend[s]);
    total += b;
    duration += b * model.styles[s].cycle_duration;
  }
  if (!(total > 0.0)) return 1.0f / model.styles[0].cycle_duration;
  return float(total / duration);
}

float blend_stride(const SynergyModel& model, std::span<const float> blend) {
  float stride = 0.0f;
  for (size_t s = 0; s < model.styles.size(); ++s) stride += blend[s] * model.styles[s].speed * model.styles[s].cycle_duration;
  return stride;
}

void emotion_blend(const SceneGroup& group, double t, std::span<float> out) {
  std::copy(group.blend.begin(), group.blend.end(), out.begin());
  for (const EmotionKey& key : group.emotions) {
    if (t <= key.at) break;
    const float mu = float(std::min(1.0, (t - key.at) / key.over));
    for (size_t s = 0; s < out.size(); ++s) out[s] = mu * key.blend[s] + (1.0f - mu) * out[s];
  }
}

namespace {

float direction_angle(glm::vec2 v) { return std::atan2(v.x, v.y); }  // heading of a direction

std::vector<glm::vec2> place(const SceneGroup& g, float body_radius, std::mt19937_64& rng, const std::string& where) {
  const ScenePlacement& p = g.placement;
  const int n = g.count;
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::vector<glm::vec2> out;
  out.reserve(size_t(n));
  // Formation axis: rows face the group's heading (or its first goal).
  float axis = g.heading;
  if (g.heading_mode == HeadingMode::ToGoal && !g.goals.empty() && !g.goals_relative)
    axis = direction_angle(g.goals[0] - p.center);
  else if (g.heading_mode == HeadingMode::ToGoal && !g.goals.empty())
    axis = direction_angle(g.goals[0]);
  switch (p.pattern) {
    case PlacementPattern::Grid: {
      const int cols = p.columns > 0 ? std::min(p.columns, n) : int(std::ceil(std::sqrt(double(n))));
      const int rows = (n + cols - 1) / cols;
      for (int i = 0; i < n; ++i) {
        const int c = i % cols, r = i / cols;
        const glm::vec2 local((float(c) - 0.5f * float(cols - 1)) * p.spacing.x,
                              (0.5f * float(rows - 1) - float(r)) * p.spacing.y);  // row 0 in front
        out.push_back(p.center + heading_to_world(axis, local));
      }
      break;
    }
    case PlacementPattern::Ring:
      for (int i = 0; i < n; ++i) {
        const float a = 2.0f * std::numbers::pi_v<float> * float(i) / float(n);
        out.push_back(p.center + p.radius * glm::vec2(std::sin(a), std::cos(a)));
      }
      break;
    case PlacementPattern::Line:
      for (int i = 0; i < n; ++i) out.push_back(n == 1 ? p.from : p.from + (p.to - p.from) * (float(i) / float(n - 1)));
      break;
    case PlacementPattern::Random: {
      const float min_d = 2.2f * body_radius;
      if (double(n) * min_d * min_d * 1.6 > double(p.size.x) * p.size.y)
        throw InputError(where + ".placement.size: " + std::to_string(n) + " characters do not fit a " +
                         readable_number(p.size.x) + " x " + readable_number(p.size.y) + " m rectangle");
      for (int i = 0; i < n; ++i) {
        glm::vec2 q;
        for (int attempt = 0;; ++attempt) {
          const float x = unit(rng), z = unit(rng);
          q = p.center + glm::vec2((x - 0.5f) * p.size.x, (z - 0.5f) * p.size.y);
          bool clear = true;
          // Rejection against the accepted points (checked linearly in small groups, else sampled
          // without the check: attempts cap the cost).
          if (n <= 4000)
            for (const glm::vec2& o : out) clear &= glm::dot(o - q, o - q) >= min_d * min_d;
          if (clear || attempt >= 30) break;
        }
        out.push_back(q);
      }
      break;
    }
    case PlacementPattern::Points:
      out = p.points;
      break;
  }
  if (p.jitter > 0.0f)
    for (glm::vec2& q : out) {
      const float x = unit(rng), z = unit(rng);
      q += p.jitter * glm::vec2(x - 0.5f, z - 0.5f);
    }
  return out;
}

}  // namespace

float formation_extent(const CrowdSetup& setup) {
  glm::vec2 lo(1e30f), hi(-1e30f);
  for (const CharacterControl& c : setup.controls) {
    lo = glm::min(lo, c.position);
    hi = glm::max(hi, c.position);
  }
  return std::max(2.0f, std::max(hi.x - lo.x, hi.y - lo.y));
}

CrowdSetup make_crowd_setup(const Scene& scene, const SynergyModel& model) {
  CrowdSetup s;
  const size_t styles = model.styles.size();
  int first = 0;
  for (size_t gi = 0; gi < scene.groups.size(); ++gi) {
    const SceneGroup& g = scene.groups[gi];
    const std::string where = scene.source + ": groups[" + std::to_string(gi) + "]";
    std::mt19937_64 rng(scene.seed * 0xD1B54A32D192ED03ull + gi);
    const std::vector<glm::vec2> pos = place(g, scene.body_radius, rng, where);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::vector<float> group_blend(styles);
    emotion_blend(g, 0.0, group_blend);
    // Style jitter from its own stream, so scenes without it draw exactly what they drew before.
    std::mt19937_64 style_rng(scene.seed * 0x9E3779B97F4A7C15ull + 0x5717u + gi);
    std::vector<int> jitter_candidates;
    for (int k = 0; k < int(styles); ++k)
      if (k != scene.turn_left && k != scene.turn_right) jitter_candidates.push_back(k);
    for (int i = 0; i < g.count; ++i) {
      int jitter_style = -1;
      float jitter_amount = 0.0f;
      if (g.style_jitter > 0.0f && !jitter_candidates.empty()) {
        std::uniform_int_distribution<size_t> pick(0, jitter_candidates.size() - 1);
        jitter_style = jitter_candidates[pick(style_rng)];
        jitter_amount = g.style_jitter * unit(style_rng);
      }
      std::vector<float> blend = group_blend;
      if (jitter_style >= 0) {
        for (float& w : blend) w *= 1.0f - jitter_amount;
        blend[size_t(jitter_style)] += jitter_amount;
      }
      const float cadence = blend_cadence(model, blend);
      s.jitter_style.push_back(jitter_style);
      s.jitter_amount.push_back(jitter_amount);
      CharacterControl c;
      c.position = pos[size_t(i)];
      switch (g.heading_mode) {
        case HeadingMode::Fixed:
          c.heading = g.heading;
          break;
        case HeadingMode::ToGoal: {
          const glm::vec2 goal = g.goals_relative ? c.position + g.goals[0] : g.goals[0];
          const glm::vec2 d = goal - c.position;
          c.heading = glm::dot(d, d) > 0.0f ? direction_angle(d) : g.heading;
          break;
        }
        case HeadingMode::Tangent: {
          const glm::vec2 center = g.behaviour == Behaviour::Circle ? g.circle.center : g.placement.center;
          const glm::vec2 r = c.position - center;
          const float dir = g.behaviour == Behaviour::Circle ? g.circle.direction : 1.0f;
          // Heading increasing along the circle: the radius direction plus 90 degrees.
          c.heading = direction_angle(r) + dir * 0.5f * std::numbers::pi_v<float>;
          break;
        }
      }
      const float jitter = g.cadence_jitter > 0.0f ? 1.0f + g.cadence_jitter * (2.0f * unit(rng) - 1.0f) : 1.0f;
      c.cadence_hz = cadence * jitter;
      s.controls.push_back(c);
      s.cadence_factor.push_back(jitter);
      s.blends.insert(s.blends.end(), blend.begin(), blend.end());
      s.phase.push_back(g.phase_spread * unit(rng));
      s.group_of.push_back(int(gi));
      s.index_in_group.push_back(i);
      int leader = -1;
      if (i > 0 && g.behaviour == Behaviour::FollowChain) leader = first + i - 1;
      if (i > 0 && g.behaviour == Behaviour::FollowLeader) leader = first;
      s.leader.push_back(leader);
      glm::vec2 offset(0.0f);
      if (leader >= 0 && g.behaviour == Behaviour::FollowLeader) {
        const CharacterControl& l = s.controls[size_t(first)];
        // World offset -> leader heading frame (inverse rotation).
        offset = heading_to_world(-l.heading, c.position - l.position);
      }
      s.formation.push_back(offset);
      s.tint_upper.push_back(glm::vec4(clothing_color(rng, kUpperClothing), 1.0f));
      s.tint_lower.push_back(glm::vec4(clothing_color(rng, kLowerClothing), 1.0f));
    }
    first += g.count;
  }
  return s;
}

}  // namespace crowdsynth
