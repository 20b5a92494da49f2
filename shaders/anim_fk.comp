#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#extension GL_EXT_scalar_block_layout : require
// Pass c (per character with its body type's joint table and size, anim/crowd_bodies.h): joint rotation vectors (one vec4 group per joint from the mix pass; the root's w is
// the root height) -> local rotations (exp map; the root gets yaw(heading) * exp(root rotation
// vector)) -> forward kinematics at the control's ground position -> skin matrices (world *
// inverse bind), foot feedback in the heading frame and the character's bounding centre. CPU
// twin: CpuCrowdAnimation::pose_character (pose_from_dofs, forward_kinematics, to_skin_matrix).
// Joints are stored parents first.
#include "shared/render_layout.h"
#include "shared/anim_layout.h"
#include "anim_common.glsl"

// The skin matrices (SkinMatrix, 12 floats) are written as six 64-bit words in two stores: lavapipe
// stores a buffer one lane and one component at a time (with a bounds check each), so half as
// many components halve that work (FK 49.6 -> 42.0 ms at 100,000 characters; three 16-byte
// stores of two words each: 46.0 ms; tools/anim_pass_bench). Same bytes as SkinMatrix (little
// endian: the low word is the first float).
struct SkinWords {
  u64vec4 rows01;  // rows[0].xy, rows[0].zw, rows[1].xy, rows[1].zw
  u64vec2 row2;    // rows[2].xy, rows[2].zw
};
layout(scalar, set = 0, binding = kAnimBindingSkins) writeonly buffer Skins64 { SkinWords skin_words[]; };
uint64_t pack_pair(float x, float y) { return packUint2x32(uvec2(floatBitsToUint(x), floatBitsToUint(y))); }

const float kTwoPi = 6.28318530717958647692;

vec4 quat_mul(vec4 a, vec4 b) {  // xyz = vector part, w = scalar
  return vec4(a.w * b.xyz + b.w * a.xyz + cross(a.xyz, b.xyz), a.w * b.w - dot(a.xyz, b.xyz));
}

vec3 quat_rotate(vec4 q, vec3 v) {
  vec3 t = 2.0 * cross(q.xyz, v);
  return v + q.w * t + cross(q.xyz, t);
}

vec4 exp_map(vec3 r) {  // rotation_vector_to_quat
  float angle = length(r);
  if (angle < 1e-8) return normalize(vec4(0.5 * r, 1.0));
  return vec4(sin(0.5 * angle) * (r / angle), cos(0.5 * angle));
}

// Skin matrix rows of joint world transform (q, p) times the joint's inverse bind matrix; with
// `scaled`, the rotation is premultiplied by the character's size matrix `size` (p is already
// scaled).
void write_skin(uint index, vec4 q, vec3 p, JointInfo info, bool scaled, mat3 size) {
  vec3 row0 = vec3(1.0 - 2.0 * (q.y * q.y + q.z * q.z), 2.0 * (q.x * q.y - q.w * q.z), 2.0 * (q.x * q.z + q.w * q.y));
  vec3 row1 = vec3(2.0 * (q.x * q.y + q.w * q.z), 1.0 - 2.0 * (q.x * q.x + q.z * q.z), 2.0 * (q.y * q.z - q.w * q.x));
  vec3 row2 = vec3(2.0 * (q.x * q.z - q.w * q.y), 2.0 * (q.y * q.z + q.w * q.x), 1.0 - 2.0 * (q.x * q.x + q.y * q.y));
  if (scaled) {  // rows of size * R (size is symmetric: size[i] is row i and column i)
    const mat3 r = mat3(row0, row1, row2);  // columns = rows of R, i.e. transpose(R)
    const mat3 m = transpose(size * transpose(r));
    row0 = m[0];
    row1 = m[1];
    row2 = m[2];
  }
  const vec4 m0 = row0.x * info.inverse_bind[0] + row0.y * info.inverse_bind[1] + row0.z * info.inverse_bind[2] + vec4(0, 0, 0, p.x);
  const vec4 m1 = row1.x * info.inverse_bind[0] + row1.y * info.inverse_bind[1] + row1.z * info.inverse_bind[2] + vec4(0, 0, 0, p.y);
  const vec4 m2 = row2.x * info.inverse_bind[0] + row2.y * info.inverse_bind[1] + row2.z * info.inverse_bind[2] + vec4(0, 0, 0, p.z);
  skin_words[index].rows01 =
      u64vec4(pack_pair(m0.x, m0.y), pack_pair(m0.z, m0.w), pack_pair(m1.x, m1.y), pack_pair(m1.z, m1.w));
  skin_words[index].row2 = u64vec2(pack_pair(m2.x, m2.y), pack_pair(m2.z, m2.w));
}

