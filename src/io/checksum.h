#pragma once
// The checksum of the model file's and the state file's sections: CRC-32 (the ISO-HDLC / zlib
// polynomial, computed by the system zlib). A CRC-32 detects every error burst of up to 32 bits,
// so any single damaged byte is caught for certain, not only with high probability.
#include <cstdint>
#include <span>

namespace crowdsynth {

// CRC-32 of `bytes`, continuing from `crc` (0 to start; pass the previous result to extend it
// over pieces: crc32_of(b, crc32_of(a)) == crc32_of(a + b)).
uint32_t crc32_of(std::span<const uint8_t> bytes, uint32_t crc = 0);

}  // namespace crowdsynth
