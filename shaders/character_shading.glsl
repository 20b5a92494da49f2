// Shading of a character fragment (lit albedo, rim, fog, tonemap), shared by character.frag
// (vertex colours) and character_textured.frag (CHARACTER_TEXTURED: albedo x the base-colour
// texture of set 1, shaders/shared/render_layout.h).
#include "shared/render_layout.h"

layout(set = 0, binding = kBindingFrameUniforms) uniform FrameBlock { FrameUniforms frame; };

#include "lighting.glsl"

layout(location = 0) in vec3 in_world_pos;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec3 in_albedo;
layout(location = 0) out vec4 out_color;
#ifdef CHARACTER_TEXTURED
layout(set = 1, binding = kBindingBaseColor) uniform sampler2D base_color;
layout(location = 3) in vec2 in_uv;
#endif

void main() {
  vec3 n = normalize(in_normal);
  vec3 albedo = in_albedo;
#ifdef CHARACTER_TEXTURED
  albedo *= texture(base_color, in_uv).rgb;  // sRGB texture: sampled as linear
#endif
  vec3 c = shade(albedo, n, in_world_pos, sun_visibility(in_world_pos, n));
  // A faint rim term separates figures from the ground at grazing view angles.
  vec3 v = normalize(frame.camera_position.xyz - in_world_pos);
  c += 0.08 * pow(1.0 - max(dot(n, v), 0.0), 3.0) * frame.sky_color.rgb;
  out_color = vec4(tonemap(apply_fog(c, in_world_pos)), 1.0);
}
