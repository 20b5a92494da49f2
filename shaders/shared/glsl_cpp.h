// Lets one header declare GPU structs for both GLSL (std430/std140) and C++.
// In C++ the GLSL types map onto GLM types of identical size and alignment as long as the
// structs use only scalars, vec4, uvec4 and mat4 (no bare vec3): HOUSE_STYLE "GPU interface".
#ifndef CROWDSYNTH_GLSL_CPP_H
#define CROWDSYNTH_GLSL_CPP_H
#ifdef __cplusplus
#include <cstddef>
#include <cstdint>
#include <glm/glm.hpp>
namespace crowdsynth::gpu {
using uint = uint32_t;
using vec2 = glm::vec2;
using vec4 = glm::vec4;
using uvec4 = glm::uvec4;
using ivec4 = glm::ivec4;
using mat4 = glm::mat4;
}  // namespace crowdsynth::gpu
#define GPU_NAMESPACE_BEGIN namespace crowdsynth::gpu {
#define GPU_NAMESPACE_END }
#define GPU_CONST(type, name, value) inline constexpr type name = value
#else
#define GPU_NAMESPACE_BEGIN
#define GPU_NAMESPACE_END
#define GPU_CONST(type, name, value) const type name = value
#endif
#endif
