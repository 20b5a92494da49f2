// Procedural humanoid mesh: for hand-built skeletons mirroring the five mocap families (and the
// real files when ../shared/mocap is present) the mesh has a documented size, valid skin weights,
// closed outward-facing parts, human proportions, and deforms with its bones.
#include "anim/humanoid_mesh.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtx/component_wise.hpp>

#include "anim/forward_kinematics.h"
#include "anim/humanoid_rig.h"
#include "anim/skinning.h"
#include "base/input_error.h"
#include "io/bvh.h"
#include "support/test_data.h"

namespace crowdsynth {
namespace {

// Skeletons mirroring the five mocap families, offsets in metres copied (rounded) from the real
// files' hierarchies. Built with add(name, parent, offset); end sites with end(parent, offset).
struct SkeletonBuilder {
  float unit = 1.0f;  // metres per offset unit
  Skeleton s;
  SkeletonBuilder& add(const std::string& name, const std::string& parent, glm::vec3 offset,
                       bool end_site = false) {
    s.names.push_back(name);
    s.parents.push_back(parent.empty() ? -1 : s.find(parent));
    if (!parent.empty() && s.parents.back() < 0) throw std::logic_error("no parent " + parent);
    s.offsets.push_back(offset * unit);
    s.is_end_site.push_back(end_site ? 1 : 0);
    return *this;
  }
  SkeletonBuilder& end(const std::string& parent, glm::vec3 offset) {
    return add(parent + "_end", parent, offset, true);
  }
  Skeleton build() {
    s.validate();
    return s;
  }
};

// CMU subject 16 retargeted (lasagnaphil/gengine): 19 joints, cm -> m, faces +Z, arms down.
Skeleton cmu16_skeleton() {
  SkeletonBuilder b{0.01f};
  b.add("pelvis", "", glm::vec3(0, 87, 0));
  for (const std::string p : {"l", "r"}) {
    const float sx = p == "l" ? 1.0f : -1.0f;
    b.add(p + "femur", "pelvis", glm::vec3(11.45f * sx, 0, 0));
    b.add(p + "tibia", p + "femur", glm::vec3(0, -42.03f, 0));
    b.add(p + "foot", p + "tibia", glm::vec3(0, -39.93f, 0));
    b.add(p + "toes", p + "foot", glm::vec3(0, 0, 11.78f));
    b.end(p + "toes", glm::vec3(0, 0, 5));
  }
  b.add("thorax", "pelvis", glm::vec3(0, 11.26f, -5));
  b.add("head", "thorax", glm::vec3(0, 43.8f, 0));
  b.end("head", glm::vec3(0, 5, 0));
  for (const std::string p : {"l", "r"}) {
    const float sx = p == "l" ? 1.0f : -1.0f;
    b.add(p + "clavicle", "thorax", glm::vec3(0, 39.86f, 0));
    b.add(p + "humerus", p + "clavicle", glm::vec3(17.38f * sx, 4.96f, 0));
    b.add(p + "radius", p + "humerus", glm::vec3(0, -27.56f, 0));
    b.add(p + "hand", p + "radius", glm::vec3(0, -26.93f, 0));
    b.end(p + "hand", glm::vec3(0, -5, 0));
  }
  return b.build();
}

// 100STYLE (RSMT reference files): 23 joints, cm -> m, T-pose, faces +Z.
Skeleton style100_skeleton() {
  SkeletonBuilder b{0.01f};
  b.add("Hips", "", glm::vec3(0, 98, 0));
  b.add("Chest", "Hips", glm::vec3(0, 12.95f, -0.03f));
  b.add("Chest2", "Chest", glm::vec3(0, 10.28f, 0.05f));
  b.add("Chest3", "Chest2", glm::vec3(0, 9.29f, 0));
  b.add("Chest4", "Chest3", glm::vec3(0, 9.29f, 0));
  b.add("Neck", "Chest4", glm::vec3(0, 13.3f, 0));
  b.add("Head", "Neck", glm::vec3(0, 8.96f, 0.1f));
  b.end("Head", glm::vec3(0, 17.12f, 0.04f));
  for (const std::string p : {"Right", "Left"}) {
    const float sx = p == "Left" ? 1.0f : -1.0f;
    b.add(p + "Collar", "Chest4", glm::vec3(3.19f * sx, 7.45f, 0));
    b.add(p + "Shoulder", p + "Collar", glm::vec3(15.79f * sx, 0, 0));
    b.add(p + "Elbow", p + "Shoulder", glm::vec3(31.15f * sx, 0, 0));
    b.add(p + "Wrist", p + "Elbow", glm::vec3(25.54f * sx, 0, 0));
    b.end(p + "Wrist", glm::vec3(19.13f * sx, 0, 0));
  }
  for (const std::string p : {"Right", "Left"}) {
    const float sx = p == "Left" ? 1.0f : -1.0f;
    b.add(p + "Hip", "Hips", glm::vec3(10.75f * sx, 0.14f, 0.01f));
    b.add(p + "Knee", p + "Hip", glm::vec3(0, -43.74f, -0.01f));
    b.add(p + "Ankle", p + "Knee", glm::vec3(0, -43.21f, 0.09f));
    b.add(p + "Toe", p + "Ankle", glm::vec3(0, -9.7f, 19.15f));
    b.end(p + "Toe", glm::vec3(0, -1.29f, 4.89f));
  }
  return b.build();
}

// cgspeed CMU BVH (131_01): 31 joints, CMU units -> m, A-pose legs, arms down, faces +Z.
Skeleton cgspeed_skeleton() {
  SkeletonBuilder b{0.056444f};
  b.add("Hips", "", glm::vec3(0, 16.5f, 0));
  for (const std::string p : {"Left", "Right"}) {
    const float sx = p == "Left" ? 1.0f : -1.0f;
    const std::string c = p == "Left" ? "L" : "R";
    b.add(c + "HipJoint", "Hips", glm::vec3(0));
    b.add(p + "Hip", c + "HipJoint", glm::vec3(1.25f * sx, -1.64f, 0.72f));
    b.add(p + "Knee", p + "Hip", glm::vec3(2.49f * sx, -6.85f, 0));
    b.add(p + "Ankle", p + "Knee", glm::vec3(2.37f * sx, -6.51f, 0));
    b.add(p + "Toe", p + "Ankle", glm::vec3(0.15f * sx, -0.41f, 2.21f));
    b.end(p + "Toe", glm::vec3(0, 0, 1.13f));
  }
  b.add("lowerback", "Hips", glm::vec3(0));
  b.add("Chest", "lowerback", glm::vec3(-0.02f, 1.99f, 0));
  b.add("Chest2", "Chest", glm::vec3(-0.01f, 1.99f, -0.01f));
  b.add("lowerneck", "Chest2", glm::vec3(0));
  b.add("Neck", "lowerneck", glm::vec3(0, 1.61f, 0.11f));
  b.add("Head", "Neck", glm::vec3(-0.01f, 1.6f, 0.01f));
  b.end("Head", glm::vec3(0, 1.63f, -0.01f));
  for (const std::string p : {"Left", "Right"}) {
    const float sx = p == "Left" ? 1.0f : -1.0f;
    const std::string c = p == "Left" ? "L" : "R";
    const std::string h = p == "Left" ? "lhand" : "rhand";
    b.add(p + "Collar", "Chest2", glm::vec3(0));
    b.add(p + "Shoulder", p + "Collar", glm::vec3(3.05f * sx, 1.47f, -0.02f));
    b.add(p + "Elbow", p + "Shoulder", glm::vec3(0, -4.25f, 0));
    b.add(p + "Wrist", p + "Elbow", glm::vec3(0, -3.28f, 0));
    b.add(h, p + "Wrist", glm::vec3(0));
    b.add(c + "Fingers", h, glm::vec3(0, -0.66f, 0));
    b.end(c + "Fingers", glm::vec3(0, -0.53f, 0));
    b.add(c + "Thumb", h, glm::vec3(0));
    b.end(c + "Thumb", glm::vec3(0.54f * sx, -0.54f, 0));
  }
  return b.build();
}

// imusim (MotionBuilder BVH of CMU ASF 16_15): 29 joints, cm -> m, faces -Z, feet pointing down.
Skeleton imusim_skeleton() {
  SkeletonBuilder b{0.01f};
  b.add("root", "", glm::vec3(0, 105, 0));
  b.add("lowerback", "root", glm::vec3(0));
  b.add("upperback", "lowerback", glm::vec3(0, 11.99f, -1.44f));
  b.add("thorax", "upperback", glm::vec3(0.32f, 12.1f, -0.19f));
  b.add("lowerneck", "thorax", glm::vec3(0.32f, 12.26f, 0.49f));
  b.add("upperneck", "lowerneck", glm::vec3(-0.56f, 9.18f, 1.37f));
  b.add("head", "upperneck", glm::vec3(0.61f, 9.37f, -1.28f));
  b.end("head", glm::vec3(0.25f, 9.5f, -0.6f));
  for (const std::string p : {"l", "r"}) {
    const float sx = p == "l" ? 1.0f : -1.0f;
    b.add(p + "clavicle", "thorax", glm::vec3(0.32f, 12.26f, 0.49f));
    b.add(p + "humerus", p + "clavicle", glm::vec3(18.0f * sx, 5.2f, -3.2f));
    b.add(p + "radius", p + "humerus", glm::vec3(0, -29.5f, 0));
    b.add(p + "wrist", p + "radius", glm::vec3(0, -21.2f, 0));
    b.add(p + "hand", p + "wrist", glm::vec3(0, -10.6f, 0));
    b.add(p + "fingers", p + "hand", glm::vec3(0, -3.0f, 0));
    b.end(p + "fingers", glm::vec3(0, -2.4f, 0));
    b.add(p + "thumb", p + "wrist", glm::vec3(0, -10.6f, 0));
    b.end(p + "thumb", glm::vec3(0, -3.5f, 0));
  }
  for (const std::string p : {"r", "l"}) {
    const float sx = p == "l" ? 1.0f : -1.0f;
    b.add(p + "femur", "root", glm::vec3(8.65f * sx, -9.97f, 4.14f));
    b.add(p + "tibia", p + "femur", glm::vec3(0, -40.0f, 0));
    b.add(p + "foot", p + "tibia", glm::vec3(0, -43.7f, 0));
    b.add(p + "toes", p + "foot", glm::vec3(0, -12.3f, -3.9f));
    b.end(p + "toes", glm::vec3(0, -6.4f, 0));
  }
  return b.build();
}

// DAZ-style (beemsoft CMU salsa, rescaled to metres by its author): 43 joints, fingers, eyes,
// no toe joint, no head end site; T-pose.
Skeleton daz_skeleton() {
  SkeletonBuilder b;
  b.add("hip", "", glm::vec3(0, 0.70f, 0));
  b.add("abdomen", "hip", glm::vec3(0, 0.16f, -0.01f));
  b.add("chest", "abdomen", glm::vec3(0, 0.09f, 0));
  b.add("neck", "chest", glm::vec3(0, 0.17f, -0.02f));
  b.add("head", "neck", glm::vec3(0, 0.06f, 0.01f));
  b.add("leftEye", "head", glm::vec3(0.03f, 0.06f, 0.06f));
  b.end("leftEye", glm::vec3(0.01f, 0, 0));
  b.add("rightEye", "head", glm::vec3(-0.03f, 0.06f, 0.06f));
  b.end("rightEye", glm::vec3(0.01f, 0, 0));
  for (const std::string p : {"r", "l"}) {
    const float sx = p == "l" ? 1.0f : -1.0f;
    b.add(p + "Collar", "chest", glm::vec3(0.02f * sx, 0.15f, -0.04f));
    b.add(p + "Shldr", p + "Collar", glm::vec3(0.07f * sx, -0.02f, 0.01f));
    b.add(p + "ForeArm", p + "Shldr", glm::vec3(0.22f * sx, -0.01f, 0));
    b.add(p + "Hand", p + "ForeArm", glm::vec3(0.18f * sx, 0.01f, 0.06f));
    const struct {
      const char* name;
      glm::vec3 a, b, e;
    } fingers[] = {{"Thumb", {0.01f, 0, 0.03f}, {0.03f, 0, 0.03f}, {0.01f, -0.01f, 0.01f}},
                   {"Index", {0.06f, 0.01f, 0.04f}, {0.02f, -0.01f, 0.01f}, {0.01f, 0, 0.01f}},
                   {"Mid", {0.06f, 0.01f, 0.03f}, {0.02f, 0, 0.01f}, {0.02f, 0, 0.01f}},
                   {"Ring", {0.07f, 0, 0.01f}, {0.02f, -0.01f, 0}, {0.02f, 0, 0}},
                   {"Pinky", {0.06f, 0, 0}, {0.01f, -0.01f, -0.01f}, {0.01f, 0, 0}}};
    for (const auto& f : fingers) {
      const glm::vec3 m(sx, 1, 1);
      b.add(p + f.name + "1", p + "Hand", f.a * m);
      b.add(p + f.name + "2", p + f.name + "1", f.b * m);
      b.end(p + f.name + "2", f.e * m);
    }
  }
  for (const std::string p : {"r", "l"}) {
    const float sx = p == "l" ? 1.0f : -1.0f;
    b.add(p + "Buttock", "hip", glm::vec3(0.07f * sx, 0.03f, 0.01f));
    b.add(p + "Thigh", p + "Buttock", glm::vec3(0, -0.01f, -0.02f));
    b.add(p + "Shin", p + "Thigh", glm::vec3(0, -0.29f, 0.01f));
    b.add(p + "Foot", p + "Shin", glm::vec3(0.01f * sx, -0.35f, -0.04f));
    b.end(p + "Foot", glm::vec3(-0.01f * sx, -0.03f, 0.09f));
  }
  return b.build();
}

struct Family {
  const char* name;
  Skeleton (*make)();
  // True when the head end site marks the top of the head; otherwise (an end site a few
  // centimetres above a neck-base "head" joint, or none) the head is added above the shoulders.
  bool crown_end_site;
  const char* knee;   // left knee (the joint that rotates the shin)
  const char* elbow;  // left elbow
};

const Family kFamilies[] = {
    {"cmu16", cmu16_skeleton, false, "ltibia", "lradius"},
    {"style100", style100_skeleton, true, "LeftKnee", "LeftElbow"},
    {"cgspeed", cgspeed_skeleton, true, "LeftKnee", "LeftElbow"},
    {"imusim", imusim_skeleton, true, "ltibia", "lradius"},
    {"daz", daz_skeleton, false, "lShin", "lForeArm"},
};

bool finger_or_eye(const std::string& name) {
  std::string n;
  for (char c : name) n += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const char* w : {"finger", "thumb", "index", "mid1", "mid2", "ring", "pinky", "eye"})
    if (n.find(w) != std::string::npos) return true;
  return false;
}

// Connected components of the triangle graph: component id per vertex.
std::vector<int> components(const SkinnedMesh& m, int& count) {
  std::vector<int> parent(m.vertex_count());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (size_t i = 0; i < m.indices.size(); i += 3)
    for (int k = 1; k < 3; ++k) parent[find(m.indices[i + k])] = find(m.indices[i]);
  std::map<int, int> ids;
  std::vector<int> comp(m.vertex_count());
  for (size_t v = 0; v < m.vertex_count(); ++v)
    comp[v] = ids.emplace(find(static_cast<int>(v)), static_cast<int>(ids.size())).first->second;
  count = static_cast<int>(ids.size());
  return comp;
}

// Generalised winding number of the closed triangle set `tris` around p (1 inside, 0 outside).
double winding_number(const SkinnedMesh& m, const std::vector<size_t>& tris, glm::dvec3 p) {
  double total = 0.0;
  for (size_t t : tris) {
    glm::dvec3 a = glm::dvec3(m.positions[m.indices[t]]) - p;
    glm::dvec3 b = glm::dvec3(m.positions[m.indices[t + 1]]) - p;
    glm::dvec3 c = glm::dvec3(m.positions[m.indices[t + 2]]) - p;
    const double la = glm::length(a), lb = glm::length(b), lc = glm::length(c);
    const double num = glm::dot(a, glm::cross(b, c));
    const double den =
        la * lb * lc + glm::dot(a, b) * lc + glm::dot(b, c) * la + glm::dot(c, a) * lb;
    total += 2.0 * std::atan2(num, den);
  }
  return total / (4.0 * 3.14159265358979323846);
}

float mesh_height(const SkinnedMesh& m) {
  float lo = 1e9f, hi = -1e9f;
  for (const glm::vec3& p : m.positions) lo = std::min(lo, p.y), hi = std::max(hi, p.y);
  return hi - lo;
}

// The checks every generated mesh must pass; `what` names it in failures.
void check_mesh(const Skeleton& s, const SkinnedMesh& m, const std::string& what) {
  SCOPED_TRACE(what);
  ASSERT_NO_THROW(m.validate(s.joint_count()));
  // Weights: non-negative and summing to 1 (at most 4 influences by the vec4 layout); unit normals.
  for (size_t v = 0; v < m.vertex_count(); ++v) {
    const glm::vec4 w = m.weights[v];
    ASSERT_GE(std::min({w.x, w.y, w.z, w.w}), 0.0f) << "vertex " << v;
    ASSERT_NEAR(w.x + w.y + w.z + w.w, 1.0f, 1e-5f) << "vertex " << v;
    ASSERT_NEAR(glm::length(m.normals[v]), 1.0f, 1e-4f) << "vertex " << v;
  }
  // Watertight: every undirected edge is used by exactly two triangles, once in each direction
  // (closed, consistently oriented 2-manifold parts), and each part has Euler characteristic 2.
  std::map<std::pair<uint32_t, uint32_t>, int> directed;
  for (size_t i = 0; i < m.indices.size(); i += 3)
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = m.indices[i + k], b = m.indices[i + (k + 1) % 3];
      ASSERT_NE(a, b) << "degenerate triangle " << i / 3;
      ++directed[{a, b}];
    }
  for (const auto& [edge, count] : directed) {
    ASSERT_EQ(count, 1) << "edge " << edge.first << "-" << edge.second
                        << " used twice the same way";
    ASSERT_EQ(directed.count({edge.second, edge.first}), 1u)
        << "edge " << edge.first << "-" << edge.second << " has no opposite half (hole)";
  }
  int parts = 0;
  const std::vector<int> comp = components(m, parts);
  // torso, neck, head, 2 legs, 2 shoes, 2 arms
  EXPECT_EQ(parts, analyse_humanoid(s).arms.empty() ? 7 : 9);
  std::vector<int> v_count(parts, 0), f_count(parts, 0), e_count(parts, 0);
  for (size_t v = 0; v < m.vertex_count(); ++v) ++v_count[comp[v]];
  for (size_t i = 0; i < m.indices.size(); i += 3) ++f_count[comp[m.indices[i]]];
  for (const auto& [edge, count] : directed)
    if (edge.first < edge.second) ++e_count[comp[edge.first]];
  for (int c = 0; c < parts; ++c)
    EXPECT_EQ(v_count[c] - e_count[c] + f_count[c], 2) << "part " << c << " is not a sphere";
  // Outward normals: a point a little outside each vertex along its normal is outside its part,
  // a point a little inside is inside (generalised winding number), for all but a few vertices.
  std::vector<std::vector<size_t>> part_tris(parts);
  for (size_t i = 0; i < m.indices.size(); i += 3) part_tris[comp[m.indices[i]]].push_back(i);
  const double eps = 1e-3 * mesh_height(m);
  size_t good = 0;
  for (size_t v = 0; v < m.vertex_count(); ++v) {
    const glm::dvec3 p(m.positions[v]), n(m.normals[v]);
    const double out = winding_number(m, part_tris[comp[v]], p + eps * n);
    const double in = winding_number(m, part_tris[comp[v]], p - eps * n);
    good += out < 0.5 && in > 0.5;
  }
  EXPECT_GE(good, m.vertex_count() * 98 / 100) << good << " of " << m.vertex_count();
}

