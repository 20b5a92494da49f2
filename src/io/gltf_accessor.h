#pragma once
// Bounds-checked reading of glTF accessors (tinygltf models), shared by the glTF character reader
// (gltf_character_load.cpp, gltf_attachments.cpp). Internal to src/io.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include <tiny_gltf.h>

#include "base/input_error.h"

namespace crowdsynth::gltf_read {

constexpr int kI8 = TINYGLTF_COMPONENT_TYPE_BYTE, kU8 = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
              kI16 = TINYGLTF_COMPONENT_TYPE_SHORT, kU16 = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
              kU32 = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, kF32 = TINYGLTF_COMPONENT_TYPE_FLOAT;

template <typename... Args>
std::string cat(const Args&... args) {
  std::ostringstream s;
  (s << ... << args);
  return s.str();
}

// Everything the reader throws is an InputError naming the file.
struct Reader {
  std::string file;
  const tinygltf::Model& model;

  template <typename... Args>
  [[noreturn]] void fail(const Args&... what) const {
    throw InputError(cat(file, ": ", what...));
  }
};

// Bytes per component of a glTF component type (0 for unknown types).
int component_size(int type);
// "SCALAR", "VEC3", ... for messages.
const char* type_name(int type);

// A bounds-checked view of an accessor's elements, read as floats (normalized integers scaled).
struct AccessorView {
  const unsigned char* data = nullptr;
  size_t stride = 0, count = 0;
  int components = 0, component_type = 0;
  bool normalized = false;

  float get(size_t element, int component) const {
    const unsigned char* p = data + element * stride + component * component_size(component_type);
    auto load = [p](auto v) {
      std::memcpy(&v, p, sizeof(v));
      return v;
    };
    switch (component_type) {
      case kF32:
        return load(0.0f);
      case kU8:
        return normalized ? *p / 255.0f : *p;
      case kI8:
        return normalized ? std::max(static_cast<int8_t>(*p) / 127.0f, -1.0f)
                          : static_cast<int8_t>(*p);
      case kU16:
        return normalized ? load(uint16_t{0}) / 65535.0f : load(uint16_t{0});
      case kI16:
        return normalized ? std::max(load(int16_t{0}) / 32767.0f, -1.0f) : load(int16_t{0});
      default:
        return static_cast<float>(load(uint32_t{0}));
    }
  }
  uint32_t index(size_t element) const {
    uint32_t v = 0;
    std::memcpy(&v, data + element * stride, component_size(component_type));  // little endian
    return v;
  }
};

// `what` names the use (e.g. "mesh 2 primitive 0 POSITION"); `types` and `component_types` list
// what is allowed; `normalized` 1 requires normalized integers, 0 forbids them, -1 accepts both.
AccessorView view_accessor(const Reader& r, int index, const std::string& what,
                           std::vector<int> types, std::vector<int> component_types,
                           int normalized = -1);

}  // namespace crowdsynth::gltf_read
