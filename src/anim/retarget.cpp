#include "anim/retarget.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtx/quaternion.hpp>

#include "anim/forward_kinematics.h"
#include "anim/leg_ik.h"
#include "base/input_error.h"

namespace crowdsynth {
namespace {

// The shortest-arc rotation taking direction `from` onto direction `to` (both non-zero).
glm::mat3 rotation_between(const glm::vec3& from, const glm::vec3& to) {
  const glm::vec3 a = glm::normalize(from), b = glm::normalize(to);
  const float d = glm::dot(a, b);
  if (d > 1.0f - 1e-7f) return glm::mat3(1.0f);
  if (d < -1.0f + 1e-7f) {  // opposite: half a turn about any axis perpendicular to a
    glm::vec3 axis = glm::cross(a, glm::vec3(1, 0, 0));
    if (glm::dot(axis, axis) < 1e-6f) axis = glm::cross(a, glm::vec3(0, 1, 0));
    return glm::mat3_cast(glm::angleAxis(glm::pi<float>(), glm::normalize(axis)));
  }
  return glm::mat3_cast(glm::rotation(a, b));
}

// The turn about the vertical taking the horizontal part of `from` onto that of `to`: the
// alignment of a foot, whose sole stands flat on the ground in both rest poses (a glTF character's
// rest pose stands on its soles; the canonical one has the humanoid's shoe flat), so it may only
// turn the foot about the vertical. Aligning the bone itself instead tilted the sole by the
// angle between the two ankle-to-ball bones (46 degrees toe up for the Knight, whose bone points
// down-forward to its ball while the canonical one is horizontal). Identity where either has no
// horizontal part.
glm::mat3 yaw_between(glm::vec3 from, glm::vec3 to) {
  from.y = 0.0f;
  to.y = 0.0f;
  if (glm::dot(from, from) < 1e-12f || glm::dot(to, to) < 1e-12f) return glm::mat3(1.0f);
  return rotation_between(from, to);
}

bool is_ancestor(const Skeleton& s, int above, int joint) {
  for (int j = s.parents[joint]; j >= 0; j = s.parents[j])
    if (j == above) return true;
  return false;
}

// A(c) per canonical joint, parents first: single-child chains align their bone (a foot only
// turns about the vertical), leaves inherit.
std::vector<glm::mat3> align_bones(const Skeleton& canonical, const std::vector<glm::vec3>& rc,
                                   const std::vector<glm::vec3>& rk, const std::vector<int>& mapped_parent,
                                   const std::vector<int>& mapped_children, const std::vector<int>& driven) {
  const int n = canonical.joint_count();
  std::vector<glm::mat3> alignment(n, glm::mat3(1.0f));
  for (int a = 0; a < n; ++a) {
    if (driven[a] < 0) continue;
    const bool foot = canonical.names[a] == "lfoot" || canonical.names[a] == "rfoot";
    if (mapped_children[a] == 1) {
      for (int d = a + 1; d < n; ++d) {
        if (mapped_parent[d] != a) continue;
        const glm::vec3 from = rk[driven[d]] - rk[driven[a]], to = rc[d] - rc[a];
        alignment[a] = foot ? yaw_between(from, to) : rotation_between(from, to);
      }
    } else if (mapped_children[a] == 0 && mapped_parent[a] >= 0 && !foot) {  // a foot without a ball keeps its rest
      alignment[a] = alignment[mapped_parent[a]];
    }
  }
  return alignment;
}

// Offsets: every path a..d rotated and scaled onto A(a) (r(d) - r(a)), out.alignment set.
void fit_offsets(const Skeleton& canonical, const std::vector<glm::vec3>& rc,
                 const std::vector<glm::vec3>& rk, const std::vector<int>& mapped_parent,
                 const std::string& source, RetargetedBody& out) {
  auto fail = [&](const std::string& what) -> void { throw InputError(source + ": " + what); };
  const int n = canonical.joint_count();
  const std::vector<int>& driven = out.driven;
  out.skeleton = canonical;
  std::vector<float> scale(n, -1.0f);
  scale[0] = 1.0f;
  for (int d = 1; d < n; ++d) {
    if (driven[d] < 0) continue;
    const int a = mapped_parent[d];
    const glm::vec3 target = out.alignment[a] * (rk[driven[d]] - rk[driven[a]]);
    const glm::vec3 path = rc[d] - rc[a];
    if (glm::length(path) < 1e-6f)
      fail("canonical joints '" + canonical.names[a] + "' and '" + canonical.names[d] +
           "' coincide");
    const glm::mat3 turn = rotation_between(path, target);
    const float s = glm::length(target) / glm::length(path);
    for (int u = d; u != a; u = canonical.parents[u]) {
      if (scale[u] >= 0.0f)
        fail("canonical joint '" + canonical.names[u] + "' is unmapped but lies between '" +
             canonical.names[a] + "' and several mapped joints: map it");
      scale[u] = s;
      out.skeleton.offsets[u] = turn * canonical.offsets[u] * s;
    }
  }
  for (int u = 1; u < n; ++u)
    if (scale[u] < 0.0f) {
      scale[u] = scale[canonical.parents[u]];
      out.skeleton.offsets[u] = canonical.offsets[u] * scale[u];
    }
}

// Skin: the character mesh with its weights on the canonical joints that drive its joints.
void remap_skin(const Skeleton& character, const std::vector<int>& driver_of,
                const SkinnedMesh& mesh, SkinnedMesh& out_mesh) {
  std::vector<int> target(character.joint_count(), 0);
  for (int k = 0; k < character.joint_count(); ++k) {
    int j = k;
    while (j >= 0 && driver_of[j] < 0) j = character.parents[j];
    target[k] = j >= 0 ? driver_of[j] : 0;
  }
  out_mesh = mesh;
  for (size_t v = 0; v < mesh.vertex_count(); ++v) {
    std::array<int, 4> joint{};
    glm::vec4 weight(0.0f);
    int used = 0;
    for (int i = 0; i < 4; ++i) {
      if (mesh.weights[v][i] <= 0.0f) continue;
      const int c = target[mesh.joints[v][i]];
      int slot = 0;
      while (slot < used && joint[slot] != c) ++slot;
      if (slot == used) joint[used++] = c;
      weight[slot] += mesh.weights[v][i];
    }
    out_mesh.joints[v] = glm::u16vec4(joint[0], joint[1], joint[2], joint[3]);
    out_mesh.weights[v] = weight / (weight.x + weight.y + weight.z + weight.w);
  }
}

}  // namespace

SoleEnds fit_sole_points(const Skeleton& canonical, std::span<const glm::vec3> rest,
                         std::span<const glm::mat3> alignment, const SkinnedMesh& mesh) {
  const float c = std::cos(kSoleFitPitch), s = std::sin(kSoleFitPitch);
  SoleEnds out;
  for (int f = 0; f < 2; ++f) {
    const LegJoints leg = leg_or_none(canonical, f);
    const int foot = leg.ankle, ball = toe_points(canonical, leg).ball;
    if (ball < 0 || !std::isfinite(rest[size_t(ball)].x) || !std::isfinite(rest[size_t(foot)].x)) continue;
    const glm::vec3 forward(0.0f, 0.0f, 1.0f);  // the canonical feet point along +z (canonical_skeleton.cpp)
    const glm::mat3& a = alignment[size_t(foot)];
    // (height, along) of a vertex from the ankle, in the canonical frame: the toe is the lowest
    // when the foot pitches toe down, the heel the lowest when it pitches toe up.
    glm::vec2 heel(0.0f);
    glm::vec3 toe_at(0.0f);
    float low_front = INFINITY, low_back = INFINITY;
    for (size_t v = 0; v < mesh.vertex_count(); ++v) {
      float share = 0.0f;
      for (int i = 0; i < 4; ++i)
        if (mesh.joints[v][i] == foot || mesh.joints[v][i] == ball) share += mesh.weights[v][i];
      const glm::vec3 d = a * (mesh.positions[v] - rest[size_t(foot)]);
      if (share < 0.5f || d.y >= 0.0f) continue;
      const glm::vec2 p(d.y, glm::dot(d, forward));
      if (p.x * c - p.y * s < low_front) low_front = p.x * c - p.y * s, toe_at = mesh.positions[v];
      if (p.x * c + p.y * s < low_back) low_back = p.x * c + p.y * s, heel = p;
    }
    if (!std::isfinite(low_front)) continue;
    const glm::vec3 toe = alignment[size_t(ball)] * (toe_at - rest[size_t(ball)]);  // in the ball's frame
    if (toe.y < 0.0f) out.toe[size_t(f)] = glm::vec2(toe.y, glm::dot(toe, forward));
    out.heel[size_t(f)] = heel;
  }
  return out;
}

RetargetedBody retarget_character(const Skeleton& canonical, float canonical_ankle_height,
                                  const Skeleton& character, const SkinnedMesh& mesh,
                                  const JointMap& map, const std::string& source) {
  auto fail = [&](const std::string& what) -> void { throw InputError(source + ": " + what); };
  const int n = canonical.joint_count();
  std::vector<int> driven(n, -1), driver_of(character.joint_count(), -1);
  for (const auto& [can, chr] : map.pairs) {
    const int c = canonical.find(can), k = character.find(chr);
    if (c < 0) fail("joint_map: '" + can + "' is not a canonical joint");
    if (k < 0) fail("joint_map: '" + chr + "' (for '" + can + "') is not a joint of the character");
    if (driven[c] >= 0) fail("joint_map: canonical joint '" + can + "' is mapped twice");
    if (driver_of[k] >= 0) fail("joint_map: character joint '" + chr + "' is mapped twice");
    driven[c] = k;
    driver_of[k] = c;
  }
  if (driven[0] < 0)
    fail("joint_map: the canonical root '" + canonical.names[0] + "' must be mapped");
  for (const char* foot : {"lfoot", "rfoot"}) {
    const int f = canonical.find(foot);
    if (f < 0 || driven[f] < 0)
      fail(std::string("joint_map: the canonical ankle '") + foot + "' must be mapped");
  }
  const std::vector<glm::vec3> rc = rest_positions(canonical), rk = rest_positions(character);

  // Nearest mapped canonical ancestor of every mapped joint, and topology checks.
  std::vector<int> mapped_parent(n, -1), mapped_children(n, 0);
  for (int d = 1; d < n; ++d) {
    if (driven[d] < 0) continue;
    int a = canonical.parents[d];
    while (a >= 0 && driven[a] < 0) a = canonical.parents[a];
    mapped_parent[d] = a;
    ++mapped_children[a];
    if (!is_ancestor(character, driven[a], driven[d]))
      fail("mismatched rest pose topology: canonical '" + canonical.names[d] + "' is below '" +
           canonical.names[a] + "' but character joint '" + character.names[driven[d]] +
           "' is not below '" + character.names[driven[a]] + "'");
    if (glm::length(rk[driven[d]] - rk[driven[a]]) < 1e-6f)
      fail("character joints '" + character.names[driven[a]] + "' and '" +
           character.names[driven[d]] + "' are at the same rest position (zero-length bone)");
  }

  RetargetedBody out;
  out.driven = driven;
  out.alignment = align_bones(canonical, rc, rk, mapped_parent, mapped_children, driven);
  fit_offsets(canonical, rc, rk, mapped_parent, source, out);
  float ground = mesh.positions.empty() ? 0.0f : mesh.positions[0].y;
  for (const glm::vec3& p : mesh.positions) ground = std::min(ground, p.y);
  remap_skin(character, driver_of, mesh, out.mesh);
  std::vector<glm::vec3> rest(size_t(n), glm::vec3(NAN));  // the mesh's rest, per canonical joint
  for (int c = 0; c < n; ++c)
    if (driven[c] >= 0) rest[size_t(c)] = rk[size_t(driven[c])];
  const SoleEnds soles = fit_sole_points(canonical, rest, out.alignment, out.mesh);
  out.heel = soles.heel;
  out.toe = soles.toe;
  for (int f = 0; f < 2; ++f) {  // the swing clearance's toe tip (leg_ik.h: toe_points) on the sole's front
    const ToePoints toes = toe_points(canonical, leg_or_none(canonical, f));
    if (toes.tip >= 0 && soles.toe[size_t(f)].x < 0.0f)
      out.skeleton.offsets[size_t(toes.tip)] = glm::vec3(0.0f, soles.toe[size_t(f)]);
  }

  // Root height: drops from the root to the ankles in both rest poses.
  const int feet[2] = {canonical.find("lfoot"), canonical.find("rfoot")};
  const float drop_canon = rc[0].y - 0.5f * (rc[feet[0]].y + rc[feet[1]].y);
  const std::vector<glm::vec3> adapted = rest_positions(out.skeleton);
  const float drop_char = adapted[0].y - 0.5f * (adapted[feet[0]].y + adapted[feet[1]].y);
  const float ankle_char = 0.5f * (rk[driven[feet[0]]].y + rk[driven[feet[1]]].y) - ground;
  if (!(drop_canon > 1e-3f) || !(drop_char > 1e-3f))
    fail("the ankles are not below the root in the rest pose (not a standing humanoid)");
  out.root_height_scale = drop_char / drop_canon;
  out.root_height_offset = ankle_char - canonical_ankle_height * out.root_height_scale;

  out.mesh.inverse_bind.assign(n, glm::mat4(1.0f));
  for (int c = 0; c < n; ++c) {
    const glm::vec3 r = driven[c] >= 0 ? rk[driven[c]] : adapted[c];
    out.mesh.inverse_bind[c] = glm::mat4(out.alignment[c]) * glm::translate(glm::mat4(1.0f), -r);
  }
  out.mesh.validate(n);
  return out;
}

}  // namespace crowdsynth
