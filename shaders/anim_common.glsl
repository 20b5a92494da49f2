// Declarations shared by the animation passes (shaders/anim_*.comp): every pass binds the same
// set (shaders/shared/anim_layout.h) and uses the buffers it needs.
layout(local_size_x = kAnimWorkgroup) in;

layout(std140, set = 0, binding = kAnimBindingParams) uniform ParamBlock { AnimParams P; };
layout(std430, set = 0, binding = kAnimBindingControls) readonly buffer Controls { vec4 controls[]; };
layout(std430, set = 0, binding = kAnimBindingBlends) readonly buffer Blends { float blends[]; };
layout(std430, set = 0, binding = kAnimBindingState) buffer State { float state[]; };
layout(std430, set = 0, binding = kAnimBindingStageA) buffer StageA { float stage_a[]; };
layout(std430, set = 0, binding = kAnimBindingStageB) buffer StageB { float stage_b[]; };
layout(std430, set = 0, binding = kAnimBindingSums) buffer Sums { float sums[]; };
layout(std430, set = 0, binding = kAnimBindingGraph) readonly buffer Graph { int graph[]; };
layout(std430, set = 0, binding = kAnimBindingEdgeWeights) readonly buffer EdgeWeights { float edge_weights[]; };
layout(std140, set = 0, binding = kAnimBindingStyleData) uniform StyleData { vec4 style_data[kAnimMaxStyleData]; };
layout(set = 0, binding = kAnimBindingLut) uniform sampler2DArray lut;
layout(std430, set = 0, binding = kAnimBindingBodies) readonly buffer Bodies { CharacterBodyGpu bodies[]; };
layout(std430, set = 0, binding = kAnimBindingDofs) buffer Dofs { vec4 dofs[]; };
layout(std140, set = 0, binding = kAnimBindingJoints) uniform Joints { JointInfo joints[kAnimMaxJointInfos]; };
layout(std430, set = 0, binding = kAnimBindingSkins) writeonly buffer Skins { SkinMatrix skins[]; };
layout(std430, set = 0, binding = kAnimBindingFeedback) writeonly buffer Feedback { FeedbackGpu feedback[]; };
layout(std430, set = 0, binding = kAnimBindingBounds) writeonly buffer Bounds { vec4 bounds[]; };
layout(std430, set = 0, binding = kAnimBindingGaits) readonly buffer Gaits { float gaits[]; };

// The oscillator's w0 from the control's cadence (the CPU: CpuCrowdAnimation::step).
float character_w0(uint c) { return P.w0_per_hz * controls[c].w; }
