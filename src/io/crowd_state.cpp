#include "io/crowd_state.h"

#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "base/input_error.h"
#include "io/atomic_file.h"
#include "io/checksum.h"
#include "io/input_file.h"

namespace crowdsynth {

static_assert(std::endian::native == std::endian::little,
              "the state file is little-endian; add byte swapping");

namespace {

constexpr char kMagic[8] = {'C', 'S', 'S', 'T', 'A', 'T', 'E', '1'};
// Limits (docs/farm.md): the scene parser's character limit, and generous bounds on the model's
// sizes and the frame count (10,000,000 frames: 92 hours at 30 fps).
constexpr uint32_t kMaxCharacters = 1000000, kMaxStyles = 64, kMaxSources = 64, kMaxJoints = 1024;
constexpr uint64_t kMaxFrames = 10000000;
// Body types: far more than a scene names (one per distinct character file); paths: PATH_MAX.
// Sizes: the scene parser allows heights 0.25 .. 4 with +-50 % jitter and widths 1 +- 50 %; the
// file's bound (0, 100] only keeps the renderer's matrices finite.
constexpr uint32_t kMaxBodyTypes = 256, kMaxPathBytes = 4096;
constexpr float kMaxBodyScale = 100.0f;
constexpr float kMinCameraDistance =
    1e-3f;  // metres, as the scene parser's "position and target coincide"
// Frame values: positions within 1e6 m (the scene parser's coordinates stay within 1e5 and a
// walker covers < 1e4 m in its hour), headings within 1e6 rad (integrated, so they grow),
// cadences in [1e-3, 100] Hz (the model's cycles are 0.2-5 s, following scales them by <= 10),
// blend weights and oscillator states within 1e6 (they are O(1)): every product the renderer
// and the animation form from them stays far from float overflow.
constexpr float kMaxStateCoordinate = 1e6f, kMaxStateHeading = 1e6f, kMaxStateValue = 1e6f;
constexpr float kMinCadenceHz = 1e-3f, kMaxCadenceHz = 100.0f;

std::string fmt(double v) {
  char s[40];
  std::snprintf(s, sizeof(s), "%.9g", v);
  return s;
}

uint64_t floats_per_frame(const CrowdStateHeader& h) {
  return 7 + uint64_t(h.characters) * (4 + uint64_t(h.styles) + 2 * uint64_t(h.sources) + (h.version >= 4 ? 1 : 0));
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

uint64_t file_table_bytes(const CrowdStateBodies& b) {
  uint64_t n = 0;
  for (const CrowdStateCharacterFile& f : b.files) n += 12 + f.path.size();
  return n;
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
        throw InputError(where + "character " + std::to_string(c) + ": stride amplitude " + fmt(gait[c]) +
                         " is not in [0, 1]");
  }
}

template <typename T>
void put(std::vector<uint8_t>& out, T v) {
  const auto* p = reinterpret_cast<const uint8_t*>(&v);
  out.insert(out.end(), p, p + sizeof(T));
}

std::string hex32(uint32_t v) {
  char s[11];
  std::snprintf(s, sizeof(s), "0x%08x", v);
  return s;
}

void check_crc(uint32_t stored, uint32_t computed, const std::string& where) {
  if (stored != computed)
    throw InputError(where + ": checksum mismatch (stored " + hex32(stored) + ", computed " +
                     hex32(computed) + "): the file is damaged");
}

uint32_t header_bytes_of(uint32_t version) {
  return version == 1 ? kCrowdStateHeaderBytesV1
                      : version == 2 ? kCrowdStateHeaderBytesV2 : kCrowdStateHeaderBytes;
}

template <typename T>
T get(const uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}

}  // namespace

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
      (!frame.gait.empty() && frame.gait.size() != n))
    throw std::logic_error("state writer: frame sizes do not match the header");
  if (header_.version < 4)
    for (float g : frame.gait)
      if (g != 1.0f)
        throw std::logic_error("state writer: version " + std::to_string(header_.version) +
                               " cannot record a stride amplitude other than 1");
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

// --- reader ----------------------------------------------------------------------------------

class CrowdStateReader::Bytes {
 public:
  virtual ~Bytes() = default;
  virtual uint64_t size() const = 0;
  // Reads n bytes at offset (offset + n <= size()).
  virtual void read(uint64_t offset, size_t n, void* dst) = 0;
};

namespace {

class MemoryBytes final : public CrowdStateReader::Bytes {
 public:
  explicit MemoryBytes(std::span<const uint8_t> b) : b_(b) {}
  uint64_t size() const override { return b_.size(); }
  void read(uint64_t offset, size_t n, void* dst) override {
    std::memcpy(dst, b_.data() + offset, n);
  }

