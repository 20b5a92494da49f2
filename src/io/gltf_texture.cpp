#include "io/gltf_texture.h"

#include <limits>
#include <sstream>

#include <stb_image.h>

#include "base/input_error.h"

namespace crowdsynth {

bool keep_encoded_gltf_image(tinygltf::Image* image, const int, std::string*, std::string*, int,
                             int, const unsigned char* bytes, int size, void*) {
  image->image.assign(bytes, bytes + size);
  image->width = image->height = 0;
  return true;
}

TextureImage decode_gltf_texture(const tinygltf::Model& m, int index, const std::string& file) {
  auto fail = [&](const auto&... what) {
    std::ostringstream s;
    s << file << ": ";
    (s << ... << what);
    throw InputError(s.str());
  };
  if (index < 0 || static_cast<size_t>(index) >= m.textures.size())
    fail("texture ", index, " is out of range (", m.textures.size(), " textures)");
  const int source = m.textures[index].source;
  if (source < 0 || static_cast<size_t>(source) >= m.images.size())
    fail("texture ", index, " refers to image ", source, " of ", m.images.size());
  const tinygltf::Image& image = m.images[source];
  std::vector<unsigned char> encoded = image.image;
  if (encoded.empty() && image.bufferView >= 0) {  // stored in a buffer view (GLB)
    if (static_cast<size_t>(image.bufferView) >= m.bufferViews.size())
      fail("image ", source, ": bufferView ", image.bufferView, " is out of range");
    const tinygltf::BufferView& v = m.bufferViews[image.bufferView];
    if (v.buffer < 0 || static_cast<size_t>(v.buffer) >= m.buffers.size() ||
        v.byteOffset > m.buffers[v.buffer].data.size() ||
        v.byteLength > m.buffers[v.buffer].data.size() - v.byteOffset)
      fail("image ", source, ": bufferView ", image.bufferView, " exceeds its buffer");
    const unsigned char* b = m.buffers[v.buffer].data.data() + v.byteOffset;
    encoded.assign(b, b + v.byteLength);
  }
  if (encoded.empty() || encoded.size() > size_t(std::numeric_limits<int>::max()))
    fail("image ", source, " has no data");
  int w = 0, h = 0, channels = 0;
  unsigned char* texels =
      stbi_load_from_memory(encoded.data(), static_cast<int>(encoded.size()), &w, &h, &channels, 4);
  if (!texels) fail("image ", source, " cannot be decoded: ", stbi_failure_reason());
  TextureImage out;
  out.width = static_cast<uint32_t>(w);
  out.height = static_cast<uint32_t>(h);
  out.rgba.assign(texels, texels + size_t(w) * size_t(h) * 4);
  stbi_image_free(texels);
  if (w > 16384 || h > 16384) fail("image ", source, " is ", w, "x", h, " (at most 16384x16384)");
  return out;
}

}  // namespace crowdsynth
