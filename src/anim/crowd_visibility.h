#pragma once
// Which characters are drawn, and at which level of detail: the CPU twin of the culling pass
// (shaders/anim_cull.comp). A character is a sphere of `radius` around its bounding centre (the
// pelvis); it is culled when the sphere is entirely outside one frustum plane. Its level follows
// its height on screen, character_height * pixels_per_metre / distance: level 0 from lod0_px
// up, level 1 from lod1_px up, level 2 from lod2_px up, level 3 below.
#include <array>

#include <glm/glm.hpp>

namespace crowdsynth {

struct VisibilityRule {
  std::array<glm::vec4, 6> planes{};  // xyz unit inward normal, w offset
  glm::vec3 camera{0.0f};
  float pixels_per_metre = 1.0f;      // at 1 m distance: |P[1][1]| * viewport height / 2
  float lod0_px = 160.0f;             // about 1/4.5 of a 720-line frame: full mesh
  float lod1_px = 60.0f;              // below this the 3.5 % mesh
  // Below this the 1.5 % mesh (36 triangles of the humanoid): at 50 px it visibly thins an arm,
  // at 24 px (a figure 230 m from a 40 degree 720-line camera is 8 px) it reads as a walker.
  float lod2_px = 24.0f;
  float character_height = 1.8f;      // metres
  float radius = 1.2f;                // metres around the pelvis: head, feet and swinging arms
};

// Frustum planes of a Vulkan clip-space matrix (0 <= z <= w), normalized.
std::array<glm::vec4, 6> frustum_planes(const glm::mat4& view_proj);
// The rule for a camera: view_proj, its position, its projection and the viewport height.
VisibilityRule visibility_rule(const glm::mat4& view_proj, const glm::vec3& camera, const glm::mat4& projection,
                               float viewport_height);

// The sun's shadow casters for the view's `rule`: the shadow map's box `planes`, each character
// one level coarser than the view draws it (a shadow is a blurred silhouette on the ground, and
// the shadow pass costs as much per triangle as the main one): level 0 figures cast with level
// 1, level 1 with 2, the rest with 3. Used by the GPU's second cull and its CPU twin.
VisibilityRule shadow_caster_rule(const VisibilityRule& rule, const std::array<glm::vec4, 6>& planes);

struct Visibility {
  int lod = -1;            // -1 culled, else 0, 1, 2, 3
  float margin = 0.0f;     // distance (px or m) to the nearest decision boundary (for tests)
};
Visibility classify_character(const VisibilityRule& rule, const glm::vec3& centre);

}  // namespace crowdsynth
