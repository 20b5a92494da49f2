#pragma once
// SPIR-V modules compiled from shaders/ at build time and embedded into the binary
// (cmake/embed_spirv.cmake). Names are the source file names, e.g. "character.vert".
#include <cstdint>
#include <span>
#include <string_view>

namespace crowdsynth::vk {

// The module's words, or an empty span when no shader of that name was built.
std::span<const uint32_t> spirv_module(std::string_view name);

}  // namespace crowdsynth::vk
