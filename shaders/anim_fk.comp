#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#extension GL_EXT_scalar_block_layout : require
// Pass c (per character with its body type's joint table and size, anim/crowd_bodies.h): joint rotation vectors (one vec4 group per joint from the mix pass; the root's w is
// the root height) -> local rotations (exp map; the root gets yaw(heading) * exp(root rotation
// vector)) -> forward kinematics at the control's ground position -> the foot plants (the legs'
// two-bone IK, CharacterControl::plant) -> skin matrices (world *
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

// The shortest turn taking direction `from` to `to` (leg_ik.cpp: turn_between).
vec4 turn_between(vec3 from, vec3 to) {
  const float lf = length(from), lt = length(to);
  if (!(lf > 1e-6) || !(lt > 1e-6)) return vec4(0.0, 0.0, 0.0, 1.0);
  const vec3 a = from / lf, b = to / lt;
  const float w = 1.0 + dot(a, b);
  if (w < 1e-6) return vec4(0.0, 0.0, 0.0, 1.0);
  return normalize(vec4(cross(a, b), w));
}

// A foot plant on one leg's world rotations and positions (the CPU twin: plant_foot in
// anim/leg_ik.cpp): hip at h, knee at k, ankle at a; the ankle's ground point moves to
// mix(a.xz, target, weight), its height kept. Updates the hip's and knee's world rotations and the
// knee's position; returns the ankle's displacement (every joint below the ankle moves by it).
// reach_leg: the same towards any goal (leg_ik.cpp: reach_foot).
vec3 reach_leg(inout vec4 hip_rot, inout vec4 knee_rot, vec3 h, inout vec3 k, vec3 a, vec3 goal) {
  const vec3 thigh = h - k, shin = a - k;
  const float l1 = length(thigh), l2 = length(shin);
  if (!(l1 > 1e-6) || !(l2 > 1e-6)) return vec3(0.0);
  const float lo = abs(l1 - l2) + 1e-4, hi = (l1 + l2) * (1.0 - 1e-4);
  const float d = clamp(length(goal - h), lo, hi);
  vec3 axis = cross(shin, thigh);
  if (length(axis) < 1e-8 * l1 * l2) axis = quat_rotate(hip_rot, vec3(1.0, 0.0, 0.0));
  axis = normalize(axis);
  const float now = acos(clamp(dot(thigh, shin) / (l1 * l2), -1.0, 1.0));
  const float want = acos(clamp((l1 * l1 + l2 * l2 - d * d) / (2.0 * l1 * l2), -1.0, 1.0));
  const float half_turn = 0.5 * (now - want);
  const vec4 bend = vec4(sin(half_turn) * axis, cos(half_turn));
  const vec3 ankle_bent = k + quat_rotate(bend, shin);
  const vec4 swing = turn_between(ankle_bent - h, goal - h);
  hip_rot = normalize(quat_mul(swing, hip_rot));
  knee_rot = normalize(quat_mul(normalize(quat_mul(swing, bend)), knee_rot));
  k = h + quat_rotate(swing, k - h);
  return h + quat_rotate(swing, ankle_bent - h) - a;
}
vec3 plant_leg(inout vec4 hip_rot, inout vec4 knee_rot, vec3 h, inout vec3 k, vec3 a, vec2 target, float weight) {
  return reach_leg(hip_rot, knee_rot, h, k, a, vec3(a.x + weight * (target.x - a.x), a.y, a.z + weight * (target.y - a.z)));
}

