// Shading of a character fragment (lit albedo, rim, fog, tonemap), shared by character.frag
// (vertex colours) and character_textured.frag (CHARACTER_TEXTURED: albedo x the base-colour
// texture of set 1, shaders/shared/render_layout.h), and with CHARACTER_VERTEX_LIT by their
// vertex-lit twins for the small levels of detail (character_gpu.vert lit the vertices: only the
// albedo and the tone curve are left per pixel).
#include "shared/render_layout.h"

layout(set = 0, binding = kBindingFrameUniforms) uniform FrameBlock { FrameUniforms frame; };

#ifndef CHARACTER_VERTEX_LIT
#include "lighting.glsl"
#else
#include "tonemap.glsl"  // (lighting.glsl declares the shadow map, which these fragments do not read)
#endif

layout(location = 0) in vec3 in_world_pos;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec3 in_albedo;
layout(location = 0) out vec4 out_color;
#ifdef CHARACTER_TEXTURED
layout(set = 1, binding = kBindingBaseColor) uniform sampler2D base_color;
layout(location = 3) in vec2 in_uv;
#endif
#ifdef CHARACTER_VERTEX_LIT
layout(location = 4) in vec3 in_light;
layout(location = 5) in vec3 in_add;
#endif

void main() {
  vec3 albedo = in_albedo;
#ifdef CHARACTER_TEXTURED
  albedo *= texture(base_color, in_uv).rgb;  // sRGB texture: sampled as linear
#endif
#ifdef CHARACTER_VERTEX_LIT
  const vec3 light = in_light, add = in_add;
#else
  vec3 light, add;
  character_light(normalize(in_normal), in_world_pos, light, add);
#endif
  out_color = vec4(tonemap(albedo * light + add), 1.0);
}
