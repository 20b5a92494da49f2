#pragma once
// The path a following group's head leaves behind (a follow_chain's first member, a
// follow_leader's leader): every member walks it, a chain's members keeping their distance to
// their predecessor along it, a squad's its formation slot beside and behind the leader on it.
// One path for all keeps errors from adding up: heading at its predecessor (pursuit), each chain
// member overshot its predecessor's corner about a metre more than that one had (the heading
// dynamics turn a walker through a right angle over about a metre), and a squad place fixed in
// the leader's frame swung round the leader at each corner; on the path a chain walks single
// file and a squad wheels round a corner as a column does (docs/feet.md has the measurements).
// Points every kTrailSpacing metres in a ring per group (its capacity: twice the group's length
// at its follow distance, at least kMinTrailLength), and beyond the head a straight line along
// its heading; each member remembers its nearest point and searches kSearchWindow points around
// it (more where it has lost the trail: follow_trail.cpp), so a step costs O(members).
// Allocated once (reset); update and aim allocate nothing.
#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec2.hpp>

namespace crowdsynth {

class FollowTrails {
 public:
  // Spacing of the trail's points (a fifth of a stride: a corner's arc is kept to centimetres).
  static constexpr float kTrailSpacing = 0.25f;
  // The shortest trail, metres (eight default follow distances).
  static constexpr float kMinTrailLength = 12.0f;
  // Points searched either side of a member's last nearest one (a member moves less than one
  // point per step below 15 m/s at 60 Hz).
  static constexpr int kSearchWindow = 16;

  // head: per character, the head of the group it walks in (itself for a head), -1 for none;
  // distance: per character, its group's follow distance (metres, > 0; read for heads); lateral:
  // per member, its sideways place beside the trail (metres, along the heading frame's x: the
  // formation's; 0 in a chain). Each trail starts as the straight line behind its head's start
  // (position, back along the unit heading_dir), the way it would have come.
  void reset(std::span<const int> head, std::span<const float> distance, std::span<const float> lateral,
             std::span<const glm::vec2> position, std::span<const glm::vec2> heading_dir);
  // Every step, with the walkers' positions and headings (radians, 0 = +z, as
  // CharacterControl::heading): each head's trail takes a point once the head is kTrailSpacing
  // from its newest one, and every member finds its nearest point on the trail (or on its line on
  // beyond the head). Nothing to do in a scene without following groups.
  void update(std::span<const glm::vec2> position, std::span<const float> heading);

  // Metres along the trail from its first point to member (or head) c's nearest point.
  double along(int c) const { return along_[size_t(c)]; }
  // Metres along the trail from member `from`'s nearest point to member `to`'s (to's nearest point,
  // or the head itself), with their sideways offsets' difference (hypot); 0 where `to` is behind.
  float distance(int from, int to) const;
  // The point `lookahead` metres on along the trail from member c's nearest point, moved by its
  // lateral place sideways (beyond the head along the head's heading).
  glm::vec2 aim(int c, float lookahead) const;

 private:
  struct Trail {
    std::vector<glm::vec2> point;  // ring: sequence number s at point[s % size]
    std::vector<double> arc;       // the same ring: metres along the trail from its first point
    int64_t newest = 0;            // sequence number of the newest point
    int64_t oldest() const { return newest - int64_t(point.size()) + 1; }
    glm::vec2 at(int64_t s) const { return point[size_t(s % int64_t(point.size()))]; }
    double arc_at(int64_t s) const { return arc[size_t(s % int64_t(arc.size()))]; }
  };
  void project(size_t c, glm::vec2 p, int64_t from, int64_t to);
  // The point `arc` metres along trail `trail` (searched from sequence number `from`): beyond its
  // head along the head's heading, at its oldest point before it.
  glm::vec2 point_at(size_t trail, int64_t from, double arc) const;

  std::vector<int> head_, trail_;   // per character: its chain's head and trail, -1 none
  std::vector<glm::vec2> head_position_, head_dir_;  // per trail: its head now, and its unit heading
  std::vector<float> lateral_;            // per character: its sideways place (reset)
  std::vector<Trail> trails_;
  // Per member: its nearest segment (sequence number of the segment's older point; newest: from
  // the newest point to the head; newest + 1: the line on beyond the head), position along the
  // trail (metres) and signed sideways offset (metres, along the heading frame's x).
  std::vector<int64_t> near_;
  std::vector<double> along_;
  std::vector<float> side_;
};

}  // namespace crowdsynth
