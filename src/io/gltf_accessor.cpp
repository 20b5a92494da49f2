#include "io/gltf_accessor.h"

#include <algorithm>

namespace crowdsynth::gltf_read {

int component_size(int type) {
  return type == kI8 || type == kU8     ? 1
         : type == kI16 || type == kU16 ? 2
         : type == kU32 || type == kF32 ? 4
                                        : 0;
}

const char* type_name(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return "SCALAR";
    case TINYGLTF_TYPE_VEC2:
      return "VEC2";
    case TINYGLTF_TYPE_VEC3:
      return "VEC3";
    case TINYGLTF_TYPE_VEC4:
      return "VEC4";
    case TINYGLTF_TYPE_MAT2:
      return "MAT2";
    case TINYGLTF_TYPE_MAT3:
      return "MAT3";
    case TINYGLTF_TYPE_MAT4:
      return "MAT4";
    default:
      return "unknown";
  }
}

// `what` names the use (e.g. "mesh 2 primitive 0 POSITION"); `types` and `component_types` list
// what is allowed; `normalized` 1 requires normalized integers, 0 forbids them, -1 accepts both.
AccessorView view_accessor(const Reader& r, int index, const std::string& what,
                           std::vector<int> types, std::vector<int> component_types,
                           int normalized) {
  const auto& m = r.model;
  if (index < 0 || static_cast<size_t>(index) >= m.accessors.size())
    r.fail(what, ": accessor ", index, " is out of range (the file has ", m.accessors.size(),
           " accessors)");
  const tinygltf::Accessor& a = m.accessors[index];
  const std::string name = cat(what, " (accessor ", index, ")");
  if (a.sparse.isSparse) r.fail(name, ": sparse accessors are not supported");
  if (std::find(types.begin(), types.end(), a.type) == types.end())
    r.fail(name, ": unexpected accessor type ", type_name(a.type));
  if (std::find(component_types.begin(), component_types.end(), a.componentType) ==
      component_types.end())
    r.fail(name, ": unexpected component type ", a.componentType);
  if (normalized == 1 && !a.normalized && a.componentType != kF32)
    r.fail(name, ": integer components must be normalized");
  if (normalized == 0 && a.normalized) r.fail(name, ": components must not be normalized");
  if (a.count == 0) r.fail(name, ": count is 0");
  if (a.bufferView < 0 || static_cast<size_t>(a.bufferView) >= m.bufferViews.size())
    r.fail(name, ": bufferView ", a.bufferView, " is out of range (the file has ",
           m.bufferViews.size(), " buffer views)");
  const tinygltf::BufferView& v = m.bufferViews[a.bufferView];
  if (v.buffer < 0 || static_cast<size_t>(v.buffer) >= m.buffers.size())
    r.fail(name, ": bufferView ", a.bufferView, " refers to buffer ", v.buffer, " of ",
           m.buffers.size());
  const size_t buffer_size = m.buffers[v.buffer].data.size();
  if (v.byteOffset > buffer_size || v.byteLength > buffer_size - v.byteOffset)
    r.fail(name, ": bufferView ", a.bufferView, " (offset ", v.byteOffset, ", length ",
           v.byteLength, ") exceeds its buffer of ", buffer_size, " bytes");
  AccessorView out;
  // SCALAR, VECn (n = 2..4) or MAT4: the only types any caller allows.
  out.components = a.type == TINYGLTF_TYPE_SCALAR ? 1 : a.type == TINYGLTF_TYPE_MAT4 ? 16 : a.type;
  const size_t element = static_cast<size_t>(out.components) * component_size(a.componentType);
  out.stride = v.byteStride ? v.byteStride : element;
  if (out.stride < element)
    r.fail(name, ": byteStride ", out.stride, " is smaller than an element (", element, " bytes)");
  // byteOffset + stride * (count - 1) + element <= byteLength, without overflow.
  const size_t room = v.byteLength;
  if (a.byteOffset > room || a.count - 1 > (room - a.byteOffset) / out.stride ||
      (a.count - 1) * out.stride + element > room - a.byteOffset)
    r.fail(name, ": ", a.count, " elements at offset ", a.byteOffset, " exceed bufferView ",
           a.bufferView, " (", room, " bytes)");
  out.data = m.buffers[v.buffer].data.data() + v.byteOffset + a.byteOffset;
  out.count = a.count;
  out.component_type = a.componentType;
  out.normalized = a.normalized;
  return out;
}

}  // namespace crowdsynth::gltf_read
