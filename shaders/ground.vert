#version 460
#extension GL_GOOGLE_include_directive : require
// Ground plane y = 0: the quad of half extent ground_params.z about the origin, generated from
// gl_VertexIndex (no buffers) as a 3 x 3 grid of cells split at the camera's x and z plus and
// minus the shadow distance (shadow_params.y; 0 with shadows off), within the ground the casters'
// shadows can reach (shadow_receivers) and clamped to the quad. Vertices 0-5 are the centre cell,
// the only one within the shadow distance and a shadow's reach, which the shadowed ground
// pipeline draws; vertices 6-53 are the other eight, where no shadow falls and the sun's
// visibility is exactly 1 (lighting.glsl: sun_visibility),
// drawn by the pipeline without the shadow lookups (ground.frag, kShadowed = 0). On lavapipe, which
// runs both sides of a branch, that is what skips the lookups there; the image is the same (the
// fragments take their ground point from the pixel, not from these triangles). The cells share
// their corners exactly (no T-junctions), so no pixel is drawn twice or missed.
#include "shared/render_layout.h"

layout(set = 0, binding = kBindingFrameUniforms) uniform FrameBlock { FrameUniforms frame; };

void main() {
  const float e = frame.ground_params.z;
  const float d = frame.shadow_params.z > 0.0 ? frame.shadow_params.y : 0.0;
  const vec2 cam = frame.camera_position.xz;
  // Cell edges per axis: -e, the near square's two sides (within the receivers, clamped to the
  // quad; an empty centre cell where they miss the square), e.
  const vec2 lo = clamp(max(cam - d, frame.shadow_receivers.xy), vec2(-e), vec2(e));
  const vec2 hi = max(clamp(min(cam + d, frame.shadow_receivers.zw), vec2(-e), vec2(e)), lo);
  const float xs[4] = float[](-e, lo.x, hi.x, e);
  const float zs[4] = float[](-e, lo.y, hi.y, e);
  // Cells in draw order: the centre (1, 1) first, then the ring.
  const ivec2 cells[9] = ivec2[](ivec2(1, 1), ivec2(0, 0), ivec2(1, 0), ivec2(2, 0), ivec2(0, 1), ivec2(2, 1),
                                 ivec2(0, 2), ivec2(1, 2), ivec2(2, 2));
  const ivec2 corners[6] = ivec2[](ivec2(0, 0), ivec2(0, 1), ivec2(1, 1), ivec2(0, 0), ivec2(1, 1), ivec2(1, 0));
  const ivec2 k = cells[gl_VertexIndex / 6] + corners[gl_VertexIndex % 6];
  const vec3 world = vec3(xs[k.x], 0.0, zs[k.y]);
  gl_Position = frame.view_proj * vec4(world, 1.0);
}
