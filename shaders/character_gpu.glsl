// A character animated on the GPU: instance k of a level-of-detail draw is character
// visible[visible_base + k] (shaders/anim_cull.comp), skinned here with the FK pass's skin
// matrices; or, with kPooled, pooled[visible_base + k], whose vertices anim_skin.comp has
// skinned into the pool (the draw's vertex offset is 0; vertex_offset finds the bind-pose vertex
// for colour and texture coordinates). character_gpu.vert is this shader; character_gpu_lit.vert
// (CHARACTER_VERTEX_LIT) also lights the vertices, for the levels of kVertexLitLevels, whose
// fragments then only multiply in the albedo (character_vertex_lit.frag). Two files rather than
// a specialization constant: the shadow pass, drawn with the first, must not refer to the shadow
// map it renders, not even in dead code.
#include "shared/render_layout.h"
#include "shared/cull_layout.h"

layout(set = 0, binding = kBindingFrameUniforms) uniform FrameBlock { FrameUniforms frame; };
layout(std430, set = 0, binding = kBindingVertices) readonly buffer Vertices { PackedSkinVertex vertices[]; };
layout(std430, set = 0, binding = kBindingSkinMatrices) readonly buffer Skins { SkinMatrix skins[]; };
layout(std430, set = 0, binding = kBindingInstances) readonly buffer Instances { InstanceData instances[]; };
layout(std430, set = 0, binding = kDrawBindingVisible) readonly buffer Visible { uint visible[]; };
layout(std430, set = 0, binding = kDrawBindingPooled) readonly buffer Pooled { PooledInstance pooled[]; };
layout(std430, set = 0, binding = kDrawBindingSkinned) readonly buffer Pool { float skinned[]; };
layout(push_constant) uniform Push { AnimatedDrawPush push; };

layout(location = 0) out vec3 out_world_pos;
layout(location = 1) out vec3 out_normal;
layout(location = 2) out vec3 out_albedo;
layout(location = 3) out vec2 out_uv;
#ifdef CHARACTER_VERTEX_LIT
layout(location = 4) out vec3 out_light;  // the vertex's lighting (character_light)
layout(location = 5) out vec3 out_add;
#include "lighting.glsl"
#endif

#include "skinning.glsl"

// Both kinds of draw must give the same bits (see skinning.glsl).
precise gl_Position;

layout(constant_id = 0) const int kInfluences = 4;  // weight slots the meshes use
layout(constant_id = 1) const int kShadowPass = 0;  // 1: the sun's shadow pass (depth only)
// 1: a textured mesh: position_color.w holds packHalf2x16(uv) instead of the colour, the albedo is
// the mesh's base-colour factor (character_textured.frag multiplies the texture in) and tints do
// not apply.
layout(constant_id = 2) const int kTextured = 0;
layout(constant_id = 3) const int kPooled = 0;      // 1: the vertices come skinned from the pool

void main() {
  uint character, source;
  vec3 world, n;
  if (kPooled != 0) {
    const PooledInstance e = pooled[push.visible_base + uint(gl_InstanceIndex)];
    character = e.character;
    source = push.vertex_offset + uint(gl_VertexIndex);
    const uint o = (e.first_vertex + uint(gl_VertexIndex)) * kSkinnedFloats;
    world = vec3(skinned[o], skinned[o + 1], skinned[o + 2]);
    n = vec3(skinned[o + 3], skinned[o + 4], skinned[o + 5]);
  } else {
    character = visible[push.visible_base + uint(gl_InstanceIndex)];
    source = uint(gl_VertexIndex);
    skin_vertex(unpack_vertex(vertices[source]), character * push.joint_count, kInfluences, world, n);
  }
  gl_Position = (kShadowPass != 0 ? frame.light_view_proj : frame.view_proj) * vec4(world, 1.0);
  // The depth-only shadow pass has no fragment shader: nothing else to compute (the colour
  // unpacking and tint lookups are a third of this shader's loads).
  if (kShadowPass != 0) return;
  out_world_pos = world;
  out_normal = n;
#ifdef CHARACTER_VERTEX_LIT
  character_light(normalize(n), world, out_light, out_add);
#endif
  if (kTextured != 0) {
    out_uv = unpackHalf2x16(floatBitsToUint(vertices[source].position_color.w));
    out_albedo = push.base_color_factor.rgb;
  } else {
    out_uv = vec2(0.0);
    out_albedo = tinted_albedo(unpack_vertex(vertices[source]), instances[character]);
  }
}
