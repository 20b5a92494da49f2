#version 460
#extension GL_GOOGLE_include_directive : require
// Ground with an anti-aliased metre grid (line width from screen-space derivatives), lit like
// the characters and fogged with distance. kShadowed 0 (lighting.glsl): the cells beyond the
// shadow distance (ground.vert), where the sun's visibility is 1 without looking the map up.
#include "shared/render_layout.h"

layout(set = 0, binding = kBindingFrameUniforms) uniform FrameBlock { FrameUniforms frame; };

#include "lighting.glsl"

layout(location = 0) out vec4 out_color;

float grid_line(vec2 p, float spacing, float width) {
  vec2 q = p / spacing;
  vec2 d = abs(fract(q - 0.5) - 0.5) * spacing;   // distance to the nearest line, metres
  vec2 aa = fwidth(p) * 0.75;
  vec2 line = 1.0 - smoothstep(vec2(width * 0.5), vec2(width * 0.5) + aa, d);
  // Fade lines out where they get thinner than a pixel to avoid moire in the distance.
  vec2 fade = clamp(1.0 - fwidth(q) * 2.0, 0.0, 1.0);
  return max(line.x * fade.x, line.y * fade.y);
}

// The ground's point under this pixel: its view ray (from the pixel's centre, gl_FragCoord)
// through y = 0. Not the interpolated position: that depends on the triangles the ground is cut
// into (ground.vert's cells move with the camera and the crowd), this only on the pixel.
vec3 pixel_ground_point() {
  const vec2 ndc = 2.0 * gl_FragCoord.xy / frame.viewport.xy - 1.0;
  const vec4 far = frame.inverse_view_proj * vec4(ndc, 1.0, 1.0);
  const vec3 o = frame.camera_position.xyz, dir = far.xyz / far.w - o;
  return o + dir * (-o.y / dir.y);
}

void main() {
  const vec3 world = pixel_ground_point();
  vec2 p = world.xz;
  float minor = grid_line(p, frame.ground_params.x, frame.ground_params.y);
  float major = grid_line(p, frame.ground_params.x * 10.0, frame.ground_params.y * 2.0);
  vec3 albedo = frame.ground_color.rgb;
  albedo = mix(albedo, albedo * 0.62, minor * 0.6);
  albedo = mix(albedo, albedo * 0.45, major * 0.8);
  const float sun = kShadowed != 0 ? sun_visibility(world, vec3(0.0, 1.0, 0.0)) : 1.0;
  vec3 c = shade(albedo, vec3(0.0, 1.0, 0.0), world, sun);
  out_color = vec4(tonemap(apply_fog(c, world)), 1.0);
}
