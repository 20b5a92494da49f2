#include "anim/sole_points.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace crowdsynth {
namespace {

// A vertex belongs to the sole when the foot and toe joints carry at least this share of its
// weight: the procedural shoe is weighted to them alone (share 1), the ankle rings of the leg
// blend with the tibia (share < 0.5 above the shoe).
constexpr float kSoleWeightShare = 0.5f;

int find_joint(const Skeleton& s, const char* name) {
  for (int j = 0; j < s.joint_count(); ++j)
    if (s.names[j] == name) return j;
  return -1;
}

glm::vec3 apply(const gpu::SkinMatrix& m, const glm::vec4& p) {
  return {glm::dot(m.rows[0], p), glm::dot(m.rows[1], p), glm::dot(m.rows[2], p)};
}

}  // namespace

SolePoints make_sole_points(const SkinnedMesh& mesh, const Skeleton& skeleton) {
  SolePoints out;
  const char* feet[2] = {"lfoot", "rfoot"};
  const char* toes[2] = {"ltoes", "rtoes"};
  for (int f = 0; f < 2; ++f) {
    const int foot = find_joint(skeleton, feet[f]);
    if (foot < 0) throw std::invalid_argument(std::string("sole points: the skeleton has no joint \"") + feet[f] + "\"");
    const int toe = find_joint(skeleton, toes[f]);
    out.foot_joint[f] = foot;
    // Bind positions of the joints: the translation of inverse(inverse bind).
    const glm::vec3 ankle = glm::vec3(glm::inverse(mesh.inverse_bind[size_t(foot)])[3]);
    const glm::vec3 ball = toe >= 0 ? glm::vec3(glm::inverse(mesh.inverse_bind[size_t(toe)])[3]) : ankle;
    for (size_t v = 0; v < mesh.vertex_count(); ++v) {
      float share = 0.0f;
      for (int k = 0; k < 4; ++k) {
        const int j = mesh.joints[v][k];
        if (j == foot || (toe >= 0 && j == toe)) share += mesh.weights[v][k];
      }
      if (share < kSoleWeightShare || mesh.positions[v].y > ankle.y) continue;
      out.position[f].push_back(mesh.positions[v]);
      out.joints[f].push_back(mesh.joints[v]);
      out.weights[f].push_back(mesh.weights[v]);
    }
    if (out.position[f].empty())
      throw std::invalid_argument(std::string("sole points: no mesh vertex below the ankle moves with \"") + feet[f] + "\"");
    // Forward along the foot (horizontal part of ankle -> ball; the rest pose of a foot without
    // a distinct toe joint points it along the mean of its vertices).
    glm::vec3 d = ball - ankle;
    if (glm::length(glm::vec2(d.x, d.z)) < 1e-4f) {
      d = glm::vec3(0.0f);
      for (const glm::vec3& p : out.position[f]) d += p - ankle;
    }
    glm::vec3 fwd(d.x, 0.0f, d.z);
    fwd = glm::length(fwd) > 0.0f ? glm::normalize(fwd) : glm::vec3(0, 0, 1);
    out.bind_foot_direction[f] = glm::length(d) > 0.0f ? glm::normalize(d) : fwd;
    // Toe point: vertices in front of the ball, else the front quarter of the subset.
    std::vector<float> along;
    for (const glm::vec3& p : out.position[f]) along.push_back(glm::dot(p - ankle, fwd));
    float cut = glm::dot(ball - ankle, fwd);
    const float front = *std::max_element(along.begin(), along.end());
    if (toe < 0 || cut >= front) {
      std::vector<float> sorted = along;
      std::sort(sorted.begin(), sorted.end());
      cut = sorted[sorted.size() * 3 / 4];
    }
    for (float a : along) out.is_toe[f].push_back(a >= cut ? 1 : 0);
  }
  return out;
}

void skin_sole_points(const SolePoints& soles, std::span<const gpu::SkinMatrix> skin, SoleSample& out) {
  for (int f = 0; f < 2; ++f) {
    float lowest = INFINITY;
    glm::vec3 toe(0.0f);
    int toes = 0;
    const size_t n = soles.position[f].size();
    for (size_t v = 0; v < n; ++v) {
      const glm::vec4 p(soles.position[f][v], 1.0f);
      const glm::u16vec4 j = soles.joints[f][v];
      const glm::vec4 w = soles.weights[f][v];
      glm::vec3 q(0.0f);
      for (int k = 0; k < 4; ++k)
        if (w[k] > 0.0f) q += w[k] * apply(skin[j[k]], p);
      lowest = std::min(lowest, q.y);
      if (soles.is_toe[f][v]) {
        toe += q;
        ++toes;
      }
    }
    out.lowest[f] = lowest;
    out.toe[f] = toes ? toe / float(toes) : glm::vec3(0.0f);
    // The foot's bind direction under its own skin matrix (linear part): its pitch now, less its
    // pitch in the bind pose.
    const gpu::SkinMatrix& m = skin[size_t(soles.foot_joint[f])];
    const glm::vec4 b(soles.bind_foot_direction[f], 0.0f);
    const glm::vec3 d = apply(m, b);
    const float len = glm::length(d);
    const float now = len > 0.0f ? std::asin(std::clamp(d.y / len, -1.0f, 1.0f)) : 0.0f;
    const float bind = std::asin(std::clamp(b.y, -1.0f, 1.0f));
    out.pitch_deg[f] = float((now - bind) * 180.0 / std::numbers::pi);
  }
}

}  // namespace crowdsynth
