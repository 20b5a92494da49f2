// Shared lighting for characters and ground: Lambert sun (shadowed by the sun's shadow map) +
// hemispheric ambient + fog. Included by fragment shaders after FrameBlock.
layout(set = 0, binding = kBindingShadowMap) uniform sampler2DShadow sun_shadow_map;

#include "tonemap.glsl"

// 0: nothing the pipeline draws is within the shadow distance of the camera (the sun's
// visibility is exactly 1 there), so the shadow map is not looked up. A constant, not a branch:
// lavapipe runs both sides of a branch. Constant id 8 in whichever stage includes this file.
layout(constant_id = 8) const int kShadowed = 1;

// How much sun reaches world_pos (0..1): the shadow map looked up with a normal offset (about
// one texel, up to three at grazing angles, against acne on curved characters), filtered over
// 3x3 texels with bilinear weights at the edges (the 16 nearest texels' comparisons, fetched as
// four 2x2 gathers: smooth on any driver, whether or not it filters depth formats linearly, and a
// quarter of the texture operations of 16 single taps), faded out towards shadow_params.y so the
// map's edge never shows.
float sun_visibility(vec3 world_pos, vec3 n) {
  if (frame.shadow_params.z <= 0.0) return 1.0;
  // Past shadow_params.y the fade below gives exactly 1: no lookups there (the far ground). A GPU
  // skips a branch its pixels agree on; lavapipe runs both sides under a mask, so there this
  // saves nothing (measured: a never-taken branch around the lookups cost what the lookups cost).
  const float d = length(world_pos - frame.camera_position.xyz);
  if (d >= frame.shadow_params.y) return 1.0;
  const vec3 l = normalize(frame.sun_direction.xyz);
  const float ndl = clamp(dot(n, l), 0.0, 1.0);
  const vec3 p = world_pos + n * frame.shadow_params.x * (1.0 + 2.0 * (1.0 - ndl));
  const vec4 clip = frame.light_view_proj * vec4(p, 1.0);
  const vec3 s = clip.xyz / clip.w;
  const float size = float(textureSize(sun_shadow_map, 0).x);
  const vec2 t = (s.xy * 0.5 + 0.5) * size - 0.5;
  const vec2 base = floor(t), f = t - base;
  const float z = min(s.z, 1.0);
  // Texels base-1 .. base+2 per axis with weights (1 - f, 1, 1, f). A gather at the texel corner
  // base + 2k returns the comparisons of texels base-1+2k (x: .w/.x, y: .w/.z) and base+2k
  // (.z/.y, .x/.y): components x = (i0, j1), y = (i1, j1), z = (i1, j0), w = (i0, j0).
  const vec4 g00 = textureGather(sun_shadow_map, base / size, z);
  const vec4 g10 = textureGather(sun_shadow_map, (base + vec2(2.0, 0.0)) / size, z);
  const vec4 g01 = textureGather(sun_shadow_map, (base + vec2(0.0, 2.0)) / size, z);
  const vec4 g11 = textureGather(sun_shadow_map, (base + vec2(2.0, 2.0)) / size, z);
  const float wx0 = 1.0 - f.x, wx3 = f.x, wy0 = 1.0 - f.y, wy3 = f.y;
  // The shadowed texels' weights (1 - comparison): exactly 0 where every texel is lit, so that the
  // visibility there is exactly 1, as where the map is not looked up (ground.vert's cells).
  // Rows j = 0 (weight wy0), 1 and 2 (weight 1), 3 (wy3); columns likewise.
  const vec4 s00 = 1.0 - g00, s10 = 1.0 - g10, s01 = 1.0 - g01, s11 = 1.0 - g11;
  const float row0 = wx0 * s00.w + s00.z + s10.w + wx3 * s10.z;
  const float row1 = wx0 * s00.x + s00.y + s10.x + wx3 * s10.y;
  const float row2 = wx0 * s01.w + s01.z + s11.w + wx3 * s11.z;
  const float row3 = wx0 * s01.x + s01.y + s11.x + wx3 * s11.y;
  const float shadowed = (wy0 * row0 + row1 + row2 + wy3 * row3) / 9.0;
  const float fade = smoothstep(0.8 * frame.shadow_params.y, frame.shadow_params.y, d);
  return 1.0 - (1.0 - fade) * frame.shadow_params.z * shadowed;
}

vec3 shade(vec3 albedo, vec3 n, vec3 world_pos, float sun_visibility) {
  vec3 l = normalize(frame.sun_direction.xyz);
  float ndl = max(dot(n, l), 0.0);
  float hemi = 0.5 + 0.5 * n.y;
  vec3 ambient = mix(frame.ground_bounce.rgb, frame.sky_color.rgb, hemi);
  precise vec3 lit = albedo * (ambient + frame.sun_color.rgb * ndl * sun_visibility);  // as character_light
  return lit;
}

// How much of a surface's colour is left at world_pos through the fog (1 at the camera).
float fog_factor(vec3 world_pos) {
  float d = length(world_pos - frame.camera_position.xyz);
  return clamp(exp(-frame.fog_color.a * frame.fog_color.a * d * d), 0.0, 1.0);
}

vec3 apply_fog(vec3 color, vec3 world_pos) {
  return mix(frame.fog_color.rgb, color, fog_factor(world_pos));
}

// A character's colour at world_pos with unit normal n, split as albedo * light + add so that the
// albedo (a texture) can come in after interpolation: light is the sun (through its shadow) and
// the hemispheric sky, add a faint rim that separates figures from the ground at grazing view
// angles; both through the fog. The per-pixel shading (character_shading.glsl) and the
// vertex-lit levels of detail (character_gpu.vert, kVertexLit) use it alike.
void character_light(vec3 n, vec3 world_pos, out vec3 light, out vec3 add) {
  const vec3 l = normalize(frame.sun_direction.xyz);
  const float ndl = max(dot(n, l), 0.0);
  const vec3 ambient = mix(frame.ground_bounce.rgb, frame.sky_color.rgb, 0.5 + 0.5 * n.y);
  const vec3 v = normalize(frame.camera_position.xyz - world_pos);
  const vec3 rim = 0.08 * pow(1.0 - max(dot(n, v), 0.0), 3.0) * frame.sky_color.rgb;
  const float f = fog_factor(world_pos);
  // precise: the same bits whether the visibility is a constant 1 (kShadowed 0) or the lookups'
  // 1 beyond the shadow distance (no multiply-add contracted differently in the two).
  const float sun = kShadowed != 0 ? sun_visibility(world_pos, n) : 1.0;
  precise vec3 lit = f * (ambient + frame.sun_color.rgb * ndl * sun);
  light = lit;
  add = f * rim + (1.0 - f) * frame.fog_color.rgb;
}