TEST(HumanoidMesh, FamiliesGiveValidClosedMeshes) {
  for (const Family& f : kFamilies) {
    const Skeleton s = f.make();
    const SkinnedMesh m = make_humanoid_mesh(s);
    check_mesh(s, m, f.name);
    EXPECT_GE(m.triangle_count(), 1500u);
    EXPECT_LE(m.triangle_count(), 3000u);
    // The documented size (humanoid_mesh.h), the same for every family.
    EXPECT_EQ(m.triangle_count(), 2448u) << f.name;
    EXPECT_EQ(m.vertex_count(), 1242u) << f.name;
  }
}

TEST(HumanoidMesh, HeightIsSkeletonHeightPlusHead) {
  for (const Family& f : kFamilies) {
    const Skeleton s = f.make();
    const SkinnedMesh m = make_humanoid_mesh(s);
    const std::vector<glm::vec3> p = rest_positions(s);
    float lo = 1e9f, hi = -1e9f, shoulder = 0.0f;
    for (int j = 0; j < s.joint_count(); ++j) {
      if (finger_or_eye(s.names[j])) continue;
      lo = std::min(lo, p[j].y);
      hi = std::max(hi, p[j].y);
    }
    for (const char* name : {"lhumerus", "LeftShoulder", "lShldr"})
      if (s.find(name) >= 0) shoulder = p[s.find(name)].y;
    // With the crown as an end site the skeleton spans the body; otherwise the head is added
    // above the shoulders, which stand at 0.818 of stature (Drillis & Contini), less the ankle's
    // few centimetres: 0.80 from the lowest joint.
    const float expected = f.crown_end_site ? hi - lo : (shoulder - lo) / 0.80f;
    EXPECT_NEAR(mesh_height(m), expected, 0.05f * expected) << f.name;
  }
}

