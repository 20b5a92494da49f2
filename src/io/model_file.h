#pragma once
// The versioned model file (*.csm): the only thing the offline learner and the runtime share.
//
// Layout, all little-endian (version 2; version 1 is still read, see below):
//   header   8 bytes magic "CSYNMODL", u32 version (kModelFileVersion), u32 section count,
//            u32 CRC-32 of the 16 bytes before it
//   section  u32 tag (4 ASCII chars), u32 CRC-32 (io/checksum.h) of the section's other bytes (tag,
//            size, payload, padding), u64 payload bytes, payload, zero padding to a multiple of 4
//            bytes
// Version 1 is the same without the header's checksum and with a u32 flags word (0) in the place
// of each section's checksum: nothing in it is checked against damage beyond its values' ranges.
// Sections (each once; unknown tags are skipped so a newer writer's extras do not break an older
// reader of the same version; a reader rejects versions it does not know):
//   SKEL  u32 joints; per joint: i32 parent, f32 offset xyz (m), u8 end site, u16 name length, name
//   DOFS  u32 count; per DOF: u8 kind, i32 joint, u8 axis, u8 learned, f32 fill
//   SRCS  u32 sources n, u32 samples T, f32 samples[n*T], f32 delays[learned*n] (samples)
//   STYL  u32 styles; per style: u16 name length, name, f32 cycle duration, speed, curvature,
//         left contact begin/end, right contact begin/end, f32 means[learned], weights[learned*n]
//   OSCI  f64 lambda, k, w0 (rad/s), alpha, beta, dt (s)
//   LUTS  u32 resolution, f32 extent, amplitude, period factor, f32 data[learned*n*res^2]
//         (optional: a model without it has no baked maps)
//   PROV  u32 length, UTF-8 JSON                                                    (provenance)
// The loader checks magic, version, checksums (a damaged byte is refused naming the header or the
// section), section bounds, sizes, counts (limits in model_file.cpp)
// and every value (SynergyModel::validate), and names the file and the section in its errors.
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "anim/synergy_model.h"

namespace crowdsynth {

inline constexpr uint32_t kModelFileVersion = 2;

// Serializes a validated model (InputError if it is not valid).
std::vector<uint8_t> encode_model(const SynergyModel& model);
// Parses bytes; `source` names the file in messages. Throws InputError.
SynergyModel decode_model(std::span<const uint8_t> bytes, const std::string& source);

// Writes atomically (temporary name + rename). Throws std::runtime_error on I/O failure.
void save_model(const std::filesystem::path& path, const SynergyModel& model);
// Reads and decodes; InputError for unreadable, truncated or invalid files.
SynergyModel load_model(const std::filesystem::path& path);

}  // namespace crowdsynth
