#pragma once
// Forward kinematics on the CPU: local joint transforms -> world joint matrices. This is the
// reference the GPU FK pass is tested against.
#include <span>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "anim/skeleton.h"

namespace crowdsynth {

// world[i] = world[parent] * T(local_translations[i]) * R(local_rotations[i]); the root's parent
// is `root_transform`. local_translations usually equals skeleton.offsets (with the root's
// translation replaced by the animated one). All spans have skeleton.joint_count() entries
// (checked by assert); nothing is allocated.
void forward_kinematics(const Skeleton& skeleton, std::span<const glm::quat> local_rotations,
                        std::span<const glm::vec3> local_translations,
                        const glm::mat4& root_transform, std::span<glm::mat4> world);

// Rest pose world matrices (all rotations identity, translations = offsets).
void rest_pose(const Skeleton& skeleton, std::span<glm::mat4> world);
// The joints' rest positions (the translations of rest_pose).
std::vector<glm::vec3> rest_positions(const Skeleton& skeleton);

}  // namespace crowdsynth
