// Shared lighting for characters and ground: Lambert sun (shadowed by the sun's shadow map) +
// hemispheric ambient + fog. Included by fragment shaders after FrameBlock.
layout(set = 0, binding = kBindingShadowMap) uniform sampler2DShadow sun_shadow_map;

// How much sun reaches world_pos (0..1): the shadow map looked up with a normal offset (about
// one texel, up to three at grazing angles, against acne on curved characters), filtered over
// 3x3 texels with bilinear weights at the edges (16 nearest-texel comparisons: smooth on any
// driver, whether or not it filters depth formats linearly), faded out towards shadow_params.y
// so the map's edge never shows.
float sun_visibility(vec3 world_pos, vec3 n) {
  if (frame.shadow_params.z <= 0.0) return 1.0;
  const vec3 l = normalize(frame.sun_direction.xyz);
  const float ndl = clamp(dot(n, l), 0.0, 1.0);
  const vec3 p = world_pos + n * frame.shadow_params.x * (1.0 + 2.0 * (1.0 - ndl));
  const vec4 clip = frame.light_view_proj * vec4(p, 1.0);
  const vec3 s = clip.xyz / clip.w;
  const float size = float(textureSize(sun_shadow_map, 0).x);
  const vec2 t = (s.xy * 0.5 + 0.5) * size - 0.5;
  const vec2 base = floor(t), f = t - base;
  const float z = min(s.z, 1.0);
  float lit = 0.0;
  for (int j = 0; j < 4; ++j) {
    const float wy = j == 0 ? 1.0 - f.y : (j == 3 ? f.y : 1.0);
    for (int i = 0; i < 4; ++i) {
      const float wx = i == 0 ? 1.0 - f.x : (i == 3 ? f.x : 1.0);
      lit += wx * wy * texture(sun_shadow_map, vec3((base + vec2(i - 1, j - 1) + 0.5) / size, z));
    }
  }
  lit /= 9.0;
  const float d = length(world_pos - frame.camera_position.xyz);
  const float fade = smoothstep(0.8 * frame.shadow_params.y, frame.shadow_params.y, d);
  return mix(1.0 - frame.shadow_params.z * (1.0 - lit), 1.0, fade);
}

vec3 shade(vec3 albedo, vec3 n, vec3 world_pos, float sun_visibility) {
  vec3 l = normalize(frame.sun_direction.xyz);
  float ndl = max(dot(n, l), 0.0);
  float hemi = 0.5 + 0.5 * n.y;
  vec3 ambient = mix(frame.ground_bounce.rgb, frame.sky_color.rgb, hemi);
  return albedo * (ambient + frame.sun_color.rgb * ndl * sun_visibility);
}

vec3 apply_fog(vec3 color, vec3 world_pos) {
  float d = length(world_pos - frame.camera_position.xyz);
  float f = exp(-frame.fog_color.a * frame.fog_color.a * d * d);
  return mix(frame.fog_color.rgb, color, clamp(f, 0.0, 1.0));
}

// Filmic tone curve (Narkowicz's ACES fit) so bright sunlit surfaces roll off instead of
// clipping to white; the sRGB render target applies the display gamma afterwards.
vec3 tonemap(vec3 c) {
  c *= 0.8;  // exposure
  return clamp((c * (2.51 * c + 0.03)) / (c * (2.43 * c + 0.59) + 0.14), 0.0, 1.0);
}