// The skeleton is fixed per pipeline: joint count and parents are specialization constants, and
// the joint loop is unrolled by the FK_JOINT macro below, so every rot[] / pos[] index is a
// constant and the arrays live in registers (lavapipe keeps dynamically indexed arrays in
// per-lane scratch memory, which made this pass 4x slower).
layout(constant_id = 1) const int kJoints = 1;
#define PARENT(i) layout(constant_id = 2 + i) const int kParent##i = -1;
PARENT(0) PARENT(1) PARENT(2) PARENT(3) PARENT(4) PARENT(5) PARENT(6) PARENT(7)
PARENT(8) PARENT(9) PARENT(10) PARENT(11) PARENT(12) PARENT(13) PARENT(14) PARENT(15)
PARENT(16) PARENT(17) PARENT(18) PARENT(19) PARENT(20) PARENT(21) PARENT(22) PARENT(23)
PARENT(24) PARENT(25) PARENT(26) PARENT(27) PARENT(28) PARENT(29) PARENT(30) PARENT(31)

void main() {
  const uint c = gl_GlobalInvocationID.x;
  if (c >= P.characters) return;
  const uint J = uint(kJoints);
  const uint base = c * P.groups;
  const vec4 control = controls[c];
  const float heading = control.z;
  const vec4 root_yaw = vec4(0.0, sin(0.5 * heading), 0.0, cos(0.5 * heading));
  const CharacterBodyGpu body = bodies[c];
  const float animated = P.root_height_dof > 0 ? dofs[base + P.root_height_dof - 1].w : P.root_height_fill;
  const float height = body.root_scale * animated + body.root_offset;
  // Size (crowd_bodies.h): h I + h (w - 1) lateral lateral^T on x/z, about the ground point.
  const bool scaled = body.scaled != 0u;
  const vec3 ground = vec3(control.x, 0.0, control.y);
  const vec3 lateral = vec3(cos(heading), 0.0, -sin(heading));
  const float h = body.height_scale;
  const mat3 size = h * mat3(1.0) + h * (body.width_scale - 1.0) * outerProduct(lateral, lateral);

  vec4 rot[kAnimMaxJoints];
  vec3 pos[kAnimMaxJoints];
  vec3 lfoot = vec3(0.0), rfoot = vec3(0.0), centre = vec3(0.0);
#define FK_JOINT(k)                                                                              \
  if (k < kJoints) {                                                                             \
    const JointInfo info = joints[body.joint_base + uint(k)];                                    \
    const int group = info.rotation.x;                                                           \
    vec4 local = group > 0 ? exp_map(dofs[base + uint(group - 1)].xyz) : vec4(0.0, 0.0, 0.0, 1.0); \
    if (kParent##k < 0) {                                                                        \
      if (k == int(P.root_joint)) local = quat_mul(root_yaw, local);                             \
      rot[k] = local;                                                                            \
      pos[k] = vec3(control.x, height, control.y);                                               \
    } else {                                                                                     \
      rot[k] = quat_mul(rot[max(kParent##k, 0)], local);                                         \
      pos[k] = pos[max(kParent##k, 0)] + quat_rotate(rot[max(kParent##k, 0)], info.offset.xyz);  \
    }                                                                                            \
    const vec3 placed = scaled ? ground + size * (pos[k] - ground) : pos[k];                     \
    write_skin(c * J + uint(k), rot[k], placed, info, scaled, size);                             \
    if (uint(k) == P.left_foot) lfoot = placed;                                                  \
    if (uint(k) == P.right_foot) rfoot = placed;                                                 \
    if (uint(k) == P.root_joint) centre = placed;                                                \
  }
  FK_JOINT(0) FK_JOINT(1) FK_JOINT(2) FK_JOINT(3) FK_JOINT(4) FK_JOINT(5) FK_JOINT(6) FK_JOINT(7)
  FK_JOINT(8) FK_JOINT(9) FK_JOINT(10) FK_JOINT(11) FK_JOINT(12) FK_JOINT(13) FK_JOINT(14) FK_JOINT(15)
  FK_JOINT(16) FK_JOINT(17) FK_JOINT(18) FK_JOINT(19) FK_JOINT(20) FK_JOINT(21) FK_JOINT(22) FK_JOINT(23)
  FK_JOINT(24) FK_JOINT(25) FK_JOINT(26) FK_JOINT(27) FK_JOINT(28) FK_JOINT(29) FK_JOINT(30) FK_JOINT(31)

  // Feedback in the heading frame (inverse of rotateY(heading) about the ground point).
  const float cs = cos(heading), sn = sin(heading);
  const vec3 lp = lfoot - vec3(control.x, 0.0, control.y);
  const vec3 rp = rfoot - vec3(control.x, 0.0, control.y);
  const vec3 lf = vec3(cs * lp.x - sn * lp.z, lp.y, sn * lp.x + cs * lp.z);
  const vec3 rf = vec3(cs * rp.x - sn * rp.z, rp.y, sn * rp.x + cs * rp.z);
  const uint S = P.sources;
  const float w0 = character_w0(c);
  float phase = atan(-state[P.characters * S + c * S] / w0, state[c * S]) / kTwoPi;
  phase -= floor(phase);
  const uint contacts = (lf.y < body.stance_height ? 1u : 0u) | (rf.y < body.stance_height ? 2u : 0u);
  feedback[c].left_foot = vec4(lf, phase);
  feedback[c].right_foot = vec4(rf, float(contacts));
  bounds[c] = vec4(centre, float(body.type));
}
