// Linear-blend skinning (up to four bones) of a bind-pose vertex with the skin matrices of one
// character starting at skins[base] (requires the Skins buffer). `influences`: how many weight
// slots the mesh uses (a constant, so the loop unrolls; the procedural humanoid uses two).
// Shared by character.vert, character_gpu.vert and anim_skin.comp. `precise`: no contraction
// into fused multiply-adds or reassociation, so the vertex and the compute stage give the same
// bits (the compute-skinned and the vertex-skinned draws of the animated crowd mix in one frame;
// depths a rounding apart would decide differently where two figures intersect).
void skin_vertex(SkinVertex v, uint base, int influences, out vec3 world, out vec3 normal) {
  precise vec4 r0 = vec4(0.0), r1 = vec4(0.0), r2 = vec4(0.0);
  for (int k = 0; k < influences; ++k) {
    float w = v.weights[k];
    SkinMatrix m = skins[base + v.joints[k]];
    r0 += w * m.rows[0];
    r1 += w * m.rows[1];
    r2 += w * m.rows[2];
  }
  vec4 p = vec4(v.position.xyz, 1.0);
  precise vec3 w = vec3(dot(r0, p), dot(r1, p), dot(r2, p));
  precise vec3 n = vec3(dot(r0.xyz, v.normal.xyz), dot(r1.xyz, v.normal.xyz), dot(r2.xyz, v.normal.xyz));
  world = w;
  normal = n;
}

vec3 tinted_albedo(SkinVertex v, InstanceData inst) {
  vec3 tint = v.color.a > 0.75 ? inst.tint_upper.rgb : (v.color.a > 0.25 ? inst.tint_lower.rgb : vec3(1.0));
  return v.color.rgb * tint;
}

SkinVertex unpack_vertex(PackedSkinVertex p) {
  SkinVertex v;
  v.position = vec4(p.position_color.xyz, 1.0);
  v.color = unpackUnorm4x8(floatBitsToUint(p.position_color.w));
  v.normal = vec4(unpackSnorm4x8(p.packed.x).xyz, 0.0);
  v.joints = uvec4(p.packed.y & 0xffu, (p.packed.y >> 8) & 0xffu, (p.packed.y >> 16) & 0xffu, p.packed.y >> 24);
  v.weights = vec4(unpackUnorm2x16(p.packed.z), unpackUnorm2x16(p.packed.w));
  return v;
}
