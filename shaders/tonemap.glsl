// Filmic tone curve (Narkowicz's ACES fit) so bright sunlit surfaces roll off instead of
// clipping to white; the sRGB render target applies the display gamma afterwards.
vec3 tonemap(vec3 c) {
  c *= 0.8;  // exposure
  return clamp((c * (2.51 * c + 0.03)) / (c * (2.43 * c + 0.59) + 0.14), 0.0, 1.0);
}
