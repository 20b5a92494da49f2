#pragma once
// Textures of glTF files read by gltf_character_load.cpp (tinygltf): tinygltf keeps every image
// encoded, and only the base-colour texture a character uses is decoded (stb_image).
#include <string>

#include <tiny_gltf.h>

#include "anim/texture_image.h"

namespace crowdsynth {

// tinygltf image loader callback: stores the encoded bytes in image->image (width = height = 0
// marks them encoded) instead of decoding. Never fails.
bool keep_encoded_gltf_image(tinygltf::Image* image, const int index, std::string* err,
                             std::string* warn, int req_width, int req_height,
                             const unsigned char* bytes, int size, void* user);

// Decodes texture `index` of `model` (its image: kept by keep_encoded_gltf_image, or in a buffer
// view for GLB) to RGBA8. Throws InputError naming `file` when the texture, image or buffer view
// is out of range, the image has no data or does not decode (PNG, JPEG, ...), or is larger than
// 16384 x 16384.
TextureImage decode_gltf_texture(const tinygltf::Model& model, int index, const std::string& file);

}  // namespace crowdsynth