// Swing clearance (leg_ik.cpp: soft_clearance, toe_lift; the constants kSwingClearance,
// kSwingClearanceBlend and kMaxToeLift).
const float kClearance = 0.015, kClearanceBlend = 0.01, kMaxToeLift = 0.44;
float soft_clearance(float h) {
  const float d = h - kClearance;
  if (d >= kClearanceBlend) return h;
  if (d <= -kClearanceBlend) return kClearance;
  return kClearance + (d + kClearanceBlend) * (d + kClearanceBlend) / (4.0 * kClearanceBlend);
}
float toe_lift(vec3 ankle, vec3 axis, vec3 point, float floor_y, float weight) {
  const float h = point.y - floor_y;
  const float want = h + weight * (soft_clearance(h) - h);
  if (h >= want) return 0.0;
  const vec3 d = point - ankle;
  const vec3 off = d - dot(d, axis) * axis;
  const float a = off.y, b = cross(axis, off).y;
  const float r = sqrt(a * a + b * b);
  if (!(r > 1e-6) || !(b > 0.0)) return 0.0;
  const float top = atan(b, a);
  const float goal = want + floor_y - ankle.y;
  const float turn = goal >= r ? top : top - acos(max(-1.0, goal / r));
  return clamp(turn, 0.0, kMaxToeLift);
}
// The turn (a quaternion about the lateral axis through the ankle `a`) that clears a foot whose
// ball is at `ball` and toe tip at `tip` (the ball again where there is none), with their floors
// (world y of each when the foot stands flat); identity when none is needed (leg_ik.cpp:
// clear_foot).
vec4 clear_turn(vec3 a, vec3 ball, vec3 tip, float ball_floor, float tip_floor, bool has_tip, float weight) {
  const vec3 d = (has_tip ? tip : ball) - a;
  const vec3 forward = vec3(d.x, 0.0, d.z);
  if (length(forward) < 1e-4) return vec4(0.0, 0.0, 0.0, 1.0);
  const vec3 axis = normalize(cross(normalize(forward), vec3(0.0, 1.0, 0.0)));
  float turn = toe_lift(a, axis, ball, ball_floor, weight);
  if (has_tip) turn = max(turn, toe_lift(a, axis, tip, tip_floor, weight));
  if (turn <= 0.0) return vec4(0.0, 0.0, 0.0, 1.0);
  return vec4(sin(0.5 * turn) * axis, cos(0.5 * turn));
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
// The model's layout as constants too, so that the selects on it fold away: a joint without DOFs
// gets no exp map and no DOF read, only the named joints feed the feedback and bounds.
layout(constant_id = 34) const uint kGroups = 1;     // DOF groups per character
layout(constant_id = 35) const int kRootJoint = 0;   // its rotation is yaw(heading) * exp(...)
layout(constant_id = 36) const int kLeftFoot = 0;
layout(constant_id = 37) const int kRightFoot = 0;
layout(constant_id = 38) const uint kRootHeightGroup = 0;  // group + 1 whose w is the root height, 0 = fixed
// The legs of the foot plants (anim/leg_ik.h: leg_or_none; -1: no leg, no plant); the ankles are
// kLeftFoot, kRightFoot.
layout(constant_id = 39) const int kLeftHip = -1;
layout(constant_id = 40) const int kLeftKnee = -1;
layout(constant_id = 41) const int kRightHip = -1;
layout(constant_id = 42) const int kRightKnee = -1;
// The swing clearance's toe points (anim/leg_ik.h: toe_points; -1: none): balls and toe tips.
layout(constant_id = 43) const int kLeftBall = -1;
layout(constant_id = 44) const int kLeftTip = -1;
layout(constant_id = 45) const int kRightBall = -1;
layout(constant_id = 46) const int kRightTip = -1;
// One body type's heels and toes (BodyType::heel and toe, y then z in the ankle's and the ball's
// rest frame; y = 0: none), which the joint table's constants below leave out (JointInfo of the
// ankles and balls: offset.w, rotation.y).
layout(constant_id = 47) const float kLeftHeelY = 0.0;
layout(constant_id = 48) const float kLeftHeelZ = 0.0;
layout(constant_id = 49) const float kRightHeelY = 0.0;
layout(constant_id = 50) const float kRightHeelZ = 0.0;
layout(constant_id = 51) const float kLeftToeY = 0.0;
layout(constant_id = 52) const float kLeftToeZ = 0.0;
layout(constant_id = 53) const float kRightToeY = 0.0;
layout(constant_id = 54) const float kRightToeZ = 0.0;
layout(std430, set = 0, binding = kAnimBindingPlants) readonly buffer Plants { vec4 plants[]; };
#define GROUP(i) layout(constant_id = 64 + i) const int kGroup##i = 0;  // DOF group + 1, 0 = none
GROUP(0) GROUP(1) GROUP(2) GROUP(3) GROUP(4) GROUP(5) GROUP(6) GROUP(7)
GROUP(8) GROUP(9) GROUP(10) GROUP(11) GROUP(12) GROUP(13) GROUP(14) GROUP(15)
GROUP(16) GROUP(17) GROUP(18) GROUP(19) GROUP(20) GROUP(21) GROUP(22) GROUP(23)
GROUP(24) GROUP(25) GROUP(26) GROUP(27) GROUP(28) GROUP(29) GROUP(30) GROUP(31)
// One body type (most crowds): its joint table as constants instead of 15 gathers per joint from
// the uniform buffer; with the constants above FK went from 41.7 to 31.5 ms at 100,000 characters
// (tools/anim_pass_bench). Joint k's offset xyz, then its inverse bind rows, at constant_id
// 128 + 16 k + 0..14.
layout(constant_id = 96) const bool kOneBodyType = false;
#define TABLE(k)                                                                                   \
  layout(constant_id = 128 + 16 * k) const float kTable##k##_0 = 0.0;                              \
  layout(constant_id = 129 + 16 * k) const float kTable##k##_1 = 0.0;                              \
  layout(constant_id = 130 + 16 * k) const float kTable##k##_2 = 0.0;                              \
  layout(constant_id = 131 + 16 * k) const float kTable##k##_3 = 0.0;                              \
  layout(constant_id = 132 + 16 * k) const float kTable##k##_4 = 0.0;                              \
  layout(constant_id = 133 + 16 * k) const float kTable##k##_5 = 0.0;                              \
  layout(constant_id = 134 + 16 * k) const float kTable##k##_6 = 0.0;                              \
  layout(constant_id = 135 + 16 * k) const float kTable##k##_7 = 0.0;                              \
  layout(constant_id = 136 + 16 * k) const float kTable##k##_8 = 0.0;                              \
  layout(constant_id = 137 + 16 * k) const float kTable##k##_9 = 0.0;                              \
  layout(constant_id = 138 + 16 * k) const float kTable##k##_10 = 0.0;                             \
  layout(constant_id = 139 + 16 * k) const float kTable##k##_11 = 0.0;                             \
  layout(constant_id = 140 + 16 * k) const float kTable##k##_12 = 0.0;                             \
  layout(constant_id = 141 + 16 * k) const float kTable##k##_13 = 0.0;                             \
  layout(constant_id = 142 + 16 * k) const float kTable##k##_14 = 0.0;
TABLE(0) TABLE(1) TABLE(2) TABLE(3) TABLE(4) TABLE(5) TABLE(6) TABLE(7)
TABLE(8) TABLE(9) TABLE(10) TABLE(11) TABLE(12) TABLE(13) TABLE(14) TABLE(15)
TABLE(16) TABLE(17) TABLE(18) TABLE(19) TABLE(20) TABLE(21) TABLE(22) TABLE(23)
TABLE(24) TABLE(25) TABLE(26) TABLE(27) TABLE(28) TABLE(29) TABLE(30) TABLE(31)
#define TABLE_ENTRY(k, info)                                                                       \
  info.offset = vec4(kTable##k##_0, kTable##k##_1, kTable##k##_2, 0.0);                            \
  info.inverse_bind[0] = vec4(kTable##k##_3, kTable##k##_4, kTable##k##_5, kTable##k##_6);         \
  info.inverse_bind[1] = vec4(kTable##k##_7, kTable##k##_8, kTable##k##_9, kTable##k##_10);        \
  info.inverse_bind[2] = vec4(kTable##k##_11, kTable##k##_12, kTable##k##_13, kTable##k##_14);

void main() {
  const uint c = gl_GlobalInvocationID.x;
  if (c >= P.characters) return;
  const uint J = uint(kJoints);
  const uint base = c * kGroups;
  const vec4 control = controls[c];
  const float heading = control.z;
  const vec4 root_yaw = vec4(0.0, sin(0.5 * heading), 0.0, cos(0.5 * heading));
  const CharacterBodyGpu body = bodies[c];
  const float animated = kRootHeightGroup > 0 ? dofs[base + kRootHeightGroup - 1].w : P.root_height_fill;
  const float height = body.root_scale * animated + body.root_offset;
  // Size (crowd_bodies.h): h I + h (w - 1) lateral lateral^T on x/z, about the ground point.
  const bool scaled = body.scaled != 0u;
  const vec3 ground = vec3(control.x, 0.0, control.y);
  const vec3 lateral = vec3(cos(heading), 0.0, -sin(heading));
  const float h = body.height_scale;
  const mat3 size = h * mat3(1.0) + h * (body.width_scale - 1.0) * outerProduct(lateral, lateral);

  vec4 rot[kAnimMaxJoints];
  vec3 pos[kAnimMaxJoints];
  // Per joint: below (or at) the left / right ankle. The leg joints' skins are written after the
  // plants (SKIN_LEG), every other joint's as it is posed.
  bool below_l[kAnimMaxJoints], below_r[kAnimMaxJoints];
#define LEG_JOINT(k) \
  (below_l[k] || below_r[k] || k == kLeftHip || k == kLeftKnee || k == kRightHip || k == kRightKnee)
  vec3 lfoot = vec3(0.0), rfoot = vec3(0.0), centre = vec3(0.0);
  vec4 ball_rise = vec4(0.0);  // rest offsets (y) of the left ball, left tip, right ball, right tip
  // The soles' ends (BodyType::heel and toe: (y, z) in the ankle's and the ball's rest frame,
  // y = 0: none; JointInfo of the ankles and balls, or the one type's constants).
  vec2 heel_l = vec2(kLeftHeelY, kLeftHeelZ), heel_r = vec2(kRightHeelY, kRightHeelZ);
  vec2 toe_l = vec2(kLeftToeY, kLeftToeZ), toe_r = vec2(kRightToeY, kRightToeZ);
#define FK_JOINT(k)                                                                              \
  if (k < kJoints) {                                                                             \
    JointInfo info;                                                                              \
    if (kOneBodyType) {                                                                          \
      TABLE_ENTRY(k, info)                                                                       \
    } else {                                                                                     \
      info = joints[body.joint_base + uint(k)];                                                  \
    }                                                                                            \
    vec4 local = vec4(0.0, 0.0, 0.0, 1.0);                                                       \
    if (kGroup##k > 0) local = exp_map(dofs[base + uint(max(kGroup##k - 1, 0))].xyz);            \
    if (kParent##k < 0) {                                                                        \
      if (k == kRootJoint) local = quat_mul(root_yaw, local);                                    \
      rot[k] = local;                                                                            \
      pos[k] = vec3(control.x, height, control.y);                                               \
    } else {                                                                                     \
      rot[k] = quat_mul(rot[max(kParent##k, 0)], local);                                         \
      pos[k] = pos[max(kParent##k, 0)] + quat_rotate(rot[max(kParent##k, 0)], info.offset.xyz);  \
    }                                                                                            \
    below_l[k] = k == kLeftFoot || (kParent##k >= 0 && below_l[max(kParent##k, 0)]);             \
    below_r[k] = k == kRightFoot || (kParent##k >= 0 && below_r[max(kParent##k, 0)]);            \
    const vec3 placed = scaled ? ground + size * (pos[k] - ground) : pos[k];                     \
    if (!LEG_JOINT(k))                                                                           \
      write_skin(c * J + uint(k), rot[k], placed, info, scaled, size);                           \
    if (k == kLeftFoot) lfoot = placed;                                                          \
    if (k == kRightFoot) rfoot = placed;                                                         \
    if (k == kRootJoint) centre = placed;                                                        \
    if (!kOneBodyType && k == kLeftFoot) heel_l = vec2(info.offset.w, intBitsToFloat(info.rotation.y)); \
    if (!kOneBodyType && k == kRightFoot) heel_r = vec2(info.offset.w, intBitsToFloat(info.rotation.y)); \
    if (!kOneBodyType && k == kLeftBall) toe_l = vec2(info.offset.w, intBitsToFloat(info.rotation.y));  \
    if (!kOneBodyType && k == kRightBall) toe_r = vec2(info.offset.w, intBitsToFloat(info.rotation.y)); \
    if (k == kLeftBall) ball_rise.x = info.offset.y;                                             \
    if (k == kLeftTip) ball_rise.y = info.offset.y;                                              \
    if (k == kRightBall) ball_rise.z = info.offset.y;                                            \
    if (k == kRightTip) ball_rise.w = info.offset.y;                                             \
  }
  FK_JOINT(0) FK_JOINT(1) FK_JOINT(2) FK_JOINT(3) FK_JOINT(4) FK_JOINT(5) FK_JOINT(6) FK_JOINT(7)
  FK_JOINT(8) FK_JOINT(9) FK_JOINT(10) FK_JOINT(11) FK_JOINT(12) FK_JOINT(13) FK_JOINT(14) FK_JOINT(15)
  FK_JOINT(16) FK_JOINT(17) FK_JOINT(18) FK_JOINT(19) FK_JOINT(20) FK_JOINT(21) FK_JOINT(22) FK_JOINT(23)
  FK_JOINT(24) FK_JOINT(25) FK_JOINT(26) FK_JOINT(27) FK_JOINT(28) FK_JOINT(29) FK_JOINT(30) FK_JOINT(31)

  // The plants, in the unscaled pose: the size moves a world target to where it is drawn
  // (body_unscaled_ground: M^-1 = (I + (1 / w - 1) l l^T) / h on x/z).
  vec3 moved_l = vec3(0.0), moved_r = vec3(0.0);
  const vec4 plant_l = plants[2 * c], plant_r = plants[2 * c + 1];
  const vec2 lateral2 = vec2(lateral.x, lateral.z);
#define UNSCALED(t) (scaled ? control.xy + (((t) - control.xy) + (1.0 / body.width_scale - 1.0) * \
                                            dot(lateral2, (t) - control.xy) * lateral2) / h      \
                            : (t))
  if (kLeftHip >= 0 && plant_l.z > 0.0)
    moved_l = plant_leg(rot[max(kLeftHip, 0)], rot[max(kLeftKnee, 0)], pos[max(kLeftHip, 0)], pos[max(kLeftKnee, 0)],
                        pos[kLeftFoot], UNSCALED(plant_l.xy), plant_l.z);
  if (kRightHip >= 0 && plant_r.z > 0.0)
    moved_r = plant_leg(rot[max(kRightHip, 0)], rot[max(kRightKnee, 0)], pos[max(kRightHip, 0)],
                        pos[max(kRightKnee, 0)], pos[kRightFoot], UNSCALED(plant_r.xy), plant_r.z);
  // Every foot's ground contact and an unplanted foot's swing clearance (plants[].w; leg_ik.cpp:
  // clear_foot), in the unscaled pose. First the leg lifts the foot (reach_leg, after any plant:
  // moved_* holds the ankle's displacement) so that neither end of the sole (the type's heel and
  // toe) is below the ground, and by the clearance weight an ankle lower than the clearance above
  // its planted height; then the toe turns up about the lifted ankle so that the ball and tip
  // stay above their floors: a planted ankle's height plus their rest offsets (their heights when
  // the foot stands flat).
  const float ankle_floor = body.root_scale * P.ankle_height + body.root_offset;
  const vec4 floors = vec4(ankle_floor + ball_rise.x, ankle_floor + ball_rise.x + ball_rise.y,
                           ankle_floor + ball_rise.z, ankle_floor + ball_rise.z + ball_rise.w);
  if (kLeftHip >= 0) {
    float lift = 0.0;
    if (heel_l.x < 0.0)
      lift = max(lift, -(pos[kLeftFoot].y + moved_l.y + quat_rotate(rot[kLeftFoot], vec3(0.0, heel_l)).y));
    if (kLeftBall >= 0 && toe_l.x < 0.0)
      lift = max(lift, -(pos[max(kLeftBall, 0)].y + moved_l.y + quat_rotate(rot[max(kLeftBall, 0)], vec3(0.0, toe_l)).y));
    if (plant_l.w > 0.0) {
      const float ah = pos[kLeftFoot].y + moved_l.y - ankle_floor;
      lift = max(lift, plant_l.w * (soft_clearance(ah) - ah));
    }
    if (lift > 0.0)
      moved_l += reach_leg(rot[max(kLeftHip, 0)], rot[max(kLeftKnee, 0)], pos[max(kLeftHip, 0)], pos[max(kLeftKnee, 0)],
                           pos[kLeftFoot] + moved_l, pos[kLeftFoot] + moved_l + vec3(0.0, lift, 0.0));
  }
  if (kRightHip >= 0) {
    float lift = 0.0;
    if (heel_r.x < 0.0)
      lift = max(lift, -(pos[kRightFoot].y + moved_r.y + quat_rotate(rot[kRightFoot], vec3(0.0, heel_r)).y));
    if (kRightBall >= 0 && toe_r.x < 0.0)
      lift = max(lift, -(pos[max(kRightBall, 0)].y + moved_r.y + quat_rotate(rot[max(kRightBall, 0)], vec3(0.0, toe_r)).y));
    if (plant_r.w > 0.0) {
      const float ah = pos[kRightFoot].y + moved_r.y - ankle_floor;
      lift = max(lift, plant_r.w * (soft_clearance(ah) - ah));
    }
    if (lift > 0.0)
      moved_r += reach_leg(rot[max(kRightHip, 0)], rot[max(kRightKnee, 0)], pos[max(kRightHip, 0)],
                           pos[max(kRightKnee, 0)], pos[kRightFoot] + moved_r, pos[kRightFoot] + moved_r + vec3(0.0, lift, 0.0));
  }
  vec4 clear_l = vec4(0.0, 0.0, 0.0, 1.0), clear_r = vec4(0.0, 0.0, 0.0, 1.0);
  if (kLeftBall >= 0 && plant_l.w > 0.0)
    clear_l = clear_turn(pos[kLeftFoot] + moved_l, pos[max(kLeftBall, 0)] + moved_l,
                         pos[max(max(kLeftTip, kLeftBall), 0)] + moved_l, floors.x, floors.y, kLeftTip >= 0, plant_l.w);
  if (kRightBall >= 0 && plant_r.w > 0.0)
    clear_r = clear_turn(pos[kRightFoot] + moved_r, pos[max(kRightBall, 0)] + moved_r,
                         pos[max(max(kRightTip, kRightBall), 0)] + moved_r, floors.z, floors.w, kRightTip >= 0, plant_r.w);
  const bool cleared_l = clear_l.w < 1.0, cleared_r = clear_r.w < 1.0;
  const vec3 ankle_l = pos[kLeftFoot], ankle_r = pos[kRightFoot];
#define CLEAR_JOINT(k)                                                                           \
  if (k < kJoints) {                                                                             \
    if (cleared_l && below_l[k]) {                                                               \
      rot[k] = normalize(quat_mul(clear_l, rot[k]));                                             \
      pos[k] = ankle_l + quat_rotate(clear_l, pos[k] - ankle_l);                                 \
    }                                                                                            \
    if (cleared_r && below_r[k]) {                                                               \
      rot[k] = normalize(quat_mul(clear_r, rot[k]));                                             \
      pos[k] = ankle_r + quat_rotate(clear_r, pos[k] - ankle_r);                                 \
    }                                                                                            \
  }
  CLEAR_JOINT(0) CLEAR_JOINT(1) CLEAR_JOINT(2) CLEAR_JOINT(3) CLEAR_JOINT(4) CLEAR_JOINT(5) CLEAR_JOINT(6)
  CLEAR_JOINT(7) CLEAR_JOINT(8) CLEAR_JOINT(9) CLEAR_JOINT(10) CLEAR_JOINT(11) CLEAR_JOINT(12)
  CLEAR_JOINT(13) CLEAR_JOINT(14) CLEAR_JOINT(15) CLEAR_JOINT(16) CLEAR_JOINT(17) CLEAR_JOINT(18)
  CLEAR_JOINT(19) CLEAR_JOINT(20) CLEAR_JOINT(21) CLEAR_JOINT(22) CLEAR_JOINT(23) CLEAR_JOINT(24)
  CLEAR_JOINT(25) CLEAR_JOINT(26) CLEAR_JOINT(27) CLEAR_JOINT(28) CLEAR_JOINT(29) CLEAR_JOINT(30)
  CLEAR_JOINT(31)
  vec3 lfoot_drawn = lfoot, rfoot_drawn = rfoot;
#define SKIN_LEG(k)                                                                              \
  if (k < kJoints && LEG_JOINT(k)) {                                                             \
    JointInfo info;                                                                              \
    if (kOneBodyType) {                                                                          \
      TABLE_ENTRY(k, info)                                                                       \
    } else {                                                                                     \
      info = joints[body.joint_base + uint(k)];                                                  \
    }                                                                                            \
    const vec3 p = pos[k] + (below_l[k] ? moved_l : vec3(0.0)) + (below_r[k] ? moved_r : vec3(0.0)); \
    const vec3 placed = scaled ? ground + size * (p - ground) : p;                               \
    write_skin(c * J + uint(k), rot[k], placed, info, scaled, size);                             \
    if (k == kLeftFoot) lfoot_drawn = placed;                                                    \
    if (k == kRightFoot) rfoot_drawn = placed;                                                   \
  }
  SKIN_LEG(0) SKIN_LEG(1) SKIN_LEG(2) SKIN_LEG(3) SKIN_LEG(4) SKIN_LEG(5) SKIN_LEG(6) SKIN_LEG(7)
  SKIN_LEG(8) SKIN_LEG(9) SKIN_LEG(10) SKIN_LEG(11) SKIN_LEG(12) SKIN_LEG(13) SKIN_LEG(14) SKIN_LEG(15)
  SKIN_LEG(16) SKIN_LEG(17) SKIN_LEG(18) SKIN_LEG(19) SKIN_LEG(20) SKIN_LEG(21) SKIN_LEG(22) SKIN_LEG(23)
  SKIN_LEG(24) SKIN_LEG(25) SKIN_LEG(26) SKIN_LEG(27) SKIN_LEG(28) SKIN_LEG(29) SKIN_LEG(30) SKIN_LEG(31)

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
  const vec2 ld = lfoot_drawn.xz - control.xy, rd = rfoot_drawn.xz - control.xy;
  feedback[c].drawn = vec4(cs * ld.x - sn * ld.y, sn * ld.x + cs * ld.y, cs * rd.x - sn * rd.y, sn * rd.x + cs * rd.y);
  bounds[c] = vec4(centre, float(body.type));
}