 private:
  std::span<const uint8_t> b_;
};

class FileBytes final : public CrowdStateReader::Bytes {
 public:
  // A state file is read in pieces (frames on demand), so only its kind is checked here: a FIFO
  // would block the seek and a device has no end; the format's own sizes bound what is read.
  explicit FileBytes(const std::filesystem::path& path)
      : path_(path.string()),
        in_((check_input_file(path, "state file", std::numeric_limits<uintmax_t>::max()), path), std::ios::binary) {
    if (!in_) throw InputError(path_ + ": cannot open state file");
    in_.seekg(0, std::ios::end);
    const std::streamoff end = in_.tellg();
    if (end < 0) throw InputError(path_ + ": cannot read state file");
    size_ = uint64_t(end);
  }
  uint64_t size() const override { return size_; }
  void read(uint64_t offset, size_t n, void* dst) override {
    in_.seekg(std::streamoff(offset));
    in_.read(static_cast<char*>(dst), std::streamsize(n));
    if (!in_) throw InputError(path_ + ": cannot read state file");
  }

 private:
  std::string path_;
  std::ifstream in_;
  uint64_t size_ = 0;
};

}  // namespace

CrowdStateReader::CrowdStateReader(const std::filesystem::path& path)
    : source_(path.string()), bytes_(std::make_unique<FileBytes>(path)) {
  open();
}

CrowdStateReader::CrowdStateReader(std::span<const uint8_t> bytes, std::string source)
    : source_(std::move(source)), bytes_(std::make_unique<MemoryBytes>(bytes)) {
  open();
}

CrowdStateReader::~CrowdStateReader() = default;

void CrowdStateReader::open() {
  const uint64_t size = bytes_->size();
  if (size < 16)
    throw InputError(source_ + ": truncated: " + std::to_string(size) +
                     " bytes, a state file starts with a " +
                     std::to_string(kCrowdStateHeaderBytesV1) + "-byte header");
  uint8_t head[kCrowdStateHeaderBytes];
  bytes_->read(0, 16, head);
  if (std::memcmp(head, kMagic, 8) != 0)
    throw InputError(source_ + ": not a crowd state file (bad magic)");
  const uint32_t version = get<uint32_t>(head + 8), header_bytes = get<uint32_t>(head + 12);
  if (version < 1 || version > kCrowdStateVersion)
    throw InputError(source_ + ": version " + std::to_string(version) +
                     " is not supported (this build reads versions 1 .. " +
                     std::to_string(kCrowdStateVersion) + ")");
  const uint32_t want = header_bytes_of(version);
  if (header_bytes != want)
    throw InputError(source_ + ": header bytes " + std::to_string(header_bytes) + " (version " +
                     std::to_string(version) + " has " + std::to_string(want) + ")");
  if (size < want)
    throw InputError(source_ + ": truncated: " + std::to_string(size) +
                     " bytes, the header alone has " + std::to_string(want));
  bytes_->read(0, want, head);
  if (version >= 3)
    check_crc(get<uint32_t>(head + 76), crc32_of({head, 76}), source_ + ": header");
  CrowdStateHeader h;
  h.version = version;
  h.characters = get<uint32_t>(head + 16);
  h.styles = get<uint32_t>(head + 20);
  h.sources = get<uint32_t>(head + 24);
  h.joints = get<uint32_t>(head + 28);
  h.frames = get<uint64_t>(head + 32);
  h.fps = get<double>(head + 40);
  h.model_fingerprint = get<uint64_t>(head + 48);
  h.scene_fingerprint = get<uint64_t>(head + 56);
  check_header(h, source_);
  uint64_t types = 1, table_bytes = 0;
  if (version >= 2) {
    types = get<uint32_t>(head + 64);
    table_bytes = get<uint32_t>(head + 68);
    if (types < 1 || types > kMaxBodyTypes)
      throw InputError(source_ + ": body types " + std::to_string(types) + " is out of range [1, " +
                       std::to_string(kMaxBodyTypes) + "]");
    // Each file entry has 12 bytes and a path of 1 .. kMaxPathBytes bytes.
    const uint64_t lo = 13 * (types - 1), hi = (12 + kMaxPathBytes) * (types - 1);
    if (table_bytes < lo || table_bytes > hi)
      throw InputError(source_ + ": character file table bytes " + std::to_string(table_bytes) +
                       " is out of range [" + std::to_string(lo) + ", " + std::to_string(hi) +
                       "] for " + std::to_string(types) + " body types");
  }
  // Sizes are bounded by the limits above: no overflow (at most ~8e15 bytes).
  const uint64_t tint_bytes = uint64_t(h.characters) * 32;
  const uint64_t body_bytes = version >= 2 ? uint64_t(h.characters) * 12 : 0;
  frames_offset_ = want + tint_bytes + table_bytes + body_bytes;
  const uint64_t expected = frames_offset_ + h.frames * crowd_state_frame_bytes(h);
  if (size != expected)
    throw InputError(source_ + ": size " + std::to_string(size) + " bytes, expected " +
                     std::to_string(expected) + " for " + std::to_string(h.frames) + " frames of " +
                     std::to_string(h.characters) + " characters (" +
                     (size < expected ? "truncated" : "trailing bytes") + ")");
  header_ = h;
  if (version >= 3) {
    std::vector<uint8_t> preamble(tint_bytes + table_bytes + body_bytes);
    bytes_->read(want, preamble.size(), preamble.data());
    check_crc(get<uint32_t>(head + 72), crc32_of(preamble),
              source_ + ": tints, character files and bodies");
  }
  std::vector<float> t(size_t(h.characters) * 8);
  bytes_->read(want, t.size() * sizeof(float), t.data());
  tints_.resize(h.characters);
  for (size_t c = 0; c < tints_.size(); ++c) {
    tints_[c].upper = glm::vec4(t[8 * c], t[8 * c + 1], t[8 * c + 2], t[8 * c + 3]);
    tints_[c].lower = glm::vec4(t[8 * c + 4], t[8 * c + 5], t[8 * c + 6], t[8 * c + 7]);
    check_tint(tints_[c], c, source_);
  }
  bodies_ = CrowdStateBodies{};
  bodies_.characters.resize(h.characters);
  if (version >= 2) {
    std::vector<uint8_t> table(table_bytes);
    bytes_->read(want + tint_bytes, table.size(), table.data());
    size_t at = 0;
    for (uint64_t ty = 1; ty < types; ++ty) {
      const std::string who = source_ + ": character files: body type " + std::to_string(ty) + ": ";
      if (at + 12 > table.size())
        throw InputError(who + "past the end of the table (" + std::to_string(table_bytes) +
                         " bytes)");
      CrowdStateCharacterFile f;
      f.body_fingerprint = get<uint64_t>(table.data() + at);
      const uint32_t len = get<uint32_t>(table.data() + at + 8);
      at += 12;
      if (len < 1 || len > kMaxPathBytes)
        throw InputError(who + "path bytes " + std::to_string(len) + " is out of range [1, " +
                         std::to_string(kMaxPathBytes) + "]");
      if (len > table.size() - at)
        throw InputError(who + "path of " + std::to_string(len) + " bytes runs past the table (" +
                         std::to_string(table_bytes) + " bytes)");
      f.path.assign(reinterpret_cast<const char*>(table.data() + at), len);
      at += len;
      bodies_.files.push_back(std::move(f));
    }
    if (at != table.size())
      throw InputError(source_ + ": character file table bytes " + std::to_string(table_bytes) +
                       ", the " + std::to_string(types - 1) + " files take " + std::to_string(at));
    check_files(bodies_, source_);
    std::vector<uint8_t> b(body_bytes);
    bytes_->read(want + tint_bytes + table_bytes, b.size(), b.data());
    for (size_t c = 0; c < bodies_.characters.size(); ++c) {
      CrowdStateBody& body = bodies_.characters[c];
      body.type = get<uint32_t>(b.data() + 12 * c);
      body.height_scale = get<float>(b.data() + 12 * c + 4);
      body.width_scale = get<float>(b.data() + 12 * c + 8);
      check_body(body, types, c, source_);
    }
  }
  scratch_.resize(floats_per_frame(h));
}

