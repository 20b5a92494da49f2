#include "anim/walk_ground.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "anim/crowd_animation.h"
#include "anim/forward_kinematics.h"
#include "anim/skinning.h"

namespace crowdsynth {

StyleGroundReport measure_walk_ground(const SynergyModel& model, const SkinnedMesh& mesh,
                                      const SynthesizedWalk& walk, const std::string& label) {
  return measure_walk_ground(model.skeleton, contact_rule(model), mesh, walk, label);
}

StyleGroundReport measure_walk_ground(const Skeleton& skeleton, const ContactRule& rule, const SkinnedMesh& mesh,
                                      const SynthesizedWalk& walk, const std::string& label) {
  const int joints = skeleton.joint_count();
  if (mesh.inverse_bind.size() != size_t(joints))
    throw std::invalid_argument("walk ground metrics: the mesh is not bound to the skeleton");
  const SolePoints soles = make_sole_points(mesh, skeleton);
  FootGroundStats stats({label}, 1, walk.frame_time);
  std::vector<glm::vec3> translations = skeleton.offsets;
  std::vector<glm::mat4> world(static_cast<size_t>(joints));
  std::vector<gpu::SkinMatrix> skin(static_cast<size_t>(joints));
  SoleSample s;
  for (int f = 0; f < walk.frame_count; ++f) {
    const std::span<const glm::quat> rotations(walk.local_rotations.data() + size_t(f) * size_t(joints), size_t(joints));
    translations[0] = walk.root_positions[size_t(f)];
    forward_kinematics(skeleton, rotations, translations, glm::mat4(1.0f), world);
    for (int j = 0; j < joints; ++j) skin[size_t(j)] = to_skin_matrix(world[size_t(j)] * mesh.inverse_bind[size_t(j)]);
    skin_sole_points(soles, skin, s);
    uint32_t contacts = 0;
    for (int k = 0; k < 2; ++k)
      if (world[size_t(soles.foot_joint[k])][3][1] < rule.stance_height) contacts |= 1u << k;
    stats.observe(0, 0, s, contacts, glm::vec2(world[0][3].x, world[0][3].z));
  }
  const std::vector<StyleGroundReport> r = stats.report();
  return r.empty() ? StyleGroundReport{label} : r.front();
}

std::string walk_ground_summary(const StyleGroundReport& g) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "feet (skinned mesh, cm): stance sole p5 %.1f min %.1f; swing clearance p50 %.1f min %.1f (%lld "
                "of %lld swings clear); L-R sole %.2f toe %.2f; toe slide per stance %.1f (p95 %.1f); pelvis "
                "ripple %.2f (over %lld s); heel strike %+.1f deg\n",
                g.stance_sole_p5 * 100, g.stance_sole_min * 100, g.swing_clearance_p50 * 100,
                g.swing_clearance_min * 100, (long long)std::llround(g.swings_clearing * double(g.swings)),
                (long long)g.swings, g.sole_asymmetry * 100,
                g.toe_asymmetry * 100, g.slide_mean * 100, g.slide_p95 * 100, g.pelvis_ripple, (long long)g.windows,
                g.heel_strike_deg);
  return buf;
}

}  // namespace crowdsynth
