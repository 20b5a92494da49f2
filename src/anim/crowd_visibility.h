#pragma once
// Which characters are drawn, and at which level of detail: the CPU twin of the culling pass
// (shaders/anim_cull.comp). A character is a sphere of `radius` around its bounding centre (the
// pelvis); it is culled when the sphere is entirely outside one frustum plane. Its level follows
// its height on screen, character_height * pixels_per_metre / distance: level 0 from lod0_px
// up, level 1 from lod1_px up, level 2 below.
#include <array>

#include <glm/glm.hpp>

namespace crowdsynth {

struct VisibilityRule {
  std::array<glm::vec4, 6> planes{};  // xyz unit inward normal, w offset
  glm::vec3 camera{0.0f};
  float pixels_per_metre = 1.0f;      // at 1 m distance: |P[1][1]| * viewport height / 2
  float lod0_px = 160.0f;             // about 1/4.5 of a 720-line frame: full mesh
  float lod1_px = 60.0f;              // below this the 3.5 % mesh
  float character_height = 1.8f;      // metres
  float radius = 1.2f;                // metres around the pelvis: head, feet and swinging arms
};

// Frustum planes of a Vulkan clip-space matrix (0 <= z <= w), normalized.
std::array<glm::vec4, 6> frustum_planes(const glm::mat4& view_proj);
// The rule for a camera: view_proj, its position, its projection and the viewport height.
VisibilityRule visibility_rule(const glm::mat4& view_proj, const glm::vec3& camera, const glm::mat4& projection,
                               float viewport_height);

struct Visibility {
  int lod = -1;            // -1 culled, else 0, 1, 2
  float margin = 0.0f;     // distance (px or m) to the nearest decision boundary (for tests)
};
Visibility classify_character(const VisibilityRule& rule, const glm::vec3& centre);

}  // namespace crowdsynth
