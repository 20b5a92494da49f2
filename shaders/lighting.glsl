// Shared lighting for characters and ground: Lambert sun + hemispheric ambient + fog.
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