// The dominant joint of a vertex.
int dominant_joint(const SkinnedMesh& m, size_t v) {
  int best = 0;
  for (int k = 1; k < 4; ++k)
    if (m.weights[v][k] > m.weights[v][best]) best = k;
  return m.joints[v][best];
}

TEST(HumanoidMesh, TaperedLimbsAndShapedTorso) {
  for (const Family& f : kFamilies) {
    const Skeleton s = f.make();
    const HumanoidRig rig = analyse_humanoid(s);
    const SkinnedMesh m = make_humanoid_mesh(s);
    int parts = 0;
    const std::vector<int> comp = components(m, parts);
    auto part_of_joint = [&](int joint) {
      for (size_t v = 0; v < m.vertex_count(); ++v)
        if (dominant_joint(m, v) == joint && glm::compMax(m.weights[v]) > 0.99f) return comp[v];
      return -1;
    };
    // Mean distance to a bone's line of the part's vertices near a point of the bone.
    auto radius_at = [&](int part, glm::vec3 a, glm::vec3 b, float t) {
      const glm::vec3 axis = glm::normalize(b - a), c = glm::mix(a, b, t);
      const float band = 0.2f * glm::length(b - a);
      double sum = 0.0;
      int n = 0;
      for (size_t v = 0; v < m.vertex_count(); ++v) {
        const float along = glm::dot(m.positions[v] - c, axis);
        if (comp[v] != part || std::abs(along) > band) continue;
        sum += glm::length(m.positions[v] - c - axis * along);
        ++n;
      }
      EXPECT_GT(n, 0);
      return n ? static_cast<float>(sum / n) : 0.0f;
    };
    const HumanoidLimb& leg = rig.legs[0];
    const int leg_part = part_of_joint(leg.owners[leg.upper]);
    const glm::vec3 hip = leg.points[leg.upper], knee = leg.points[leg.middle],
                    ankle = leg.points[leg.lower];
    EXPECT_GT(radius_at(leg_part, hip, knee, 0.45f), 1.15f * radius_at(leg_part, knee, ankle, 0.6f))
        << f.name << " thigh vs shin";
    ASSERT_EQ(rig.arms.size(), 2u) << f.name;
    const HumanoidLimb& arm = rig.arms[0];
    const int arm_part = part_of_joint(arm.owners[arm.upper]);
    const glm::vec3 sh = arm.points[arm.upper], el = arm.points[arm.middle],
                    wr = arm.points[arm.lower];
    EXPECT_GT(radius_at(arm_part, sh, el, 0.5f), 1.1f * radius_at(arm_part, el, wr, 0.7f))
        << f.name << " upper arm vs forearm";
    // Torso sections: half extents along the lateral and facing axes at hips, waist and chest.
    const glm::vec3 middle = rig.spine_point(0.5f * rig.shoulder_height);
    size_t nearest = 0;
    for (size_t v = 1; v < m.vertex_count(); ++v)
      if (glm::length(m.positions[v] - middle) < glm::length(m.positions[nearest] - middle))
        nearest = v;
    auto section = [&](float tau) {
      const glm::vec3 c = rig.spine_point(tau * rig.shoulder_height);
      glm::vec2 ext(0.0f);
      for (size_t v = 0; v < m.vertex_count(); ++v) {
        const glm::vec3 d = m.positions[v] - c;
        if (comp[v] != comp[nearest] || std::abs(glm::dot(d, rig.up)) > 0.05f * rig.shoulder_height)
          continue;
        ext = glm::max(
            ext, glm::vec2(std::abs(glm::dot(d, rig.lateral)), std::abs(glm::dot(d, rig.forward))));
      }
      return ext;
    };
    const glm::vec2 hips = section(0.0f), waist = section(0.36f), chest = section(0.78f);
    EXPECT_GT(hips.x, 1.1f * waist.x) << f.name;
    EXPECT_GT(chest.x, 1.1f * waist.x) << f.name;
    EXPECT_GT(waist.x, 1.2f * waist.y) << f.name << " torso wider than deep";
    EXPECT_GT(chest.x, 1.2f * chest.y) << f.name;
    // The head is wider than the neck.
    const glm::vec3 head_centre = rig.crown - rig.up * (0.5f * rig.head_height);
    float head_half = 0.0f;
    for (size_t v = 0; v < m.vertex_count(); ++v)
      if (dominant_joint(m, v) == rig.head_joint &&
          glm::length(m.positions[v] - head_centre) < 0.2f * rig.stature)
        head_half =
            std::max(head_half, std::abs(glm::dot(m.positions[v] - head_centre, rig.lateral)));
    EXPECT_GT(head_half, 0.04f * rig.stature) << f.name;
    EXPECT_LT(head_half, 0.06f * rig.stature) << f.name;
  }
}

