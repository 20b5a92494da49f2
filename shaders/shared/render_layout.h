// Buffer layouts, binding indices and push constants of the character and ground passes.
// Included by shaders/*.vert|frag and by src/render/*.cpp (static_asserts on the C++ side).
#ifndef CROWDSYNTH_RENDER_LAYOUT_H
#define CROWDSYNTH_RENDER_LAYOUT_H
#include "shared/glsl_cpp.h"

GPU_NAMESPACE_BEGIN

// Set 0 bindings.
GPU_CONST(uint, kBindingFrameUniforms, 0);   // FrameUniforms (UBO)
GPU_CONST(uint, kBindingVertices, 1);        // SkinVertex[] of the character mesh (SSBO)
GPU_CONST(uint, kBindingSkinMatrices, 2);    // SkinMatrix[instance * joint_count + joint] (SSBO)
GPU_CONST(uint, kBindingInstances, 3);       // InstanceData[instance] (SSBO)
GPU_CONST(uint, kBindingShadowMap, 5);       // the sun's shadow map (sampler2DShadow, fragment)
// Set 1 of the animated crowd's textured draws (one set per mesh type).
GPU_CONST(uint, kBindingBaseColor, 0);       // the mesh's base-colour texture (sampler2D, sRGB)

// Per-frame camera and lighting. Directions point *towards* the light; colours are linear.
struct FrameUniforms {
  mat4 view_proj;
  vec4 camera_position;   // xyz, w unused
  vec4 sun_direction;     // xyz unit, w unused
  vec4 sun_color;         // rgb radiance, a unused
  vec4 sky_color;         // hemispheric ambient from above
  vec4 ground_bounce;     // hemispheric ambient from below
  vec4 fog_color;         // rgb, a = density per metre (exponential-squared fog)
  vec4 ground_params;     // x = grid spacing (m), y = line width (m), z = half extent (m), w unused
  vec4 ground_color;      // base albedo of the ground plane
  mat4 light_view_proj;   // world -> sun shadow map clip space (SunShadow::view_proj)
  vec4 shadow_params;     // x = shadow texel (m), y = shadow fade distance (m), z = sun shadow
                          // strength (0: off), w = contact shadow strength
  vec4 shadow_receivers;  // the ground (x, z) the casters' shadows can reach: min x, min z, max x,
                          // max z (ground.vert looks the map up only there)
  mat4 inverse_view_proj; // clip space -> world (ground.frag: each pixel's point of the ground)
  vec4 viewport;          // x = width, y = height (pixels), zw unused
};

// One vertex of the bind-pose character mesh (vertex pulling, 80 bytes).
struct SkinVertex {
  vec4 position;   // xyz metres, w = 1
  vec4 normal;     // xyz unit, w = 0
  vec4 color;      // rgb linear albedo, a = tint region (InstanceData)
  uvec4 joints;    // 4 joint indices
  vec4 weights;    // sum to 1
};

// The same vertex packed into 32 bytes for the GPU-animated crowd (shaders/character_gpu.vert;
// vertex fetches dominate lavapipe's vertex shader): position_color.xyz = position, .w = the
// bits of packUnorm4x8(colour incl. tint region), or of packHalf2x16(uv) for a textured mesh
// (character_gpu.vert's kTextured); packed.x = packSnorm4x8(normal, 0), .y = the
// four joint indices as bytes (joints < 256), .z = packUnorm2x16(weights.xy), .w =
// packUnorm2x16(weights.zw).
struct PackedSkinVertex {
  vec4 position_color;
  uvec4 packed;
};

// Affine skinning matrix (world * inverse bind) stored as three rows: p' = (dot(r0,p), dot(r1,p),
// dot(r2,p)) for p = (x, y, z, 1); 48 bytes instead of a mat4's 64.
struct SkinMatrix {
  vec4 rows[3];
};

// Per-character look. Vertex colour alpha selects what a tint applies to (see SkinnedMesh):
// 1 = upper clothing (tint_upper), 0.5 = lower clothing (tint_lower), 0 = untinted (skin, shoes).
struct InstanceData {
  vec4 tint_upper;  // rgb multiplier of upper clothing
  vec4 tint_lower;  // rgb multiplier of lower clothing
};

struct CharacterPush {
  uint joint_count;
  uint pad0;
  uint pad1;
  uint pad2;
};

GPU_NAMESPACE_END

#endif
