#pragma once
// Recording selected characters of a scene run as keyframed joint motion, for export
// (io/gltf_animation.h): which simulation steps become keyframes, and each character's local
// joint rotations and root position at those steps.
#include <cstdint>
#include <span>
#include <vector>

#include "crowd/scene_runner.h"
#include "io/gltf_animation.h"

namespace crowdsynth {

// Keyframe k = 0 .. round(seconds * fps) lies on simulation step steps[k] = round(k / (fps dt)),
// at times[k] = steps[k] dt seconds: exactly k / fps when fps divides the step rate 1 / dt (the
// default 60 Hz scene step and 30, 20, 15, ... fps), otherwise within dt / 2 of it. So there are
// round(seconds * fps) + 1 keyframes, the first at 0 and the last at (about) `seconds`, and the
// animation is the simulation itself, not an interpolation of it.
struct SceneKeyframes {
  std::vector<int64_t> steps;
  std::vector<float> times;
};

// Throws std::invalid_argument when dt, seconds or fps is not positive and finite, or fps is above
// the step rate 1 / dt (keyframes would repeat steps).
SceneKeyframes scene_keyframes(double dt, double seconds, double fps);

// Steps `runner` (a SceneRunner on the CPU animation, at or before steps[0]) through the
// keyframes and records characters[i] (indices into the scene) as track i, named "c<index>",
// with the character's clothing tints. Local rotations are recovered from the CPU animation's
// world joint matrices (CpuCrowdAnimation::world_joints: rotation R_j and translation only, so
// local_j = R_parent^T R_j exactly up to float rounding); the root position is the root joint's
// world translation. A character of height scale h (anim/crowd_bodies.h) gets scale h, its
// rotations with the scale divided out (so FK with offsets x h about the root reproduces its
// world joints). Throws std::invalid_argument when the runner has no CPU
// animation, a character index is out of range, the runner is already past the first keyframe,
// or a chosen character has a width scale other than 1 (non-uniform).
std::vector<GltfCharacterTrack> record_scene(SceneRunner& runner, std::span<const int> characters,
                                             const SceneKeyframes& keys);

}  // namespace crowdsynth
