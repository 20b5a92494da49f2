#pragma once
// Body landmarks of a humanoid skeleton in its rest pose, found by joint names with a geometric
// fallback: the limb chains (hip-knee-ankle-toe, shoulder-elbow-wrist-hand), the spine, the head,
// the body axes and an estimated stature. This is the analysis step of make_humanoid_mesh (see
// humanoid_mesh.h); it is separate so it can be tested and reused (e.g. to place props).
#include <array>
#include <vector>

#include <glm/glm.hpp>

#include "anim/skeleton.h"

namespace crowdsynth {

// Up to four (joint, weight) pairs; unused slots have weight 0 and joint 0.
struct JointWeights {
  glm::u16vec4 joints{0};
  glm::vec4 weights{0.0f};
};

// Linear-blend weights as a function of one coordinate along a chain of bones (arc length for
// limbs, height for the spine). knots[k] is where bone owners[k] hands over to owners[k + 1];
// owners has knots.size() + 1 entries (before the first knot ... after the last). Around each
// knot the two owners blend with a smoothstep over [knot - blend, knot + blend]; blend widths
// never overlap, so a point has at most two influences.
struct WeightChain {
  std::vector<float> knots;
  std::vector<float> blend;
  std::vector<int> owners;

  JointWeights at(float x) const;
};

// One limb as a polyline of distinct rest positions from the spine joint it hangs from to its tip
// (the tip may be extrapolated past the last joint when the skeleton's end site is short).
struct HumanoidLimb {
  std::vector<glm::vec3> points;  // points[0] is on the spine; the last is the tip
  std::vector<float> arc;         // arc length of each point from points[0], metres
  std::vector<int> owners;        // owners[k]: joint that moves segment points[k] -> points[k+1]
  int upper = 0;                  // index in points of the hip / shoulder joint
  int middle = 0;                 // knee / elbow
  int lower = 0;                  // ankle / wrist
  int toe = -1;                   // ball of the foot (legs only; -1 when the skeleton has none)
  WeightChain weights;            // coordinate: arc length
};

struct HumanoidRig {
  float stature = 0.0f;           // estimated standing height, metres (crown to sole)
  glm::vec3 up{0, 1, 0};          // torso axis, hip centre -> shoulder centre
  glm::vec3 lateral{1, 0, 0};     // from legs[1]'s hip towards legs[0]'s hip, perpendicular to up
  glm::vec3 forward{0, 0, 1};     // facing, from the feet (ankle -> toe), perpendicular to both
  glm::vec3 hip_centre{0.0f};     // midpoint of the two hip joints
  float shoulder_height = 0.0f;   // shoulder centre above hip_centre along up, metres
  float shoulder_half_width = 0;  // half the distance between the shoulder joints
  float hip_half_width = 0.0f;    // half the distance between the hip joints
  std::array<HumanoidLimb, 2> legs;
  std::vector<HumanoidLimb> arms;  // 0 or 2
  // Spine as (height above hip_centre along up, lateral/forward offset from the up axis) knots,
  // from the hip centre to the crown, for the torso and neck centreline.
  std::vector<float> spine_height;
  std::vector<glm::vec3> spine_offset;
  WeightChain torso_weights;  // coordinate: height; ends at the joint the arms hang from
  WeightChain neck_weights;   // coordinate: height; the whole spine up to the head joint
  int head_joint = 0;
  glm::vec3 crown{0.0f};     // top of the head
  float head_height = 0.0f;  // chin to crown, metres

  // Centreline point of the torso/neck at `height` above hip_centre.
  glm::vec3 spine_point(float height) const;
};

// Analyses `skeleton` (which must validate). Finger, thumb, eye and jaw joints are ignored.
// Throws InputError when no two legs or no spine with a head can be found.
HumanoidRig analyse_humanoid(const Skeleton& skeleton);

}  // namespace crowdsynth
