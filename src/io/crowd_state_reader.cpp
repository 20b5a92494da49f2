#include "io/crowd_state.h"

#include <algorithm>
#include <cstring>
#include <limits>

#include "base/input_error.h"
#include "io/checksum.h"
#include "io/crowd_state_format.h"
#include "io/input_file.h"

namespace crowdsynth {

using namespace state_detail;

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
        in_((check_input_file(path, "state file", std::numeric_limits<uintmax_t>::max()), path),
            std::ios::binary) {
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

namespace {

// Where the parts after the header lie: header, tints, character file table, bodies, frames.
struct StateLayout {
  uint32_t header_bytes = 0;
  uint64_t types = 1, table_bytes = 0, tint_bytes = 0, body_bytes = 0;
  uint64_t frames_offset = 0;
};

// Reads and checks the header: size, magic, version, header bytes, (version 3 on) its checksum,
// and the counts. `head` receives the header's bytes.
CrowdStateHeader read_state_header(CrowdStateReader::Bytes& bytes, const std::string& source,
                                   uint8_t (&head)[kCrowdStateHeaderBytes]) {
  const uint64_t size = bytes.size();
  if (size < 16)
    throw InputError(source + ": truncated: " + std::to_string(size) +
                     " bytes, a state file starts with a " +
                     std::to_string(kCrowdStateHeaderBytesV1) + "-byte header");
  bytes.read(0, 16, head);
  if (std::memcmp(head, kMagic, 8) != 0)
    throw InputError(source + ": not a crowd state file (bad magic)");
  const uint32_t version = get<uint32_t>(head + 8), header_bytes = get<uint32_t>(head + 12);
  if (version < 1 || version > kCrowdStateVersion)
    throw InputError(source + ": version " + std::to_string(version) +
                     " is not supported (this build reads versions 1 .. " +
                     std::to_string(kCrowdStateVersion) + ")");
  const uint32_t want = header_bytes_of(version);
  if (header_bytes != want)
    throw InputError(source + ": header bytes " + std::to_string(header_bytes) + " (version " +
                     std::to_string(version) + " has " + std::to_string(want) + ")");
  if (size < want)
    throw InputError(source + ": truncated: " + std::to_string(size) +
                     " bytes, the header alone has " + std::to_string(want));
  bytes.read(0, want, head);
  if (version >= 3) check_crc(get<uint32_t>(head + 76), crc32_of({head, 76}), source + ": header");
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
  check_header(h, source);
  return h;
}

// The layout from the checked header h: (version 2 on) the body types and the file table's
// bytes, checked against their bounds, then the file's size against the layout's.
StateLayout state_layout(const CrowdStateHeader& h, const uint8_t* head, uint64_t size,
                         const std::string& source) {
  StateLayout l;
  l.header_bytes = header_bytes_of(h.version);
  if (h.version >= 2) {
    l.types = get<uint32_t>(head + 64);
    l.table_bytes = get<uint32_t>(head + 68);
    if (l.types < 1 || l.types > kMaxBodyTypes)
      throw InputError(source + ": body types " + std::to_string(l.types) +
                       " is out of range [1, " + std::to_string(kMaxBodyTypes) + "]");
    // Each file entry has 12 bytes and a path of 1 .. kMaxPathBytes bytes.
    const uint64_t lo = 13 * (l.types - 1), hi = (12 + kMaxPathBytes) * (l.types - 1);
    if (l.table_bytes < lo || l.table_bytes > hi)
      throw InputError(source + ": character file table bytes " + std::to_string(l.table_bytes) +
                       " is out of range [" + std::to_string(lo) + ", " + std::to_string(hi) +
                       "] for " + std::to_string(l.types) + " body types");
  }
  // Sizes are bounded by the limits above: no overflow (at most ~8e15 bytes).
  l.tint_bytes = uint64_t(h.characters) * 32;
  l.body_bytes = h.version >= 2 ? uint64_t(h.characters) * 12 : 0;
  l.frames_offset = l.header_bytes + l.tint_bytes + l.table_bytes + l.body_bytes;
  const uint64_t expected = l.frames_offset + h.frames * crowd_state_frame_bytes(h);
  if (size != expected)
    throw InputError(source + ": size " + std::to_string(size) + " bytes, expected " +
                     std::to_string(expected) + " for " + std::to_string(h.frames) + " frames of " +
                     std::to_string(h.characters) + " characters (" +
                     (size < expected ? "truncated" : "trailing bytes") + ")");
  return l;
}

// Version 3 on: the checksum over the tints, character files and bodies (stored in the header).
void check_preamble_crc(CrowdStateReader::Bytes& bytes, const StateLayout& l, const uint8_t* head,
                        const std::string& source) {
  std::vector<uint8_t> preamble(l.tint_bytes + l.table_bytes + l.body_bytes);
  bytes.read(l.header_bytes, preamble.size(), preamble.data());
  check_crc(get<uint32_t>(head + 72), crc32_of(preamble),
            source + ": tints, character files and bodies");
}

// The tints, one per character, each checked.
std::vector<CrowdStateTint> read_tints(CrowdStateReader::Bytes& bytes, const StateLayout& l,
                                       uint32_t characters, const std::string& source) {
  std::vector<float> t(size_t(characters) * 8);
  bytes.read(l.header_bytes, t.size() * sizeof(float), t.data());
  std::vector<CrowdStateTint> tints(characters);
  for (size_t c = 0; c < tints.size(); ++c) {
    tints[c].upper = glm::vec4(t[8 * c], t[8 * c + 1], t[8 * c + 2], t[8 * c + 3]);
    tints[c].lower = glm::vec4(t[8 * c + 4], t[8 * c + 5], t[8 * c + 6], t[8 * c + 7]);
    check_tint(tints[c], c, source);
  }
  return tints;
}

// Version 2 on: the character file table (types - 1 entries), parsed within its bytes.
std::vector<CrowdStateCharacterFile> read_character_files(CrowdStateReader::Bytes& bytes,
                                                          const StateLayout& l,
                                                          const std::string& source) {
  std::vector<uint8_t> table(l.table_bytes);
  bytes.read(l.header_bytes + l.tint_bytes, table.size(), table.data());
  std::vector<CrowdStateCharacterFile> files;
  size_t at = 0;
  for (uint64_t ty = 1; ty < l.types; ++ty) {
    const std::string who = source + ": character files: body type " + std::to_string(ty) + ": ";
    if (at + 12 > table.size())
      throw InputError(who + "past the end of the table (" + std::to_string(l.table_bytes) +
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
                       std::to_string(l.table_bytes) + " bytes)");
    f.path.assign(reinterpret_cast<const char*>(table.data() + at), len);
    at += len;
    files.push_back(std::move(f));
  }
  if (at != table.size())
    throw InputError(source + ": character file table bytes " + std::to_string(l.table_bytes) +
                     ", the " + std::to_string(l.types - 1) + " files take " + std::to_string(at));
  return files;
}

// Version 2 on: each character's body (type and sizes), each checked.
void read_bodies(CrowdStateReader::Bytes& bytes, const StateLayout& l,
                 std::vector<CrowdStateBody>& characters, const std::string& source) {
  std::vector<uint8_t> b(l.body_bytes);
  bytes.read(l.header_bytes + l.tint_bytes + l.table_bytes, b.size(), b.data());
  for (size_t c = 0; c < characters.size(); ++c) {
    CrowdStateBody& body = characters[c];
    body.type = get<uint32_t>(b.data() + 12 * c);
    body.height_scale = get<float>(b.data() + 12 * c + 4);
    body.width_scale = get<float>(b.data() + 12 * c + 8);
    check_body(body, l.types, c, source);
  }
}

}  // namespace

// The header, tints, file table and bodies in file order.
void CrowdStateReader::open() {
  uint8_t head[kCrowdStateHeaderBytes];
  const CrowdStateHeader h = read_state_header(*bytes_, source_, head);
  const StateLayout layout = state_layout(h, head, bytes_->size(), source_);
  frames_offset_ = layout.frames_offset;
  header_ = h;
  if (h.version >= 3) check_preamble_crc(*bytes_, layout, head, source_);
  tints_ = read_tints(*bytes_, layout, h.characters, source_);
  bodies_ = CrowdStateBodies{};
  bodies_.characters.resize(h.characters);
  if (h.version >= 2) {
    bodies_.files = read_character_files(*bytes_, layout, source_);
    check_files(bodies_, source_);
    read_bodies(*bytes_, layout, bodies_.characters, source_);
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
  if (header_.version >= 4) {
    frame.gait.assign(r, r + n);
    r += n;
  } else {
    frame.gait.assign(n, 1.0f);
  }
  if (header_.version >= 7) {
    frame.plants.assign(r, r + 8 * n);
  } else {
    frame.plants.assign(8 * n, 0.0f);
    if (header_.version >= 5)  // 3 floats a foot, a negative weight the clearance
      for (size_t i = 0; i < 2 * n; ++i) {
        const float* p = r + 3 * i;
        float* q = frame.plants.data() + 4 * i;
        q[0] = p[0], q[1] = p[1], q[2] = std::max(p[2], 0.0f), q[3] = std::max(-p[2], 0.0f);
      }
  }
}

}  // namespace crowdsynth
