// Buffers, bindings and push constants of the GPU crowd animation passes (shaders/anim_*.comp),
// shared with src/anim/gpu_animation_layout.cpp (which builds the data) and
// src/gpu/gpu_crowd_animation.cpp. Per-character state is structure-of-arrays, index
// c * sources + j for oscillators, c * dof_count + d for DOFs, c * joint_count + k for joints.
#ifndef CROWDSYNTH_ANIM_LAYOUT_H
#define CROWDSYNTH_ANIM_LAYOUT_H
#include "shared/glsl_cpp.h"

GPU_NAMESPACE_BEGIN

GPU_CONST(uint, kAnimWorkgroup, 64);     // local_size_x of every animation pass
GPU_CONST(uint, kAnimMaxSources, 8);     // oscillators per character
GPU_CONST(uint, kAnimMaxStyles, 8);      // style blend weights per character
GPU_CONST(uint, kAnimMaxJoints, 32);     // skeleton joints (FK keeps them in registers)
// The style data and the joint tables are uniform buffers: lavapipe (Mesa 22.3) reads a storage
// buffer one lane at a time with a bounds check per component, a uniform buffer with one gather
// per component (8 lanes) or one scalar load at a constant offset. Moving them there took the mix
// pass from 68 to 58 ms and FK from 63 to 47 ms at 100,000 characters (tools/anim_pass_bench).
// Declared sizes: 64 KiB each; the device's maxUniformBufferRange (checked at creation) may be
// smaller.
GPU_CONST(uint, kAnimMaxStyleData, 4096);  // vec4s of style data
GPU_CONST(uint, kAnimMaxJointInfos, 819);  // JointInfo entries (all body types' joint tables)

// Set 0 bindings (one set for all passes).
GPU_CONST(uint, kAnimBindingParams, 0);     // AnimParams (UBO)
GPU_CONST(uint, kAnimBindingControls, 1);   // vec4 controls[c] = (x, z, heading, cadence Hz)
GPU_CONST(uint, kAnimBindingBlends, 2);     // float blends[c * styles + s]
GPU_CONST(uint, kAnimBindingState, 3);      // float y[c*S+j], then v[...] (2 * characters * S)
GPU_CONST(uint, kAnimBindingStageA, 4);     // RK4 stage state ping (y then v), coupled path
GPU_CONST(uint, kAnimBindingStageB, 5);     // RK4 stage state pong
GPU_CONST(uint, kAnimBindingSums, 6);       // RK4 accumulators (y then v), coupled path
GPU_CONST(uint, kAnimBindingGraph, 7);      // int offsets[characters + 1], then neighbours[]
GPU_CONST(uint, kAnimBindingEdgeWeights, 8);  // float weights[] (one per neighbour entry)
// DOF groups: one vec4 per joint with DOFs, xyz = its rotation vector, w of the root's group = the
// root height (see anim/gpu_animation_layout.h). Fixed DOFs are means with zero weights.
GPU_CONST(uint, kAnimBindingStyleData, 9);  // UBO: vec4 weights[(s * groups + g) * S + j], then means[s * groups + g]
GPU_CONST(uint, kAnimBindingLut, 10);       // sampler2DArray, RGBA32F, layer j * groups + g: the maps of group g
GPU_CONST(uint, kAnimBindingBodies, 11);    // CharacterBodyGpu bodies[c] (anim/crowd_bodies.h)
GPU_CONST(uint, kAnimBindingDofs, 12);      // vec4 dofs[c * groups + g]
GPU_CONST(uint, kAnimBindingJoints, 13);    // UBO: JointInfo joints[type * joint_count + k]: one table per body type
GPU_CONST(uint, kAnimBindingSkins, 14);     // SkinMatrix skins[c * joint_count + k]
GPU_CONST(uint, kAnimBindingFeedback, 15);  // FeedbackGpu feedback[c]
GPU_CONST(uint, kAnimBindingBounds, 16);    // vec4 bounds[c] = (pelvis world xyz, body type as float)
GPU_CONST(uint, kAnimBindingGaits, 17);     // float gaits[c]: stride amplitude in [0, 1] (CharacterControl::gait)
GPU_CONST(uint, kAnimBindingPlants, 18);    // vec4 plants[2 c + foot] = (target x, target z, weight, clear) (CharacterControl::plant)

struct AnimParams {
  uint characters;
  uint sources;
  uint styles;
  uint learned;       // learned DOFs
  uint groups;        // DOF groups (joints with DOFs)
  uint joint_count;
  uint lut_resolution;
  uint coupled;       // 1: between-character coupling over the graph (staged RK4 path)
  float lut_extent;
  float lut_amplitude;   // A
  float w0_per_hz;       // 2 pi period_factor: w0 = w0_per_hz * cadence
  float lambda;
  float k;
  float alpha;
  float beta;
  float dt;
  float stance_height;   // canonical stance threshold (per character: CharacterBodyGpu)
  uint left_foot;        // joint index of the left ankle
  uint right_foot;
  uint weighted;         // 1: per-edge weights present
  uint root_height_dof;  // group + 1 whose w is the root height, 0 = fixed at root_height_fill
  uint root_joint;       // joint whose rotation is yaw(heading) * exp(root rotation vector)
  float root_height_fill;
  float ankle_height;    // a planted ankle's height (ContactRule::ankle_height; the swing clearance's floor)
};

// Per joint: parent, local offset, and where its rotation vector is.
struct JointInfo {
  // xyz metres (rest translation relative to the parent); w: on an ankle, its body type's heel y
  // (BodyType::heel, 0: none), on a ball its toe y (BodyType::toe, 0: none), else 0
  vec4 offset;
  // x: DOF group + 1 of the joint's rotation vector (0 = none, identity); y: on an ankle, the
  // heel's z, on a ball the toe's z (float bits), else 0; z unused; w = parent (-1 root)
  ivec4 rotation;
  vec4 inverse_bind[3];  // affine rows of the joint's inverse bind matrix
};

// Per character: its body type's joint table, size and root height map (CrowdBodies, the CPU
// twin's body_root_height / body_stance_height / body_scale_matrix).
struct CharacterBodyGpu {
  uint joint_base;      // first JointInfo of the type: type * joint_count
  uint type;            // body type (the renderer's mesh), written to bounds[c].w
  float height_scale;   // size: diag(h w, h, h) in the heading frame about the ground point
  float width_scale;
  float root_scale;     // root height = root_scale * animated height + root_offset
  float root_offset;
  float stance_height;  // the character's stance threshold (metres, ankle height)
  uint scaled;          // 1 when height_scale or width_scale != 1
};

struct FeedbackGpu {
  vec4 left_foot;     // xyz heading frame, w = phase (cycles): the ankle as the model poses it
  vec4 right_foot;    // xyz heading frame, w = contacts bits (as float)
  vec4 drawn;         // the ankles' ground points as drawn (plants applied): left x, z, right x, z
};

struct OscillatorPush {
  uint substeps;   // fused path: substeps to run
  uint stage;      // staged path: RK4 stage 0..3
  float coupling_strength;  // staged path: every edge weight (1 where unweighted) times this
  uint pad1;
};

GPU_NAMESPACE_END

#endif