// Vertices of a limb close to its knee or elbow are skinned to that joint's neighbourhood in the
// chain (the joint, its parent and grandparent, its children).
TEST(HumanoidMesh, VerticesNearAJointFollowItsChain) {
  for (const Family& f : kFamilies) {
    const Skeleton s = f.make();
    const SkinnedMesh m = make_humanoid_mesh(s);
    const HumanoidRig rig = analyse_humanoid(s);
    const std::vector<glm::vec3> p = rest_positions(s);
    int parts = 0;
    const std::vector<int> comp = components(m, parts);
    for (const char* name : {f.knee, f.elbow}) {
      const int j = s.find(name);
      ASSERT_GE(j, 0) << f.name << " " << name;
      std::set<int> chain = {j, s.parents[j], s.parents[s.parents[j]]};
      for (int c = 0; c < s.joint_count(); ++c)
        if (s.parents[c] == j) chain.insert(c);
      int limb = -1;  // the part whose vertices are mostly bound to j
      for (size_t v = 0; v < m.vertex_count() && limb < 0; ++v)
        if (dominant_joint(m, v) == j && glm::compMax(m.weights[v]) > 0.99f) limb = comp[v];
      int near = 0;
      for (size_t v = 0; v < m.vertex_count(); ++v) {
        if (comp[v] != limb || glm::length(m.positions[v] - p[j]) > 0.05f * rig.stature) continue;
        float w = 0.0f;
        for (int k = 0; k < 4; ++k)
          if (chain.count(m.joints[v][k])) w += m.weights[v][k];
        EXPECT_GE(w, 0.99f) << f.name << " vertex " << v << " near " << name;
        ++near;
      }
      EXPECT_GE(near, 12) << f.name << " " << name;
    }
  }
}

