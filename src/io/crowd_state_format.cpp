#include "io/crowd_state_format.h"

#include <cmath>
#include <cstdio>

#include "base/input_error.h"

namespace crowdsynth::state_detail {

namespace {

std::string fmt(double v) {
  char s[40];
  std::snprintf(s, sizeof(s), "%.9g", v);
  return s;
}

std::string hex32(uint32_t v) {
  char s[11];
  std::snprintf(s, sizeof(s), "0x%08x", v);
  return s;
}

}  // namespace

uint64_t floats_per_frame(const CrowdStateHeader& h) {
  return 7 + uint64_t(h.characters) *
                 (4 + uint64_t(h.styles) + 2 * uint64_t(h.sources) + (h.version >= 4 ? 1 : 0) +
                  (h.version >= 7 ? 8 : h.version >= 5 ? 6 : 0));
}

void check_header(const CrowdStateHeader& h, const std::string& source) {
  auto range = [&](const char* name, uint64_t v, uint64_t lo, uint64_t hi) {
    if (v < lo || v > hi)
      throw InputError(source + ": " + name + " " + std::to_string(v) + " is out of range [" +
                       std::to_string(lo) + ", " + std::to_string(hi) + "]");
  };
  range("characters", h.characters, 1, kMaxCharacters);
  range("styles", h.styles, 1, kMaxStyles);
  range("sources", h.sources, 1, kMaxSources);
  range("joints", h.joints, 1, kMaxJoints);
  range("frames", h.frames, 1, kMaxFrames);
  if (!(h.fps >= 1.0 && h.fps <= 1000.0))
    throw InputError(source + ": fps " + fmt(h.fps) + " is not in [1, 1000]");
}

void check_files(const CrowdStateBodies& b, const std::string& source) {
  if (b.files.size() + 1 > kMaxBodyTypes)
    throw InputError(source + ": body types " + std::to_string(b.files.size() + 1) +
                     " is out of range [1, " + std::to_string(kMaxBodyTypes) + "]");
  for (size_t t = 0; t < b.files.size(); ++t) {
    const std::string& p = b.files[t].path;
    const std::string who = source + ": character files: body type " + std::to_string(t + 1) + ": ";
    if (p.empty() || p.size() > kMaxPathBytes)
      throw InputError(who + "path bytes " + std::to_string(p.size()) + " is out of range [1, " +
                       std::to_string(kMaxPathBytes) + "]");
    if (p.find('\0') != std::string::npos) throw InputError(who + "path contains a NUL byte");
  }
}

void check_body(const CrowdStateBody& b, size_t types, size_t c, const std::string& source) {
  const std::string who = source + ": bodies: character " + std::to_string(c) + ": ";
  if (b.type >= types)
    throw InputError(who + "type " + std::to_string(b.type) + " is not a body type (" +
                     std::to_string(types) + " types)");
  if (!(b.height_scale > 0.0f && b.height_scale <= kMaxBodyScale))
    throw InputError(who + "height scale " + fmt(b.height_scale) + " is not in (0, 100]");
  if (!(b.width_scale > 0.0f && b.width_scale <= kMaxBodyScale))
    throw InputError(who + "width scale " + fmt(b.width_scale) + " is not in (0, 100]");
}

void check_tint(const CrowdStateTint& t, size_t c, const std::string& source) {
  for (int k = 0; k < 4; ++k)
    if (!std::isfinite(t.upper[k]) || !std::isfinite(t.lower[k]))
      throw InputError(source + ": tints: character " + std::to_string(c) + ": not finite");
}

// Validates one packed frame record (floats_per_frame floats).
void check_frame(const CrowdStateHeader& h, const float* r, uint64_t f, const std::string& source) {
  const std::string where = source + ": frame " + std::to_string(f) + ": ";
  for (int k = 0; k < 7; ++k)
    if (!std::isfinite(r[k])) throw InputError(where + "camera: not finite");
  for (int k = 0; k < 6; ++k)
    if (std::abs(r[k]) > kMaxStateCoordinate)
      throw InputError(where + "camera: coordinate " + fmt(r[k]) + " is beyond +-1e6 m");
  const glm::vec3 pos(r[0], r[1], r[2]), target(r[3], r[4], r[5]);
  if (!(glm::length(pos - target) >= kMinCameraDistance))
    throw InputError(where + "camera: position and target coincide");
  if (!(r[6] > 0.0f && r[6] < 180.0f))
    throw InputError(where + "camera: fov " + fmt(r[6]) + " is not in (0, 180)");
  const size_t n = h.characters;
  const float* controls = r + 7;
  const float* blends = controls + 4 * n;
  const float* osc = blends + n * h.styles;
  for (size_t c = 0; c < n; ++c) {
    const std::string who = where + "character " + std::to_string(c) + ": ";
    for (int k = 0; k < 4; ++k)
      if (!std::isfinite(controls[4 * c + size_t(k)]))
        throw InputError(who + "control: not finite");
    for (int k = 0; k < 2; ++k)  // x and z
      if (std::abs(controls[4 * c + size_t(k)]) > kMaxStateCoordinate)
        throw InputError(who + "position " + fmt(controls[4 * c + size_t(k)]) +
                         " is beyond +-1e6 m");
    if (std::abs(controls[4 * c + 2]) > kMaxStateHeading)
      throw InputError(who + "heading " + fmt(controls[4 * c + 2]) + " is beyond +-1e6 rad");
    if (!(controls[4 * c + 3] > 0.0f))
      throw InputError(who + "cadence " + fmt(controls[4 * c + 3]) + " is not > 0");
    if (!(controls[4 * c + 3] >= kMinCadenceHz && controls[4 * c + 3] <= kMaxCadenceHz))
      throw InputError(who + "cadence " + fmt(controls[4 * c + 3]) + " Hz is not in [0.001, 100]");
    for (size_t s = 0; s < h.styles; ++s) {
      const float b = blends[c * h.styles + s];
      if (!std::isfinite(b) || b < 0.0f || b > kMaxStateValue)
        throw InputError(who + "blend " + fmt(b) + " is not a finite weight in [0, 1e6]");
    }
  }
  for (size_t i = 0; i < 2 * n * h.sources; ++i)
    if (!std::isfinite(osc[i]) || std::abs(osc[i]) > kMaxStateValue)
      throw InputError(where + "character " + std::to_string((i % (n * h.sources)) / h.sources) +
                       ": oscillator " + (i < n * h.sources ? "y" : "y'") +
                       " not finite or beyond +-1e6");
  if (h.version >= 4) {
    const float* gait = osc + 2 * n * h.sources;
    for (size_t c = 0; c < n; ++c)
      if (!(gait[c] >= 0.0f && gait[c] <= 1.0f))
        throw InputError(where + "character " + std::to_string(c) + ": stride amplitude " +
                         fmt(gait[c]) + " is not in [0, 1]");
  }
  if (h.version >= 5) {
    const float* plants = osc + 2 * n * h.sources + n;
    const size_t per_foot = h.version >= 7 ? 4 : 3;
    for (size_t c = 0; c < n; ++c)
      for (int f = 0; f < 2; ++f) {
        const float* p = plants + (2 * c + size_t(f)) * per_foot;
        const std::string who = where + "character " + std::to_string(c) + ": " + (f == 0 ? "left" : "right") +
                                " foot plant ";
        for (int k = 0; k < 2; ++k)
          if (!std::isfinite(p[k]) || std::abs(p[k]) > kMaxStateCoordinate)
            throw InputError(who + "target " + fmt(p[k]) + " is not finite or beyond +-1e6 m");
        const float low = h.version == 6 ? -1.0f : 0.0f;
        if (!(p[2] >= low && p[2] <= 1.0f))
          throw InputError(who + "weight " + fmt(p[2]) + (h.version == 6 ? " is not in [-1, 1]" : " is not in [0, 1]"));
        if (h.version >= 7 && !(p[3] >= 0.0f && p[3] <= 1.0f))
          throw InputError(who + "clearance " + fmt(p[3]) + " is not in [0, 1]");
      }
  }
}

void check_crc(uint32_t stored, uint32_t computed, const std::string& where) {
  if (stored != computed)
    throw InputError(where + ": checksum mismatch (stored " + hex32(stored) + ", computed " +
                     hex32(computed) + "): the file is damaged");
}

uint32_t header_bytes_of(uint32_t version) {
  return version == 1   ? kCrowdStateHeaderBytesV1
         : version == 2 ? kCrowdStateHeaderBytesV2
                        : kCrowdStateHeaderBytes;
}

}  // namespace crowdsynth::state_detail
