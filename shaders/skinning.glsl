// Four-bone linear-blend skinning of a bind-pose vertex with the skin matrices of one character
// starting at skins[base] (requires the Skins buffer). Shared by character.vert and
// character_gpu.vert.
void skin_vertex(SkinVertex v, uint base, out vec3 world, out vec3 normal) {
  vec4 r0 = vec4(0.0), r1 = vec4(0.0), r2 = vec4(0.0);
  for (int k = 0; k < 4; ++k) {
    float w = v.weights[k];
    SkinMatrix m = skins[base + v.joints[k]];
    r0 += w * m.rows[0];
    r1 += w * m.rows[1];
    r2 += w * m.rows[2];
  }
  vec4 p = vec4(v.position.xyz, 1.0);
  world = vec3(dot(r0, p), dot(r1, p), dot(r2, p));
  normal = vec3(dot(r0.xyz, v.normal.xyz), dot(r1.xyz, v.normal.xyz), dot(r2.xyz, v.normal.xyz));
}

vec3 tinted_albedo(SkinVertex v, InstanceData inst) {
  vec3 tint = v.color.a > 0.75 ? inst.tint_upper.rgb : (v.color.a > 0.25 ? inst.tint_lower.rgb : vec3(1.0));
  return v.color.rgb * tint;
}
