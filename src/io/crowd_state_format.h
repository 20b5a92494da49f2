#pragma once
// The state file's format, shared by its writer (crowd_state.cpp) and its reader
// (crowd_state_reader.cpp): the magic, the limits on its counts and values, and the checks both
// apply to a header, the character files, the bodies, the tints and a packed frame record.
// Internal to src/io/: the public interface is io/crowd_state.h.
#include <bit>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "io/crowd_state.h"

namespace crowdsynth::state_detail {

static_assert(std::endian::native == std::endian::little,
              "the state file is little-endian; add byte swapping");

inline constexpr char kMagic[8] = {'C', 'S', 'S', 'T', 'A', 'T', 'E', '1'};
// Limits (docs/farm.md): the scene parser's character limit, and generous bounds on the model's
// sizes and the frame count (10,000,000 frames: 92 hours at 30 fps).
inline constexpr uint32_t kMaxCharacters = 1000000, kMaxStyles = 64, kMaxSources = 64,
                          kMaxJoints = 1024;
inline constexpr uint64_t kMaxFrames = 10000000;
// Body types: far more than a scene names (one per distinct character file); paths: PATH_MAX.
// Sizes: the scene parser allows heights 0.25 .. 4 with +-50 % jitter and widths 1 +- 50 %; the
// file's bound (0, 100] only keeps the renderer's matrices finite.
inline constexpr uint32_t kMaxBodyTypes = 256, kMaxPathBytes = 4096;
inline constexpr float kMaxBodyScale = 100.0f;
inline constexpr float kMinCameraDistance =
    1e-3f;  // metres, as the scene parser's "position and target coincide"
// Frame values: positions within 1e6 m (the scene parser's coordinates stay within 1e5 and a
// walker covers < 1e4 m in its hour), headings within 1e6 rad (integrated, so they grow),
// cadences in [1e-3, 100] Hz (the model's cycles are 0.2-5 s, following scales them by <= 10),
// blend weights and oscillator states within 1e6 (they are O(1)): every product the renderer
// and the animation form from them stays far from float overflow.
inline constexpr float kMaxStateCoordinate = 1e6f, kMaxStateHeading = 1e6f, kMaxStateValue = 1e6f;
inline constexpr float kMinCadenceHz = 1e-3f, kMaxCadenceHz = 100.0f;

// Floats in one packed frame record: the camera (7), then per character the control (4), the
// blends (styles), the oscillators' y and y' (2 x sources) and, from version 4, the stride
// amplitude.
uint64_t floats_per_frame(const CrowdStateHeader& h);

// The checks below throw InputError "<source>: <what>" naming the failing field.
// Counts within the limits above and fps in [1, 1000].
void check_header(const CrowdStateHeader& h, const std::string& source);
// At most kMaxBodyTypes body types; each path 1 .. kMaxPathBytes bytes without a NUL.
void check_files(const CrowdStateBodies& b, const std::string& source);
// Character c's body: a type below `types`, scales in (0, kMaxBodyScale].
void check_body(const CrowdStateBody& b, size_t types, size_t c, const std::string& source);
// Character c's tint: finite.
void check_tint(const CrowdStateTint& t, size_t c, const std::string& source);
// Validates one packed frame record (floats_per_frame floats) of frame f.
void check_frame(const CrowdStateHeader& h, const float* r, uint64_t f, const std::string& source);

// Throws "<where>: checksum mismatch (...)" where stored != computed.
void check_crc(uint32_t stored, uint32_t computed, const std::string& where);
// The header's size in bytes for a file version (1 .. kCrowdStateVersion).
uint32_t header_bytes_of(uint32_t version);

// Appends v's bytes (little-endian) to out.
template <typename T>
inline void put(std::vector<uint8_t>& out, T v) {
  const auto* p = reinterpret_cast<const uint8_t*>(&v);
  out.insert(out.end(), p, p + sizeof(T));
}

// Reads a T from p's bytes (little-endian).
template <typename T>
inline T get(const uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}

}  // namespace crowdsynth::state_detail
