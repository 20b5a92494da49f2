#include "anim/retarget.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtx/quaternion.hpp>

#include "anim/forward_kinematics.h"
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

bool is_ancestor(const Skeleton& s, int above, int joint) {
  for (int j = s.parents[joint]; j >= 0; j = s.parents[j])
    if (j == above) return true;
  return false;
}

std::vector<glm::vec3> rest_positions(const Skeleton& s) {
  std::vector<glm::mat4> world(s.joint_count());
  rest_pose(s, world);
  std::vector<glm::vec3> out;
  for (const glm::mat4& m : world) out.emplace_back(m[3]);
  return out;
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
  out.alignment.assign(n, glm::mat3(1.0f));
  // Alignment, parents first: single-child chains align their bone, leaves inherit.
  for (int a = 0; a < n; ++a) {
    if (driven[a] < 0) continue;
    if (mapped_children[a] == 1) {
      for (int d = a + 1; d < n; ++d)
        if (mapped_parent[d] == a)
          out.alignment[a] = rotation_between(rk[driven[d]] - rk[driven[a]], rc[d] - rc[a]);
    } else if (mapped_children[a] == 0 && mapped_parent[a] >= 0) {
      out.alignment[a] = out.alignment[mapped_parent[a]];
    }
  }
  fit_offsets(canonical, rc, rk, mapped_parent, source, out);

  // Root height: drops from the root to the ankles in both rest poses.
  float ground = mesh.positions.empty() ? 0.0f : mesh.positions[0].y;
  for (const glm::vec3& p : mesh.positions) ground = std::min(ground, p.y);
  const int feet[2] = {canonical.find("lfoot"), canonical.find("rfoot")};
  const float drop_canon = rc[0].y - 0.5f * (rc[feet[0]].y + rc[feet[1]].y);
  const std::vector<glm::vec3> adapted = rest_positions(out.skeleton);
  const float drop_char = adapted[0].y - 0.5f * (adapted[feet[0]].y + adapted[feet[1]].y);
  const float ankle_char = 0.5f * (rk[driven[feet[0]]].y + rk[driven[feet[1]]].y) - ground;
  if (!(drop_canon > 1e-3f) || !(drop_char > 1e-3f))
    fail("the ankles are not below the root in the rest pose (not a standing humanoid)");
  out.root_height_scale = drop_char / drop_canon;
  out.root_height_offset = ankle_char - canonical_ankle_height * out.root_height_scale;

  remap_skin(character, driver_of, mesh, out.mesh);
  out.mesh.inverse_bind.assign(n, glm::mat4(1.0f));
  for (int c = 0; c < n; ++c) {
    const glm::vec3 r = driven[c] >= 0 ? rk[driven[c]] : adapted[c];
    out.mesh.inverse_bind[c] = glm::mat4(out.alignment[c]) * glm::translate(glm::mat4(1.0f), -r);
  }
  out.mesh.validate(n);
  return out;
}

}  // namespace crowdsynth