// Hands (skin) and shoes exist where they should: beyond the wrists and in front of the ankles.
TEST(HumanoidMesh, HandsAndFeet) {
  const HumanoidMeshParams params;
  for (const Family& f : kFamilies) {
    const Skeleton s = f.make();
    const SkinnedMesh m = make_humanoid_mesh(s, params);
    const HumanoidRig rig = analyse_humanoid(s);
    for (const HumanoidLimb& arm : rig.arms) {
      const glm::vec3 wr = arm.points[arm.lower], tip = arm.points.back();
      const glm::vec3 dir = glm::normalize(tip - wr);
      float reach = 0.0f;
      for (size_t v = 0; v < m.vertex_count(); ++v)
        if (glm::vec3(m.colors[v]) == glm::vec3(params.skin_color) &&
            glm::length(m.positions[v] - wr) < 0.15f * rig.stature)
          reach = std::max(reach, glm::dot(m.positions[v] - wr, dir));
      EXPECT_GT(reach, 0.08f * rig.stature) << f.name << " hand";
    }
    for (const HumanoidLimb& leg : rig.legs) {
      const glm::vec3 ankle = leg.points[leg.lower];
      float front = 0.0f, back = 0.0f;
      for (size_t v = 0; v < m.vertex_count(); ++v) {
        if (glm::vec3(m.colors[v]) != glm::vec3(params.shoe_color) ||
            glm::length(m.positions[v] - ankle) > 0.2f * rig.stature)
          continue;
        glm::vec3 d = glm::normalize(leg.points.back() - ankle);
        front = std::max(front, glm::dot(m.positions[v] - ankle, d));
        back = std::min(back, glm::dot(m.positions[v] - ankle, d));
      }
      EXPECT_GT(front, 0.09f * rig.stature) << f.name << " toe";
      EXPECT_LT(back, -0.02f * rig.stature) << f.name << " heel";
    }
  }
}