void CrowdStateReader::read_frame(uint64_t f, CrowdStateFrame& frame) {
  if (f >= header_.frames)
    throw InputError(source_ + ": frame " + std::to_string(f) + " is past the last frame (" +
                     std::to_string(header_.frames) + " frames)");
  const uint64_t offset = frames_offset_ + f * crowd_state_frame_bytes(header_);
  const size_t record = scratch_.size() * sizeof(float);
  bytes_->read(offset, record, scratch_.data());
  if (header_.version >= 3) {
    uint32_t stored;
    bytes_->read(offset + record, 4, &stored);
    check_crc(stored, crc32_of({reinterpret_cast<const uint8_t*>(scratch_.data()), record}),
              source_ + ": frame " + std::to_string(f));
  }
  check_frame(header_, scratch_.data(), f, source_);
  const size_t n = header_.characters;
  const float* r = scratch_.data();
  frame.camera_position = glm::vec3(r[0], r[1], r[2]);
  frame.camera_target = glm::vec3(r[3], r[4], r[5]);
  frame.camera_fov_degrees = r[6];
  r += 7;
  frame.controls.resize(n);
  std::memcpy(frame.controls.data(), r, n * sizeof(glm::vec4));
  r += 4 * n;
  frame.blends.assign(r, r + n * header_.styles);
  r += n * header_.styles;
  frame.y.assign(r, r + n * header_.sources);
  r += n * header_.sources;
  frame.ydot.assign(r, r + n * header_.sources);
  r += n * header_.sources;
  if (header_.version >= 4)
    frame.gait.assign(r, r + n);
  else
    frame.gait.assign(n, 1.0f);
}

}  // namespace crowdsynth
