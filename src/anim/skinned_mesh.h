#pragma once
// A linear-blend-skinned triangle mesh bound to a Skeleton: the character geometry drawn by the
// renderer (vertex pulling from SSBOs laid out as in shaders/shared/render_layout.h).
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "anim/skeleton.h"

namespace crowdsynth {

struct SkinnedMesh {
  std::vector<glm::vec3> positions;    // bind pose, metres, character space (Y up)
  std::vector<glm::vec3> normals;      // unit length
  std::vector<glm::u16vec4> joints;    // 4 skeleton joint indices per vertex
  std::vector<glm::vec4> weights;      // sum to 1, non-negative, unused slots 0
  std::vector<glm::vec4> colors;       // linear RGB albedo per vertex; alpha = tint region:
                                       // 1 upper clothing, 0.5 lower clothing, 0 untinted
  std::vector<glm::vec2> uvs;          // base-colour texture coordinates (glTF convention: v
                                       // down); empty when the mesh is not textured
  std::vector<uint32_t> indices;       // triangle list, counter-clockwise front faces
  std::vector<glm::mat4> inverse_bind; // one per skeleton joint: inverse of its bind world matrix

  size_t vertex_count() const { return positions.size(); }
  size_t triangle_count() const { return indices.size() / 3; }
  // Throws std::invalid_argument if arrays disagree (uvs may be empty), indices or joints are out of range, or
  // weights do not sum to 1 within 1e-4.
  void validate(int joint_count) const;
};

}  // namespace crowdsynth
