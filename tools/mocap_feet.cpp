// Skinned-feet metrics of motion-capture clips, measured exactly as the exports' are
// (anim/walk_ground.h): the procedural humanoid built on the clip's own skeleton (which needs the
// canonical joint names, as CMU subject 16's 30 fps set has them) or, with --retarget, on the
// canonical skeleton with the clip retargeted onto it as the learner sees it
// (learning/data/retarget_to_canonical.h; its skeleton family detected from the joint names with
// the maps of --joint-maps, default learning/configs/joint_maps: run it from the repository root),
// every frame posed and its soles skinned, a foot in stance while its ankle is below the clip's stance height
// (the ankle height that a --stance share of the frames of both feet lie under; 0.6, a walk's
// stance share), the clip lifted so that the 5th percentile of its lowest sole vertex is on the
// ground (captures differ in floor height and the humanoid's sole sits on the skeleton's own
// ankles). Clips are read every k-th frame so that their rate is at most --fps (default 30, the
// exports' rate). Prints a markdown table, one row per clip; docs/feet.md has the numbers.
// Usage: mocap_feet [--fps N] [--stance SHARE] [--retarget [--joint-maps DIR]] FILE.bvh...
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "anim/forward_kinematics.h"
#include "anim/humanoid_mesh.h"
#include "anim/skinning.h"
#include "anim/sole_points.h"
#include "anim/walk_ground.h"
#include "data/joint_map_detect.h"
#include "data/retarget_to_canonical.h"
#include "io/bvh.h"
#include "io/bvh_playback.h"

using namespace crowdsynth;

namespace {

// Every `step`-th frame of a clip as a walk (rotations and root positions as the clip has them).
SynthesizedWalk walk_of(const ClipPoses& clip, int step) {
  const size_t joints = size_t(clip.skeleton.joint_count());
  SynthesizedWalk w;
  w.frame_time = clip.frame_time * step;
  for (int f = 0; f < clip.frame_count; f += step) {
    w.local_rotations.insert(w.local_rotations.end(), clip.rotations.begin() + f * joints,
                             clip.rotations.begin() + (f + 1) * joints);
    w.root_positions.push_back(clip.root_positions[size_t(f)]);
    ++w.frame_count;
  }
  return w;
}

// Every `step`-th frame of a retargeted clip as a walk on the canonical skeleton.
SynthesizedWalk walk_of(const learn::CanonicalMotion& m, int step) {
  SynthesizedWalk w;
  w.frame_time = m.frame_time * step;
  for (int f = 0; f < m.frame_count; f += step) {
    for (const glm::dquat& q : m.frame_rotations(f)) w.local_rotations.push_back(glm::quat(q));
    w.root_positions.push_back(glm::vec3(m.root_position[size_t(f)]));
    ++w.frame_count;
  }
  return w;
}

double quantile(std::vector<float> v, double q) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, size_t(q * double(v.size())))];
}

// Per frame: the lowest sole vertex of either foot, and both ankle heights.
void sole_and_ankles(const Skeleton& sk, const SkinnedMesh& mesh, const SynthesizedWalk& w,
                     std::vector<float>& lowest, std::vector<float>& ankles) {
  const size_t joints = size_t(sk.joint_count());
  const SolePoints soles = make_sole_points(mesh, sk);
  std::vector<glm::vec3> translations = sk.offsets;
  std::vector<glm::mat4> world(joints);
  std::vector<gpu::SkinMatrix> skin(joints);
  SoleSample s;
  for (int f = 0; f < w.frame_count; ++f) {
    translations[0] = w.root_positions[size_t(f)];
    forward_kinematics(sk, std::span<const glm::quat>(w.local_rotations).subspan(size_t(f) * joints, joints),
                       translations, glm::mat4(1.0f), world);
    for (size_t j = 0; j < joints; ++j) skin[j] = to_skin_matrix(world[j] * mesh.inverse_bind[j]);
    skin_sole_points(soles, skin, s);
    lowest.push_back(std::min(s.lowest[0], s.lowest[1]));
    for (int k = 0; k < 2; ++k) ankles.push_back(world[size_t(soles.foot_joint[k])][3][1]);
  }
}

}  // namespace

int main(int argc, char** argv) {
  double fps = 30.0, stance = 0.6;
  std::string maps = "learning/configs/joint_maps";
  bool retarget = false;
  std::vector<std::string> files;
  for (int a = 1; a < argc; ++a) {
    if (!std::strcmp(argv[a], "--fps") && a + 1 < argc)
      fps = std::atof(argv[++a]);
    else if (!std::strcmp(argv[a], "--stance") && a + 1 < argc)
      stance = std::atof(argv[++a]);
    else if (!std::strcmp(argv[a], "--retarget"))
      retarget = true;
    else if (!std::strcmp(argv[a], "--joint-maps") && a + 1 < argc)
      maps = argv[++a];
    else
      files.push_back(argv[a]);
  }
  if (files.empty() || !(fps > 0.0) || !(stance > 0.0 && stance < 1.0)) {
    std::fprintf(stderr, "usage: mocap_feet [--fps N] [--stance SHARE in (0, 1)] [--retarget [--joint-maps DIR]] FILE.bvh...\n");
    return 2;
  }
  std::printf(
      "| clip | fps | stances | lifted (cm) | stance sole p5 / min (cm) | swing clearance p50 (cm) | toe slide per stance mean / p95 (cm) | "
      "heel strike from the flat foot (deg) | flat foot from bind (deg) | L-R sole / toe (cm) | pelvis ripple |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  try {
    for (const std::string& file : files) {
      const BvhClip bvh = load_bvh(file);
      const int step = std::max(1, int(std::lround(1.0 / (bvh.frame_time * fps))));
      ClipPoses own;
      SynthesizedWalk w;
      if (retarget) {
        w = walk_of(learn::retarget_clip(bvh, learn::detect_joint_map(bvh, maps)), step);
      } else {
        own = clip_poses_from_bvh(bvh);
        w = walk_of(own, step);
      }
      const Skeleton& sk = retarget ? learn::canonical_skeleton() : own.skeleton;
      const SkinnedMesh mesh = make_humanoid_mesh(sk);
      std::vector<float> lowest, ankles;
      sole_and_ankles(sk, mesh, w, lowest, ankles);
      const float lift = -float(quantile(lowest, 0.05));
      for (glm::vec3& r : w.root_positions) r.y += lift;
      ContactRule rule;
      rule.stance_height = float(quantile(ankles, stance)) + lift;

      const std::string name = file.substr(file.find_last_of('/') + 1);
      const StyleGroundReport g = measure_walk_ground(sk, rule, mesh, w, name);
      std::printf("| %s | %.0f | %lld | %.1f | %.1f / %.1f | %.1f | %.1f / %.1f | %+.1f | %+.1f | %.2f / %.2f | %.2f |\n", name.c_str(),
                  1.0 / w.frame_time, (long long)g.stances, lift * 100, g.stance_sole_p5 * 100, g.stance_sole_min * 100,
                  g.swing_clearance_p50 * 100, g.slide_mean * 100, g.slide_p95 * 100, g.heel_strike_deg, g.flat_pitch_deg,
                  g.sole_asymmetry * 100, g.toe_asymmetry * 100, g.pelvis_ripple);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mocap_feet: %s\n", e.what());
    return 1;
  }
  return 0;
}