// Linear-blend skinning on the CPU with the left knee bent 90 degrees: the shin (and shoe) turn
// rigidly with the shin bone, the thigh stays where it was.
TEST(HumanoidMesh, KneeBendMovesShinNotThigh) {
  for (const Family& f : kFamilies) {
    const Skeleton s = f.make();
    const SkinnedMesh m = make_humanoid_mesh(s);
    const HumanoidRig rig = analyse_humanoid(s);
    const int knee_joint = s.find(f.knee);
    const std::vector<glm::vec3> p = rest_positions(s);
    const HumanoidLimb& leg =
        p[knee_joint] == rig.legs[0].points[rig.legs[0].middle] ? rig.legs[0] : rig.legs[1];
    ASSERT_EQ(glm::length(p[knee_joint] - leg.points[leg.middle]), 0.0f) << f.name;
    const glm::quat bend = glm::angleAxis(1.5707963f, rig.lateral);
    std::vector<glm::quat> rotations(s.joint_count(), glm::quat(1, 0, 0, 0));
    rotations[knee_joint] = bend;
    std::vector<glm::mat4> world(s.joint_count()), skin(s.joint_count());
    forward_kinematics(s, rotations, s.offsets, glm::mat4(1.0f), world);
    skin_matrices(world, m.inverse_bind, skin);
    std::vector<glm::vec3> pos(m.vertex_count()), nrm(m.vertex_count());
    skin_vertices(m, skin, pos, nrm);
    const glm::vec3 hip = leg.points[leg.upper], knee = leg.points[leg.middle],
                    ankle = leg.points[leg.lower];
    // Within the limb's radius (shin at most 3.7 %, thigh 5.6 % of stature) of a part of a bone.
    auto near_bone = [&](glm::vec3 v, glm::vec3 a, glm::vec3 b, float t0, float t1, float r) {
      const float t = glm::dot(v - a, b - a) / glm::dot(b - a, b - a);
      const glm::vec3 radial = v - glm::mix(a, b, t);
      return t >= t0 && t <= t1 && glm::length(radial) < r * rig.stature;
    };
    int shin = 0, thigh = 0;
    for (size_t v = 0; v < m.vertex_count(); ++v) {
      const glm::vec3 rest = m.positions[v];
      if (near_bone(rest, knee, ankle, 0.3f, 0.85f, 0.045f)) {
        const glm::vec3 expected = knee + bend * (rest - knee);
        EXPECT_LT(glm::length(pos[v] - expected), 1e-3f * rig.stature)
            << f.name << " shin vertex " << v;
        EXPECT_GT(glm::dot(nrm[v], bend * m.normals[v]), 0.999f) << f.name << " shin normal " << v;
        ++shin;
      } else if (near_bone(rest, hip, knee, 0.1f, 0.7f, 0.07f)) {
        EXPECT_LT(glm::length(pos[v] - rest), 1e-5f * rig.stature)
            << f.name << " thigh vertex " << v;
        ++thigh;
      }
    }
    EXPECT_GE(shin, 24) << f.name;
    EXPECT_GE(thigh, 24) << f.name;
    // Across the knee the surface stays attached: no vertex moves further than the rigid shin.
    for (size_t v = 0; v < m.vertex_count(); ++v)
      EXPECT_LE(glm::length(pos[v] - m.positions[v]),
                1.5f * glm::length(m.positions[v] - knee) + 1e-4f * rig.stature)
          << f.name << " vertex " << v;
  }
}

