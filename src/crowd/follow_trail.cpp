#include "crowd/follow_trail.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

#include "crowd/foot_locomotion.h"

namespace crowdsynth {
namespace {

// A member farther than this from its place beside the nearest point in the search window
// (pushed off the trail), or whose nearest point is at the window's edge, searches
// kLostWindow points either side (so that a group of N members costs O(N) per step, not
// O(N x its trail's length): a scene's chain rescaled to 10,000 members has a trail of
// 120,000 points).
constexpr float kLostOffset = 2.0f;
constexpr int64_t kLostWindow = 512;
// The line on beyond the head, metres: formation slots ahead of the leader lie on it.
constexpr float kAheadLength = 50.0f;
// A place beside the path turns with the path's direction over a chord of this many times its
// offset (FollowTrails::aim). The offset curve of a corner turned on a radius r folds back for
// places farther inside than r, and a member there loops; over a chord of 2 offsets a place inside
// a right-angle corner moves on at a fifth of the path's pace, and folds only where the path
// turns more than 115 deg within the chord (docs/tuning.md).
constexpr float kPlaceSpan = 2.0f;

// The heading frame's x axis (crowd/foot_locomotion.h: heading_to_world) for the unit direction u.
glm::vec2 x_axis(glm::vec2 u) { return glm::vec2(u.y, -u.x); }

}  // namespace

void FollowTrails::reset(std::span<const int> head, std::span<const float> distance, std::span<const float> lateral,
                         std::span<const glm::vec2> position, std::span<const glm::vec2> heading_dir) {
  const size_t n = head.size();
  head_.assign(head.begin(), head.end());
  lateral_.assign(lateral.begin(), lateral.end());
  trail_.assign(n, -1);
  near_.assign(n, std::numeric_limits<int64_t>::min());
  along_.assign(n, 0.0);
  side_.assign(n, 0.0f);
  trails_.clear();
  head_position_.clear();
  head_dir_.clear();
  std::vector<int> members(n, 0);
  for (size_t c = 0; c < n; ++c)
    if (head[c] >= 0) ++members[size_t(head[c])];
  for (size_t c = 0; c < n; ++c) {
    if (head[c] != int(c)) continue;
    trail_[c] = int(trails_.size());
    const float length = std::max(kMinTrailLength, 2.0f * float(members[c]) * distance[c]);
    const size_t points = size_t(std::ceil(length / kTrailSpacing)) + 1;
    Trail& t = trails_.emplace_back();
    t.point.resize(points);
    t.arc.resize(points);
    // Sequence numbers 0..points-1, the newest kTrailSpacing behind the start.
    for (size_t k = 0; k < points; ++k) {
      t.point[k] = position[c] - heading_dir[c] * (kTrailSpacing * float(points - k));
      t.arc[k] = double(kTrailSpacing) * double(k);
    }
    t.newest = int64_t(points) - 1;
    head_position_.push_back(position[c]);
    head_dir_.push_back(heading_dir[c]);
  }
  // Each member's nearest point on its start line (the trail as reset): the point at or just
  // behind its distance back along the head's heading.
  for (size_t c = 0; c < n; ++c) {
    if (head[c] < 0) continue;
    trail_[c] = trail_[size_t(head[c])];
    if (head[c] == int(c)) continue;
    const Trail& t = trails_[size_t(trail_[c])];
    const float back = glm::dot(position[size_t(head[c])] - position[c], heading_dir[size_t(head[c])]);
    const int64_t k = int64_t(std::floor(back / kTrailSpacing));
    near_[c] = std::clamp(t.newest - k, t.oldest(), t.newest + 1);
  }
}

void FollowTrails::project(size_t c, glm::vec2 p, int64_t from, int64_t to) {
  const size_t k = size_t(trail_[c]);
  const Trail& t = trails_[k];
  const glm::vec2 head = head_position_[k];
  const double at_head = along_[size_t(head_[c])];
  float best = std::numeric_limits<float>::infinity();
  for (int64_t s = to; s >= from; --s) {  // newest first: ties go to the newer part
    const glm::vec2 a = s > t.newest ? head : t.at(s);
    const glm::vec2 b = s > t.newest ? head + head_dir_[k] * kAheadLength : s == t.newest ? head : t.at(s + 1);
    const glm::vec2 ab = b - a;
    const float len2 = glm::dot(ab, ab);
    const float u = len2 > 1e-12f ? std::clamp(glm::dot(p - a, ab) / len2, 0.0f, 1.0f) : 0.0f;
    const glm::vec2 off = p - (a + u * ab);
    const float d2 = glm::dot(off, off);
    if (d2 >= best) continue;
    best = d2;
    near_[c] = s;
    const float len = std::sqrt(len2);
    along_[c] = (s > t.newest ? at_head : t.arc_at(s)) + double(u * len);
    const glm::vec2 dir = len > 1e-6f ? ab / len : head_dir_[k];
    side_[c] = glm::dot(off, x_axis(dir)) < 0.0f ? -std::sqrt(d2) : std::sqrt(d2);
  }
}

void FollowTrails::update(std::span<const glm::vec2> position, std::span<const float> heading) {
  if (trails_.empty()) return;
  for (size_t c = 0; c < head_.size(); ++c) {
    if (head_[c] != int(c)) continue;
    const size_t k = size_t(trail_[c]);
    Trail& t = trails_[k];
    head_position_[k] = position[c];
    head_dir_[k] = heading_forward(heading[c]);
    const glm::vec2 last = t.at(t.newest);
    const float moved = glm::length(position[c] - last);
    if (moved >= kTrailSpacing) {
      const double arc = t.arc_at(t.newest) + double(moved);
      ++t.newest;
      t.point[size_t(t.newest % int64_t(t.point.size()))] = position[c];
      t.arc[size_t(t.newest % int64_t(t.arc.size()))] = arc;
    }
    along_[c] = t.arc_at(t.newest) + double(glm::length(position[c] - t.at(t.newest)));
    side_[c] = 0.0f;
    near_[c] = t.newest;
  }
  for (size_t c = 0; c < head_.size(); ++c) {
    if (head_[c] < 0 || head_[c] == int(c)) continue;
    const Trail& t = trails_[size_t(trail_[c])];
    const int64_t last = t.newest + 1;  // the line beyond the head
    // (A member left behind by the trail's ring is at its oldest point.)
    const int64_t at = std::clamp(near_[c], t.oldest(), last);
    const int64_t from = std::max(t.oldest(), at - kSearchWindow), to = std::min(last, at + kSearchWindow);
    project(c, position[c], from, to);
    // Nearest at the window's edge (not the trail's): the member may be nearer farther on.
    const bool lost = std::fabs(side_[c] - lateral_[c]) > kLostOffset || (near_[c] == from && from > t.oldest()) ||
                      (near_[c] == to && to < last);
    if (lost) project(c, position[c], std::max(t.oldest(), at - kLostWindow), std::min(last, at + kLostWindow));
  }
}

float FollowTrails::distance(int from, int to) const {
  const double ahead = std::max(0.0, along_[size_t(to)] - along_[size_t(from)]);
  return std::hypot(float(ahead), side_[size_t(to)] - side_[size_t(from)]);
}

glm::vec2 FollowTrails::point_at(size_t trail, int64_t from, double arc) const {
  const Trail& t = trails_[trail];
  const glm::vec2 head = head_position_[trail];
  const double at_head = t.arc_at(t.newest) + double(glm::length(head - t.at(t.newest)));
  if (arc >= at_head) return head + head_dir_[trail] * float(arc - at_head);
  if (arc <= t.arc_at(t.oldest())) return t.at(t.oldest());
  int64_t s = std::clamp(from, t.oldest(), t.newest);
  while (s > t.oldest() && t.arc_at(s) > arc) --s;
  for (; s <= t.newest; ++s) {
    const double a = t.arc_at(s), b = s == t.newest ? at_head : t.arc_at(s + 1);
    if (b < arc || b <= a) continue;
    const glm::vec2 pa = t.at(s), pb = s == t.newest ? head : t.at(s + 1);
    return pa + (pb - pa) * float((arc - a) / (b - a));
  }
  return head;
}

glm::vec2 FollowTrails::aim(int c, float lookahead) const {
  const size_t i = size_t(c);
  const size_t k = size_t(trail_[i]);
  const double target = along_[i] + double(lookahead);
  const glm::vec2 on = point_at(k, near_[i], target);
  const float lateral = lateral_[i];
  if (lateral == 0.0f) return on;
  // Beside the path: along the path's direction over kPlaceSpan times the offset (a chord), so
  // that a place inside a tight corner turns it on a wider arc instead of folding back.
  const double half = 0.5 * double(kPlaceSpan * std::fabs(lateral));
  const glm::vec2 chord = point_at(k, near_[i], target + half) - point_at(k, near_[i], target - half);
  const float len = glm::length(chord);
  const glm::vec2 dir = len > 1e-4f ? chord / len : head_dir_[k];
  return on + x_axis(dir) * lateral;
}

}  // namespace crowdsynth
