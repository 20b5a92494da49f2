#pragma once
// What the two glTF writers share (tinygltf models): the static character writer
// (gltf_character.cpp) and the animated crowd writer (gltf_animation.cpp) append their buffer
// data through add_accessor and colour their meshes with the same material. Internal to src/io;
// the reading side is io/gltf_accessor.h.
#include <cstddef>
#include <vector>

#include <tiny_gltf.h>

namespace crowdsynth::gltf_write {

constexpr int kU16 = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
              kU32 = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, kF32 = TINYGLTF_COMPONENT_TYPE_FLOAT;

// Appends `bytes` bytes at `data` to buffer 0 (which must exist) as a new, 4-byte aligned,
// tightly packed buffer view with `target` (0 = none, or TINYGLTF_TARGET_*), and an accessor of
// `count` elements of `type` (TINYGLTF_TYPE_*) x `component_type` over all of it, at offset 0.
// Returns the accessor index.
int add_accessor_bytes(tinygltf::Model& model, const void* data, size_t bytes, size_t count,
                       int component_type, int type, int target);

// add_accessor_bytes over all of `values`, one element per value (T is e.g. glm::vec3 for VEC3
// of kF32, glm::u16vec4 for VEC4 of kU16).
template <typename T>
int add_accessor(tinygltf::Model& model, const std::vector<T>& values, int component_type, int type,
                 int target) {
  return add_accessor_bytes(model, values.data(), values.size() * sizeof(T), values.size(),
                            component_type, type, target);
}

// The material of every exported mesh, named "vertex_color": a white base colour (the colours
// are the mesh's COLOR_0), metallic 0, roughness 0.8.
tinygltf::Material vertex_color_material();

}  // namespace crowdsynth::gltf_write
