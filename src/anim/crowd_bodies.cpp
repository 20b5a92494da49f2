#include "anim/crowd_bodies.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <glm/gtc/matrix_transform.hpp>

#include "anim/crowd_animation.h"
#include "anim/forward_kinematics.h"
#include "anim/retarget.h"

namespace crowdsynth {

void CrowdBodies::validate(const Skeleton& canonical, size_t count) const {
  if (types.empty()) throw std::invalid_argument("crowd bodies: no body types");
  for (size_t t = 0; t < types.size(); ++t) {
    const BodyType& b = types[t];
    if (b.skeleton.parents != canonical.parents)
      throw std::invalid_argument("crowd bodies: type " + std::to_string(t) +
                                  " is not on the canonical skeleton");
    if (b.inverse_bind.size() != canonical.parents.size())
      throw std::invalid_argument("crowd bodies: type " + std::to_string(t) + " has " +
                                  std::to_string(b.inverse_bind.size()) +
                                  " inverse bind matrices for " +
                                  std::to_string(canonical.parents.size()) + " joints");
    if (!std::isfinite(b.root_height_scale) || !std::isfinite(b.root_height_offset) ||
        !(b.root_height_scale > 0.0f))
      throw std::invalid_argument("crowd bodies: type " + std::to_string(t) +
                                  " has a bad root height map");
    for (const glm::vec2& h : b.heel)
      if (!std::isfinite(h.x) || !std::isfinite(h.y) || h.x > 0.0f)
        throw std::invalid_argument("crowd bodies: type " + std::to_string(t) +
                                    " has a heel that is not finite or above its ankle");
    for (const glm::vec2& p : b.toe)
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || p.x > 0.0f)
        throw std::invalid_argument("crowd bodies: type " + std::to_string(t) +
                                    " has a toe that is not finite or above its ball");
  }
  if (characters.size() != count)
    throw std::invalid_argument("crowd bodies: " + std::to_string(characters.size()) +
                                " bodies for " + std::to_string(count) + " characters");
  for (size_t c = 0; c < characters.size(); ++c) {
    const CharacterBody& b = characters[c];
    if (b.type >= types.size() || !(b.height_scale > 0.0f) || !(b.width_scale > 0.0f) ||
        !std::isfinite(b.height_scale) || !std::isfinite(b.width_scale))
      throw std::invalid_argument("crowd bodies: character " + std::to_string(c) +
                                  " has a bad type or scale");
  }
}

CrowdBodies uniform_bodies(const Skeleton& canonical, std::span<const glm::mat4> inverse_bind,
                           size_t count) {
  CrowdBodies out;
  out.types.push_back(
      {canonical, std::vector<glm::mat4>(inverse_bind.begin(), inverse_bind.end()), 1.0f, 0.0f});
  out.characters.assign(count, CharacterBody{});
  return out;
}

BodyType mesh_body_type(const Skeleton& canonical, const SkinnedMesh& mesh) {
  BodyType t{canonical, mesh.inverse_bind, 1.0f, 0.0f};
  const std::vector<glm::mat3> identity(size_t(canonical.joint_count()), glm::mat3(1.0f));
  const SoleEnds soles = fit_sole_points(canonical, rest_positions(canonical), identity, mesh);
  t.heel = soles.heel;
  t.toe = soles.toe;
  return t;
}

CrowdBodies uniform_bodies(BodyType type, size_t count) {
  CrowdBodies out;
  out.types.push_back(std::move(type));
  out.characters.assign(count, CharacterBody{});
  return out;
}

glm::mat4 body_scale_matrix(const CharacterControl& control, const CharacterBody& body) {
  if (body.height_scale == 1.0f && body.width_scale == 1.0f) return glm::mat4(1.0f);
  const float h = body.height_scale, w = body.width_scale;
  const float cs = std::cos(control.heading), sn = std::sin(control.heading);
  // rotateY(heading) maps the heading frame's lateral axis (1,0,0) to (cos, 0, -sin) and its
  // forward axis (0,0,1) to (sin, 0, cos); M = h I + h (w - 1) lateral lateral^T on x/z.
  const glm::vec3 lateral(cs, 0.0f, -sn);
  glm::mat4 m(h);
  m[3][3] = 1.0f;
  for (int col = 0; col < 3; ++col)
    for (int row = 0; row < 3; ++row) m[col][row] += h * (w - 1.0f) * lateral[row] * lateral[col];
  const glm::vec3 g(control.position.x, 0.0f, control.position.y);
  return glm::translate(glm::mat4(1.0f), g) * m * glm::translate(glm::mat4(1.0f), -g);
}

glm::vec2 body_unscaled_ground(const CharacterControl& control, const CharacterBody& body, glm::vec2 world) {
  if (body.height_scale == 1.0f && body.width_scale == 1.0f) return world;
  // M = h (I + (w - 1) l l^T) on x/z (l the unit lateral axis): M^-1 = (I + (1 / w - 1) l l^T) / h.
  const float h = body.height_scale, w = body.width_scale;
  const glm::vec2 lateral(std::cos(control.heading), -std::sin(control.heading));
  const glm::vec2 d = world - control.position;
  return control.position + (d + (1.0f / w - 1.0f) * glm::dot(lateral, d) * lateral) / h;
}

}  // namespace crowdsynth