TEST(HumanoidMesh, RingSegmentsScaleTheCount) {
  const Skeleton s = style100_skeleton();
  for (int r : {6, 8, 16}) {
    HumanoidMeshParams params;
    params.ring_segments = r;
    const SkinnedMesh m = make_humanoid_mesh(s, params);
    check_mesh(s, m, "ring_segments " + std::to_string(r));
    const size_t T = 2 * r, H = std::max(8, 2 * ((4 * r + 3) / 6));
    EXPECT_EQ(m.triangle_count(),
              24 * T + 8 * r + 2 * H * (r - 3) + 2 * (28 * r + 18 * r + 16 * r));
  }
}

TEST(HumanoidMesh, RejectsWhatIsNotAHumanoid) {
  SkeletonBuilder chain;
  chain.add("a", "", glm::vec3(0)).add("b", "a", glm::vec3(0, 1, 0)).end("b", glm::vec3(0, 1, 0));
  EXPECT_THROW(make_humanoid_mesh(chain.build()), InputError);
  HumanoidMeshParams bad;
  bad.ring_segments = 3;
  EXPECT_THROW(make_humanoid_mesh(cmu16_skeleton(), bad), std::invalid_argument);
  bad = {};
  bad.girth_scale = 0.0f;
  EXPECT_THROW(make_humanoid_mesh(cmu16_skeleton(), bad), std::invalid_argument);
}

