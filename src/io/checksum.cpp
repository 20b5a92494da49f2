#include "io/checksum.h"

#include <zlib.h>

namespace crowdsynth {

uint32_t crc32_of(std::span<const uint8_t> bytes, uint32_t crc) {
  // crc32_z takes a size_t length (zlib >= 1.2.9), so no piece is split at 4 GiB.
  return static_cast<uint32_t>(crc32_z(crc, bytes.data(), bytes.size()));
}

}  // namespace crowdsynth
