#include "data/retarget_to_canonical.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>

#include "base/input_error.h"

namespace crowdsynth::learn {

const std::array<int, 4> kFootJoints = {kLFoot, kLToes, kRFoot, kRToes};

// Measured with the identity map on the 26 CMU-16 retargeted clips (the stance ankle height
// g_s of each clip, see retarget_clip): median 0.0645 m, range 0.059..0.070 m. The canonical rest
// pose puts the toes at ankle height, so on this floor the canonical toes rest about 4 cm above
// y = 0 (the SNU data's own floor level, kept as the canonical floor).
const double kCanonicalStanceAnkleHeight = 0.0645;

namespace {

// The stance ankle height of a clip is this percentile of min(left ankle y, right ankle y) over
// all frames. During walking one foot is always in stance and its ankle is the lower one for most
// of the stance phase; the 10th percentile sits on the flat-foot part of stance while ignoring the
// few frames in which the source's foot penetrates the floor. (On CMU-16 the 5th/10th/20th
// percentiles differ by < 6 mm.)
constexpr double kStanceAnklePercentile = 0.10;
// Stance frames of a foot, for its stance pitch: the frames in which its ankle is among the
// lowest quarter of its own ankle heights over the clip. A walking foot is in stance for about
// 60 % of the cycle; its lowest quarter is the flat-foot part of it (after the heel strike, before
// the heel rises), which the median then takes.
constexpr double kStanceFootShare = 0.25;
// Bones shorter than this (metres) cannot define a direction (zero offsets chain joints in cgspeed
// files); real bones used for alignment are >= 4 cm in every family here.
constexpr double kMinBoneLength = 1e-4;

glm::dvec3 up() {
  return {0.0, 1.0, 0.0};
}

// Rotation taking unit vector a onto unit vector b along the shortest arc.
glm::dquat shortest_arc(glm::dvec3 a, glm::dvec3 b) {
  a = glm::normalize(a);
  b = glm::normalize(b);
  const double d = glm::dot(a, b);
  if (d < -1.0 + 1e-12) {
    glm::dvec3 axis = glm::cross(a, glm::dvec3(1, 0, 0));
    if (glm::length(axis) < 1e-6) axis = glm::cross(a, glm::dvec3(0, 1, 0));
    return glm::angleAxis(std::numbers::pi, glm::normalize(axis));
  }
  const glm::dvec3 c = glm::cross(a, b);
  return glm::normalize(glm::dquat(1.0 + d, c.x, c.y, c.z));
}

// Orthonormal frame (as a rotation) with first axis along p and second axis in the p-s plane.
glm::dmat3 frame_of(glm::dvec3 p, glm::dvec3 s) {
  const glm::dvec3 e0 = glm::normalize(p);
  glm::dvec3 e1 = s - glm::dot(s, e0) * e0;
  e1 = glm::normalize(e1);
  return glm::dmat3(e0, e1, glm::cross(e0, e1));
}

std::vector<glm::dvec3> rest_positions(const Skeleton& s) {
  std::vector<glm::dvec3> p(s.joint_count());
  for (int i = 0; i < s.joint_count(); ++i)
    p[i] = (s.parents[i] < 0 ? glm::dvec3(0.0) : p[s.parents[i]]) + glm::dvec3(s.offsets[i]);
  return p;
}

bool is_descendant(const BvhClip& clip, int joint, int ancestor) {
  for (int j = joint; j >= 0; j = clip.joints[j].parent)
    if (j == ancestor) return true;
  return false;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

std::string map_label(const JointMap& map) {
  return "joint map '" + map.name + "' (" + map.source + ")";
}

// The canonical direction of joint j's bone in its own frame: to its single child, or to its End
// Site for the toes.
glm::dvec3 canonical_bone(int j) {
  const Skeleton& cs = canonical_skeleton();
  const int i = canonical_skeleton_index(j);
  return glm::normalize(glm::dvec3(cs.offsets[i + 1]));  // children and End Sites follow their joint
}

double pitch_of(const glm::dvec3& d) {
  return std::atan2(d.y, std::hypot(d.x, d.z));
}

// Per foot joint (kFootJoints order): the median pitch of its canonical bone (rest alignment
// only) over its side's stance frames (kStanceFootShare), less its canonical rest pitch.
// source_pose(f) fills sp / sw with frame f's source world pose.
std::array<double, 4> stance_pitches(int frame_count, const std::function<void(int)>& source_pose,
                                     const std::vector<glm::dvec3>& sp, const std::vector<glm::dquat>& sw,
                                     const RetargetRig& rig) {
  std::array<std::vector<double>, 2> ankle;
  std::array<std::vector<double>, 4> pitch;
  for (int f = 0; f < frame_count; ++f) {
    source_pose(f);
    for (int k = 0; k < 4; ++k) {
      const int j = kFootJoints[k];
      const glm::dvec3 d = rig.facing * sw[rig.source_index[j]] * rig.alignment[j] * canonical_bone(j);
      pitch[k].push_back(pitch_of(d));
    }
    ankle[0].push_back(sp[rig.source_index[kLFoot]].y);
    ankle[1].push_back(sp[rig.source_index[kRFoot]].y);
  }
  std::array<double, 4> out{};
  for (int side = 0; side < 2; ++side) {
    const double cut = percentile(ankle[side], kStanceFootShare);
    for (int k = 2 * side; k < 2 * side + 2; ++k) {
      std::vector<double> stance;
      for (int f = 0; f < frame_count; ++f)
        if (ankle[side][f] <= cut) stance.push_back(pitch[k][f]);
      // The canonical rest direction of every foot and toe bone is horizontal (+Z).
      out[k] = percentile(stance, 0.5) - pitch_of(canonical_bone(kFootJoints[k]));
    }
  }
  return out;
}

}  // namespace

void world_pose(const Skeleton& skeleton, std::span<const glm::dquat> local_rotations,
                const glm::dvec3& root_position, std::span<glm::dquat> world_rotations,
                std::span<glm::dvec3> world_positions) {
  const int n = skeleton.joint_count();
  for (int i = 0; i < n; ++i) {
    const int p = skeleton.parents[i];
    if (p < 0) {
      world_rotations[i] = local_rotations[i];
      world_positions[i] = root_position;
    } else {
      world_positions[i] =
          world_positions[p] + world_rotations[p] * glm::dvec3(skeleton.offsets[i]);
      world_rotations[i] = world_rotations[p] * local_rotations[i];
    }
  }
}

void canonical_world_pose(const CanonicalMotion& motion, int frame,
                          std::span<glm::dquat> world_rotations,
                          std::span<glm::dvec3> world_positions) {
  world_pose(canonical_skeleton(), motion.frame_rotations(frame), motion.root_position[frame],
             world_rotations, world_positions);
}

RetargetRig make_retarget_rig(const BvhClip& clip, const JointMap& map) {
  const std::string where = clip.source + ": " + map_label(map);
  if (clip.frame_count <= 0) throw InputError(clip.source + ": clip has no frames");
  RetargetRig rig;
  for (int j = 0; j < kCanonicalJointCount; ++j) {
    const std::string& name = map.source_joint[j];
    int found = -1;
    for (size_t i = 0; i < clip.joints.size(); ++i)
      if (clip.joints[i].name == name) found = static_cast<int>(i);
    const std::string canon(canonical_joint_names()[j]);
    if (found < 0)
      throw InputError(where + " maps canonical joint '" + canon + "' to source joint '" + name +
                       "', which the clip does not have (wrong map for this skeleton?)");
    if (clip.joints[found].end_site)
      throw InputError(where + ": source joint '" + name + "' (for '" + canon +
                       "') is an End Site");
    rig.source_index[j] = found;
  }
  const Skeleton& cs = canonical_skeleton();
  for (int j = 1; j < kCanonicalJointCount; ++j) {
    const int parent = canonical_joint_of_skeleton_index(cs.parents[canonical_skeleton_index(j)]);
    if (!is_descendant(clip, rig.source_index[j], rig.source_index[parent]) ||
        rig.source_index[j] == rig.source_index[parent])
      throw InputError(where + ": source joint '" + map.source_joint[j] + "' (for '" +
                       std::string(canonical_joint_names()[j]) + "') is not below '" +
                       map.source_joint[parent] + "' (for '" +
                       std::string(canonical_joint_names()[parent]) + "') in the clip's hierarchy");
  }

  const Skeleton ss = skeleton_from_bvh(clip);
  const std::vector<glm::dvec3> ps = rest_positions(ss);
  const std::vector<glm::dvec3> pc = rest_positions(cs);
  auto src = [&](int j) { return ps[rig.source_index[j]]; };
  auto can = [&](int j) { return pc[canonical_skeleton_index(j)]; };
  auto bone = [&](int from, int to, bool source) {
    const glm::dvec3 v = source ? src(to) - src(from) : can(to) - can(from);
    if (glm::length(v) < kMinBoneLength)
      throw InputError(
          where + ": rest bone from '" +
          (source ? map.source_joint[from] : std::string(canonical_joint_names()[from])) +
          "' to '" + (source ? map.source_joint[to] : std::string(canonical_joint_names()[to])) +
          "' has zero length, so it cannot be aligned");
    return v;
  };

  // Facing: forward = left x up, in the horizontal plane (canonical: +X x +Y = +Z).
  glm::dvec3 left = bone(kRFemur, kLFemur, true);
  glm::dvec3 forward = glm::cross(left, up());
  forward.y = 0.0;
  if (glm::length(forward) < kMinBoneLength)
    throw InputError(where + ": the rest hip axis is vertical, so the facing is undefined");
  forward = glm::normalize(forward);
  rig.facing = glm::angleAxis(std::atan2(forward.x, forward.z), up());
  rig.facing = glm::inverse(rig.facing);  // source forward -> +Z
  const glm::dquat f_inv = glm::inverse(rig.facing);

  for (int j = 0; j < kCanonicalJointCount; ++j) {
    glm::dquat a;
    switch (j) {
      case kPelvis:
      case kThorax: {
        const bool pel = j == kPelvis;
        const glm::dmat3 fc =
            pel ? frame_of(bone(kRFemur, kLFemur, false), bone(kPelvis, kThorax, false))
                : frame_of(bone(kThorax, kHead, false), bone(kRHumerus, kLHumerus, false));
        const glm::dmat3 fs =
            pel ? frame_of(bone(kRFemur, kLFemur, true), bone(kPelvis, kThorax, true))
                : frame_of(bone(kThorax, kHead, true), bone(kRHumerus, kLHumerus, true));
        a = glm::normalize(glm::quat_cast(fs * glm::transpose(fc)));
        break;
      }
      case kLToes:
      case kRToes:
      case kHead:
      case kLHand:
      case kRHand: {
        // Canonical child is an End Site: align its offset with the direction to the source
        // joint's first descendant (file order) at a distinct rest position (its End Site, or
        // the finger joint behind a zero-length hand joint); without one, keep the parent's
        // alignment (the joint keeps its rest relation to the parent bone).
        const int parent = j == kHead ? kThorax : j - 1;
        const int ci = canonical_skeleton_index(j);
        const glm::dvec3 bc = pc[ci + 1] - pc[ci];  // End Sites follow their joint
        const int si = rig.source_index[j];
        int d = -1;
        for (int k = si + 1; k < static_cast<int>(clip.joints.size()) && d < 0; ++k) {
          if (!is_descendant(clip, k, si)) break;  // left the subtree (depth-first order)
          if (glm::length(ps[k] - ps[si]) > kMinBoneLength) d = k;
        }
        a = d < 0 ? rig.alignment[parent] : shortest_arc(f_inv * bc, ps[d] - ps[si]) * f_inv;
        break;
      }
      default: {
        const int child = j + 1;  // every single-child canonical joint precedes its child
        a = shortest_arc(f_inv * bone(j, child, false), bone(j, child, true)) * f_inv;
        break;
      }
    }
    rig.alignment[j] = a;
  }

  // Leg length: femur + tibia bone lengths (rest), mean of both legs. Bone lengths rather than
  // the vertical extent, because some families splay the legs in the rest pose (cgspeed, ~20 deg).
  auto leg = [&](bool source) {
    auto len = [&](int a, int b) {
      return glm::length(source ? src(b) - src(a) : can(b) - can(a));
    };
    return 0.5 * (len(kLFemur, kLTibia) + len(kLTibia, kLFoot) + len(kRFemur, kRTibia) +
                  len(kRTibia, kRFoot));
  };
  const double leg_c = leg(false);
  const double leg_s = leg(true);
  if (!(leg_s > kMinBoneLength)) throw InputError(where + ": the rest legs have zero length");
  rig.scale = leg_c / leg_s;
  return rig;
}

CanonicalMotion retarget_clip(const BvhClip& clip, const JointMap& map) {
  RetargetRig rig = make_retarget_rig(clip, map);
  const Skeleton ss = skeleton_from_bvh(clip);
  const Skeleton& cs = canonical_skeleton();
  const int ns = ss.joint_count();
  const int nc = cs.joint_count();

  CanonicalMotion out;
  out.source = clip.source;
  out.frame_count = clip.frame_count;
  out.frame_time = clip.frame_time;
  out.scale = rig.scale;
  out.local_rotations.assign(static_cast<size_t>(clip.frame_count) * nc, glm::dquat(1, 0, 0, 0));
  out.root_position.resize(clip.frame_count);

  std::vector<glm::quat> lq(ns);
  std::vector<glm::vec3> lt(ns);
  std::vector<glm::dquat> sl(ns), sw(ns), cw(nc);
  std::vector<glm::dvec3> sp(ns);
  std::vector<double> ankle_min(clip.frame_count);
  std::vector<glm::dvec3> source_root(clip.frame_count);
  auto source_pose = [&](int f) {
    bvh_frame_pose(clip, f, lq, lt);
    for (int i = 0; i < ns; ++i) sl[i] = glm::dquat(lq[i]);
    // Non-root translation channels are rare; honour them by offsetting through lt.
    const glm::dvec3 root(lt[0]);
    for (int i = 0; i < ns; ++i) {
      const int p = ss.parents[i];
      if (p < 0) {
        sw[i] = sl[i];
        sp[i] = root;
      } else {
        sp[i] = sp[p] + sw[p] * glm::dvec3(lt[i]);
        sw[i] = sw[p] * sl[i];
      }
    }
  };
  // Flat stance feet: the rest alignment maps the canonical foot onto the source's rest foot,
  // which carries the source's own rest direction (100STYLE's ankle -> ball points 26.9 deg down,
  // the CMU canonical one is horizontal) into every stance. A mesh is built with its sole flat
  // in its rest pose (the procedural humanoid, glTF characters), so each foot and toe segment is
  // turned, once per clip, by the pitch that brings its median stance direction onto its
  // canonical rest direction: the stance sole is flat, the motion about it is the source's.
  rig.stance_pitch = stance_pitches(clip.frame_count, source_pose, sp, sw, rig);
  for (int k = 0; k < 4; ++k)
    rig.alignment[kFootJoints[k]] =
        rig.alignment[kFootJoints[k]] * glm::angleAxis(rig.stance_pitch[k], glm::dvec3(1, 0, 0));
  for (int f = 0; f < clip.frame_count; ++f) {
    source_pose(f);
    for (int j = 0; j < kCanonicalJointCount; ++j)
      cw[canonical_skeleton_index(j)] = rig.facing * sw[rig.source_index[j]] * rig.alignment[j];
    glm::dquat* local = out.local_rotations.data() + static_cast<size_t>(f) * nc;
    for (int j = 0; j < kCanonicalJointCount; ++j) {
      const int i = canonical_skeleton_index(j);
      const int p = cs.parents[i];
      local[i] = glm::normalize(p < 0 ? cw[i] : glm::inverse(cw[p]) * cw[i]);
      if (local[i].w < 0.0) local[i] = -local[i];
    }
    // The canonical pelvis sits midway between its hip joints; use the source's hip centre (the
    // source root may sit ~10 cm above the hips, as in cgspeed and imusim files).
    source_root[f] = 0.5 * (sp[rig.source_index[kLFemur]] + sp[rig.source_index[kRFemur]]);
    ankle_min[f] = std::min(sp[rig.source_index[kLFoot]].y, sp[rig.source_index[kRFoot]].y);
  }
  rig.source_stance_ankle_height = percentile(ankle_min, kStanceAnklePercentile);
  out.source_stance_ankle_height = rig.source_stance_ankle_height;
  out.stance_pitch = rig.stance_pitch;
  for (int f = 0; f < clip.frame_count; ++f) {
    glm::dvec3 p = rig.facing * source_root[f];
    p.x *= rig.scale;
    p.z *= rig.scale;
    p.y = rig.scale * (source_root[f].y - rig.source_stance_ankle_height) +
          kCanonicalStanceAnkleHeight;
    out.root_position[f] = p;
  }
  return out;
}

}  // namespace crowdsynth::learn