// One real file of every family in the shared mocap folder.
TEST(HumanoidMesh, RealMocapSkeletons) {
  CROWDSYNTH_REQUIRE_MOCAP(mocap);
  std::set<std::filesystem::path> folders;
  for (const auto& file : test::mocap_bvh_files()) {
    if (!folders.insert(file.parent_path()).second) continue;
    const Skeleton s = skeleton_from_bvh(load_bvh(file));
    const SkinnedMesh m = make_humanoid_mesh(s);
    check_mesh(s, m, file.filename().string());
    EXPECT_EQ(m.triangle_count(), 2448u) << file;
  }
  EXPECT_GE(folders.size(), 6u);
}

}  // namespace
}  // namespace crowdsynth

namespace crowdsynth {
namespace {

// Colour alpha marks the tint regions the renderer recolours per character: shirt 1,
// trousers 0.5, everything else (skin, hair, shoes) 0.
TEST(HumanoidMesh, TintRegionsInColourAlpha) {
  const HumanoidMeshParams params;
  const SkinnedMesh m = make_humanoid_mesh(kFamilies[0].make(), params);
  int shirt = 0, trousers = 0, other = 0;
  for (const glm::vec4& c : m.colors) {
    const glm::vec3 rgb(c);
    if (rgb == glm::vec3(params.shirt_color)) {
      EXPECT_EQ(c.a, 1.0f);
      ++shirt;
    } else if (rgb == glm::vec3(params.trouser_color)) {
      EXPECT_EQ(c.a, 0.5f);
      ++trousers;
    } else {
      EXPECT_EQ(c.a, 0.0f);
      ++other;
    }
  }
  EXPECT_GT(shirt, 100);
  EXPECT_GT(trousers, 100);
  EXPECT_GT(other, 100);
}

}  // namespace
}  // namespace crowdsynth
