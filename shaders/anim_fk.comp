#version 460
#extension GL_GOOGLE_include_directive : require
// Pass c: DOFs -> local rotations (exp map of the rotation vectors; the root gets yaw(heading) *
// exp(root rotation vector) and the root height) -> forward kinematics at the control's ground
// position -> skin matrices (world * inverse bind), foot feedback in the heading frame and the
// character's bounding centre. CPU twin: CpuCrowdAnimation::pose_character (pose_from_dofs,
// forward_kinematics, to_skin_matrix). Joints are stored parents first.
#include "shared/render_layout.h"
#include "shared/anim_layout.h"
#include "anim_common.glsl"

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

float dof_value(uint base, int slot) { return slot > 0 ? dofs[base + uint(slot - 1)] : 0.0; }

void main() {
  const uint c = gl_GlobalInvocationID.x;
  if (c >= P.characters) return;
  const uint J = P.joint_count;
  const uint base = c * P.dof_count;
  const vec4 control = controls[c];
  const float heading = control.z;
  const float height = P.root_height_dof > 0 ? dofs[base + P.root_height_dof - 1] : 0.0;

  vec4 rot[kAnimMaxJoints];
  vec3 pos[kAnimMaxJoints];
  for (uint k = 0; k < J; ++k) {
    const JointInfo info = joints[k];
    const vec3 rv = vec3(dof_value(base, info.rotation.x), dof_value(base, info.rotation.y),
                         dof_value(base, info.rotation.z));
    vec4 local = exp_map(rv);
    const int parent = info.rotation.w;
    if (parent < 0) {
      if (k == P.root_joint) local = quat_mul(vec4(0.0, sin(0.5 * heading), 0.0, cos(0.5 * heading)), local);
      rot[k] = local;
      pos[k] = vec3(control.x, height, control.y);
    } else {
      const uint p = uint(parent);
      rot[k] = quat_mul(rot[p], local);
      pos[k] = pos[p] + quat_rotate(rot[p], info.offset.xyz);
    }
    // Rotation matrix rows of rot[k].
    const vec4 q = rot[k];
    const vec3 row0 = vec3(1.0 - 2.0 * (q.y * q.y + q.z * q.z), 2.0 * (q.x * q.y - q.w * q.z), 2.0 * (q.x * q.z + q.w * q.y));
    const vec3 row1 = vec3(2.0 * (q.x * q.y + q.w * q.z), 1.0 - 2.0 * (q.x * q.x + q.z * q.z), 2.0 * (q.y * q.z - q.w * q.x));
    const vec3 row2 = vec3(2.0 * (q.x * q.z - q.w * q.y), 2.0 * (q.y * q.z + q.w * q.x), 1.0 - 2.0 * (q.x * q.x + q.y * q.y));
    SkinMatrix m;
    m.rows[0] = row0.x * info.inverse_bind[0] + row0.y * info.inverse_bind[1] + row0.z * info.inverse_bind[2] + vec4(0, 0, 0, pos[k].x);
    m.rows[1] = row1.x * info.inverse_bind[0] + row1.y * info.inverse_bind[1] + row1.z * info.inverse_bind[2] + vec4(0, 0, 0, pos[k].y);
    m.rows[2] = row2.x * info.inverse_bind[0] + row2.y * info.inverse_bind[1] + row2.z * info.inverse_bind[2] + vec4(0, 0, 0, pos[k].z);
    skins[c * J + k] = m;
  }

  // Feedback in the heading frame (inverse of rotateY(heading) about the ground point).
  const float cs = cos(heading), sn = sin(heading);
  const vec3 lp = pos[P.left_foot] - vec3(control.x, 0.0, control.y);
  const vec3 rp = pos[P.right_foot] - vec3(control.x, 0.0, control.y);
  const vec3 lf = vec3(cs * lp.x - sn * lp.z, lp.y, sn * lp.x + cs * lp.z);
  const vec3 rf = vec3(cs * rp.x - sn * rp.z, rp.y, sn * rp.x + cs * rp.z);
  const uint S = P.sources;
  const float w0 = character_w0(c);
  float phase = atan(-state[P.characters * S + c * S] / w0, state[c * S]) / kTwoPi;
  phase -= floor(phase);
  const uint contacts = (lf.y < P.stance_height ? 1u : 0u) | (rf.y < P.stance_height ? 2u : 0u);
  feedback[c].left_foot = vec4(lf, phase);
  feedback[c].right_foot = vec4(rf, float(contacts));
  bounds[c] = vec4(pos[P.root_joint], 1.0);
}
