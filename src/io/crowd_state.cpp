#include "io/crowd_state.h"

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "base/input_error.h"
#include "io/atomic_file.h"
#include "io/checksum.h"
#include "io/crowd_state_format.h"

namespace crowdsynth {

using namespace state_detail;

uint64_t crowd_state_frame_bytes(const CrowdStateHeader& h) {
  return 4 * floats_per_frame(h) + (h.version >= 3 ? 4 : 0);
}

uint64_t fnv1a64(std::span<const uint8_t> bytes, uint64_t seed) {
  uint64_t x = seed;
  for (uint8_t b : bytes) {
    x ^= b;
    x *= 0x100000001b3ull;
  }
  return x;
}

// --- writer ----------------------------------------------------------------------------------

namespace {

uint64_t file_table_bytes(const CrowdStateBodies& b) {
  uint64_t n = 0;
  for (const CrowdStateCharacterFile& f : b.files) n += 12 + f.path.size();
  return n;
}

// The writer's inputs checked against the header (version, tints, bodies); returns the bodies
// with the default one per character where none were given. InputError naming `source`.
CrowdStateBodies checked_writer_bodies(const CrowdStateHeader& header, std::span<const CrowdStateTint> tints,
                                       const CrowdStateBodies& bodies_in, const std::string& source) {
  check_header(header, source);
  if (header.version < 1 || header.version > kCrowdStateVersion)
    throw InputError(source + ": version " + std::to_string(header.version) +
                     " cannot be written (1 .. " + std::to_string(kCrowdStateVersion) + ")");
  if (tints.size() != header.characters)
    throw InputError(source + ": " + std::to_string(tints.size()) + " tints for " +
                     std::to_string(header.characters) + " characters");
  for (size_t c = 0; c < tints.size(); ++c) check_tint(tints[c], c, source);
  CrowdStateBodies bodies = bodies_in;
  if (bodies.characters.empty()) bodies.characters.resize(header.characters);
  if (bodies.characters.size() != header.characters)
    throw InputError(source + ": " + std::to_string(bodies.characters.size()) + " bodies for " +
                     std::to_string(header.characters) + " characters");
  check_files(bodies, source);
  for (size_t c = 0; c < bodies.characters.size(); ++c)
    check_body(bodies.characters[c], bodies.files.size() + 1, c, source);
  if (header.version == 1) {
    bool plain = bodies.files.empty();
    for (const CrowdStateBody& b : bodies.characters)
      plain = plain && b.type == 0 && b.height_scale == 1.0f && b.width_scale == 1.0f;
    if (!plain)
      throw InputError(source + ": version 1 carries no body types or sizes (write version 2)");
  }
  return bodies;
}

// The file's header bytes, up to (not including) version 3's checksums.
std::vector<uint8_t> encode_state_head(const CrowdStateHeader& header, const CrowdStateBodies& bodies) {
  std::vector<uint8_t> head(kMagic, kMagic + 8);
  put(head, header.version);
  put(head, header_bytes_of(header.version));
  put(head, header.characters);
  put(head, header.styles);
  put(head, header.sources);
  put(head, header.joints);
  put(head, header.frames);
  put(head, header.fps);
  put(head, header.model_fingerprint);
  put(head, header.scene_fingerprint);
  if (header.version >= 2) {
    put(head, uint32_t(bodies.files.size() + 1));
    put(head, uint32_t(file_table_bytes(bodies)));
  }
  return head;
}

// The bytes between the header and the first frame: tints, then (version 2 on) character files
// and bodies.
std::vector<uint8_t> encode_state_preamble(const CrowdStateHeader& header, std::span<const CrowdStateTint> tints,
                                           const CrowdStateBodies& bodies) {
  std::vector<uint8_t> preamble;
  for (const CrowdStateTint& t : tints) {
    for (int k = 0; k < 4; ++k) put(preamble, t.upper[k]);
    for (int k = 0; k < 4; ++k) put(preamble, t.lower[k]);
  }
  if (header.version >= 2) {
    for (const CrowdStateCharacterFile& f : bodies.files) {
      put(preamble, f.body_fingerprint);
      put(preamble, uint32_t(f.path.size()));
      preamble.insert(preamble.end(), f.path.begin(), f.path.end());
    }
    for (const CrowdStateBody& b : bodies.characters) {
      put(preamble, b.type);
      put(preamble, b.height_scale);
      put(preamble, b.width_scale);
    }
  }
  return preamble;
}

}  // namespace

CrowdStateWriter::CrowdStateWriter(std::filesystem::path path, const CrowdStateHeader& header,
                                   std::span<const CrowdStateTint> tints,
                                   const CrowdStateBodies& bodies_in)
    : path_(std::move(path)), header_(header) {
  const std::string source = path_.string();
  const CrowdStateBodies bodies = checked_writer_bodies(header, tints, bodies_in, source);
  check_replaceable_output(path_);
  tmp_ = path_;
  tmp_ += ".tmp";
  out_.open(tmp_, std::ios::binary | std::ios::trunc);
  if (!out_) throw std::runtime_error("cannot write " + tmp_.string() + ": " + std::strerror(errno));
  std::vector<uint8_t> head = encode_state_head(header, bodies);
  const std::vector<uint8_t> preamble = encode_state_preamble(header, tints, bodies);
  if (header.version >= 3) {
    put(head, crc32_of(preamble));
    put(head, crc32_of(head));
  }
  out_.write(reinterpret_cast<const char*>(head.data()), std::streamsize(head.size()));
  out_.write(reinterpret_cast<const char*>(preamble.data()), std::streamsize(preamble.size()));
  scratch_.resize(floats_per_frame(header));
}

CrowdStateWriter::~CrowdStateWriter() {
  if (finished_) return;
  out_.close();
  std::error_code ec;
  std::filesystem::remove(tmp_, ec);
}

void CrowdStateWriter::add(const CrowdStateFrame& frame) {
  const size_t n = header_.characters;
  if (added_ >= header_.frames)
    throw std::logic_error("state writer: more frames than the header's " +
                           std::to_string(header_.frames));
  if (frame.controls.size() != n || frame.blends.size() != n * header_.styles ||
      frame.y.size() != n * header_.sources || frame.ydot.size() != n * header_.sources ||
      (!frame.gait.empty() && frame.gait.size() != n) || (!frame.plants.empty() && frame.plants.size() != 8 * n))
    throw std::logic_error("state writer: frame sizes do not match the header");
  if (header_.version < 4)
    for (float g : frame.gait)
      if (g != 1.0f)
        throw std::logic_error("state writer: version " + std::to_string(header_.version) +
                               " cannot record a stride amplitude other than 1");
  for (size_t i = 0; i < frame.plants.size(); i += 4) {
    const float weight = frame.plants[i + 2], clear = frame.plants[i + 3];
    if (header_.version < 5 && weight != 0.0f)
      throw std::logic_error("state writer: version " + std::to_string(header_.version) +
                             " cannot record a foot plant");
    if (header_.version < 6 && clear != 0.0f)
      throw std::logic_error("state writer: version " + std::to_string(header_.version) +
                             " cannot record a swing clearance");
    if (header_.version < 7 && weight > 0.0f && clear > 0.0f)
      throw std::logic_error("state writer: version " + std::to_string(header_.version) +
                             " cannot record a swing clearance on a planted foot");
  }
  float* r = scratch_.data();
  for (int k = 0; k < 3; ++k) r[k] = frame.camera_position[k];
  for (int k = 0; k < 3; ++k) r[3 + k] = frame.camera_target[k];
  r[6] = frame.camera_fov_degrees;
  r += 7;
  std::memcpy(r, frame.controls.data(), n * sizeof(glm::vec4));
  r += 4 * n;
  std::memcpy(r, frame.blends.data(), frame.blends.size() * sizeof(float));
  r += frame.blends.size();
  std::memcpy(r, frame.y.data(), frame.y.size() * sizeof(float));
  r += frame.y.size();
  std::memcpy(r, frame.ydot.data(), frame.ydot.size() * sizeof(float));
  r += frame.ydot.size();
  if (header_.version >= 4) {
    if (frame.gait.empty())
      std::fill(r, r + n, 1.0f);
    else
      std::memcpy(r, frame.gait.data(), n * sizeof(float));
    r += n;
  }
  if (header_.version >= 7) {
    if (frame.plants.empty())
      std::fill(r, r + 8 * n, 0.0f);
    else
      std::memcpy(r, frame.plants.data(), 8 * n * sizeof(float));
  } else if (header_.version >= 5) {  // 3 floats a foot, a negative weight the clearance
    std::fill(r, r + 6 * n, 0.0f);
    for (size_t i = 0; i < 2 * n && !frame.plants.empty(); ++i) {
      const float* q = frame.plants.data() + 4 * i;
      r[3 * i] = q[0], r[3 * i + 1] = q[1], r[3 * i + 2] = q[2] > 0.0f ? q[2] : -q[3];
    }
  }
  check_frame(header_, scratch_.data(), added_, path_.string());
  out_.write(reinterpret_cast<const char*>(scratch_.data()),
             std::streamsize(scratch_.size() * sizeof(float)));
  if (header_.version >= 3) {
    const uint32_t crc = crc32_of(
        {reinterpret_cast<const uint8_t*>(scratch_.data()), scratch_.size() * sizeof(float)});
    out_.write(reinterpret_cast<const char*>(&crc), 4);
  }
  if (!out_)
    throw std::runtime_error("cannot write " + tmp_.string() + ": " + std::strerror(errno ? errno : EIO));
  ++added_;
}

void CrowdStateWriter::finish() {
  if (added_ != header_.frames)
    throw std::logic_error("state writer: " + std::to_string(added_) +
                           " frames added, the header says " + std::to_string(header_.frames));
  errno = 0;
  out_.close();
  if (!out_)
    throw std::runtime_error("cannot write " + tmp_.string() + ": " + std::strerror(errno ? errno : EIO));
  std::error_code ec;
  std::filesystem::rename(tmp_, path_, ec);
  if (ec)
    throw std::runtime_error("cannot rename " + tmp_.string() + " to " + path_.string() + ": " +
                             ec.message());
  finished_ = true;
}

}  // namespace crowdsynth
