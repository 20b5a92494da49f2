#version 460
#extension GL_GOOGLE_include_directive : require
// The contact disc's darkening, as the share of the ground's colour that is left (written to the
// colour target's alpha, see contact_shadow.vert): the darkening falls off smoothly from the
// centre (an ambient-occlusion blob), scaled by frame.shadow_params.w and faded with the fog like
// the ground beneath it.
#include "shared/render_layout.h"

layout(set = 0, binding = kBindingFrameUniforms) uniform FrameBlock { FrameUniforms frame; };

layout(location = 0) in vec2 in_local;
layout(location = 1) in vec3 in_world_pos;
layout(location = 0) out vec4 out_color;

void main() {
  const float r2 = dot(in_local, in_local);
  if (r2 >= 1.0) discard;
  const float falloff = (1.0 - r2) * (1.0 - r2);
  const float d = length(in_world_pos - frame.camera_position.xyz);
  const float fog = exp(-frame.fog_color.a * frame.fog_color.a * d * d);
  out_color = vec4(0.0, 0.0, 0.0, 1.0 - frame.shadow_params.w * falloff * fog);
}
