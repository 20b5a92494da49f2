#include "io/model_file.h"

#include <cstdio>
#include <cstring>
#include <map>
#include <optional>

#include "base/input_error.h"
#include "io/atomic_file.h"
#include "io/checksum.h"
#include "io/input_file.h"

namespace crowdsynth {
namespace {

constexpr char kMagic[8] = {'C', 'S', 'Y', 'N', 'M', 'O', 'D', 'L'};
// Sanity limits: far above any model the learner makes (24 joints, 58 DOFs, 8 sources, 128
// samples, 8 styles, 64^2 LUT), far below sizes that could exhaust memory.
constexpr uint32_t kMaxJoints = 1024, kMaxDofs = 4096, kMaxStyles = 256, kMaxName = 256;
constexpr uint64_t kMaxFileBytes = 1ull << 30;

constexpr uint32_t tag(const char (&s)[5]) {
  return uint32_t(uint8_t(s[0])) | uint32_t(uint8_t(s[1])) << 8 | uint32_t(uint8_t(s[2])) << 16 |
         uint32_t(uint8_t(s[3])) << 24;
}

class Writer {
 public:
  template <typename T>
  void put(T v) {
    static_assert(std::is_trivially_copyable_v<T>);
    uint8_t b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));  // the project targets little-endian hosts (x86-64, ARM64)
    bytes.insert(bytes.end(), b, b + sizeof(T));
  }
  void floats(const std::vector<float>& v) {
    for (float f : v) put(f);
  }
  void name(const std::string& s) {
    put<uint16_t>(static_cast<uint16_t>(s.size()));
    bytes.insert(bytes.end(), s.begin(), s.end());
  }
  std::vector<uint8_t> bytes;
};

class Reader {
 public:
  Reader(std::span<const uint8_t> data, std::string where) : data_(data), where_(std::move(where)) {}
  template <typename T>
  T get() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, data_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  std::vector<float> floats(uint64_t count, const char* what) {
    if (count > (data_.size() - pos_) / 4) fail(std::string(what) + ": truncated (needs " + std::to_string(count) + " values)");
    std::vector<float> v(count);
    if (count > 0) std::memcpy(v.data(), data_.data() + pos_, count * 4);  // v.data() is null when empty
    pos_ += count * 4;
    return v;
  }
  std::string name(const char* what) {
    uint16_t n = get<uint16_t>();
    if (n > kMaxName) fail(std::string(what) + ": name longer than " + std::to_string(kMaxName));
    need(n);
    std::string s(reinterpret_cast<const char*>(data_.data() + pos_), n);
    pos_ += n;
    return s;
  }
  void done() {
    if (pos_ != data_.size()) fail(std::to_string(data_.size() - pos_) + " unexpected bytes at the end");
  }
  [[noreturn]] void fail(const std::string& what) const { throw InputError(where_ + ": " + what); }

 private:
  void need(size_t n) {
    if (data_.size() - pos_ < n) fail("truncated");
  }
  std::span<const uint8_t> data_;
  size_t pos_ = 0;
  std::string where_;
};

// A section's checksum: CRC-32 of its bytes from the tag to the end of the padding, the checksum
// field itself (bytes 4 .. 7) left out.
uint32_t section_crc(std::span<const uint8_t> section) {
  return crc32_of(section.subspan(8), crc32_of(section.first(4)));
}

std::string hex32(uint32_t v) {
  char s[11];
  std::snprintf(s, sizeof(s), "0x%08x", v);
  return s;
}

std::string mismatch(uint32_t stored, uint32_t computed) {
  return "checksum mismatch (stored " + hex32(stored) + ", computed " + hex32(computed) + "): the file is damaged";
}

// A tag as text when it is printable ASCII ("SKEL"), else in hex (a damaged tag).
std::string tag_text(uint32_t t) {
  std::string s;
  for (int i = 0; i < 4; ++i) {
    const char c = static_cast<char>((t >> (8 * i)) & 0xff);
    if (c < 0x20 || c > 0x7e) return "tag " + hex32(t);
    s += c;
  }
  return s;
}

uint32_t checked_count(Reader& r, uint32_t max, const char* what) {
  uint32_t n = r.get<uint32_t>();
  if (n > max) r.fail(std::string(what) + " " + std::to_string(n) + " exceeds the limit " + std::to_string(max));
  return n;
}

}  // namespace

namespace {

// The model's sections in file order, each its tag and payload.
std::vector<std::pair<uint32_t, std::vector<uint8_t>>> model_sections(const SynergyModel& m) {
  std::vector<std::pair<uint32_t, std::vector<uint8_t>>> sections;
  {
    Writer w;
    w.put<uint32_t>(m.skeleton.joint_count());
    for (int j = 0; j < m.skeleton.joint_count(); ++j) {
      w.put<int32_t>(m.skeleton.parents[j]);
      for (int c = 0; c < 3; ++c) w.put<float>(m.skeleton.offsets[j][c]);
      w.put<uint8_t>(m.skeleton.is_end_site[j]);
      w.name(m.skeleton.names[j]);
    }
    sections.push_back({tag("SKEL"), std::move(w.bytes)});
  }
  {
    Writer w;
    w.put<uint32_t>(static_cast<uint32_t>(m.dofs.size()));
    for (const DofChannel& d : m.dofs) {
      w.put<uint8_t>(static_cast<uint8_t>(d.kind));
      w.put<int32_t>(d.joint);
      w.put<uint8_t>(d.axis);
      w.put<uint8_t>(d.learned ? 1 : 0);
      w.put<float>(d.fill);
    }
    sections.push_back({tag("DOFS"), std::move(w.bytes)});
  }
  {
    Writer w;
    w.put<uint32_t>(m.sources);
    w.put<uint32_t>(m.samples);
    w.floats(m.source_samples);
    w.floats(m.delays);
    sections.push_back({tag("SRCS"), std::move(w.bytes)});
  }
  {
    Writer w;
    w.put<uint32_t>(static_cast<uint32_t>(m.styles.size()));
    for (const SynergyStyle& s : m.styles) {
      w.name(s.name);
      for (float v : {s.cycle_duration, s.speed, s.curvature, s.left_contact_begin, s.left_contact_end,
                      s.right_contact_begin, s.right_contact_end})
        w.put<float>(v);
      w.floats(s.means);
      w.floats(s.weights);
    }
    sections.push_back({tag("STYL"), std::move(w.bytes)});
  }
  {
    Writer w;
    const OscillatorParams& o = m.oscillator;
    for (double v : {o.lambda, o.k, o.w0, o.alpha, o.beta, o.dt}) w.put<double>(v);
    sections.push_back({tag("OSCI"), std::move(w.bytes)});
  }
  if (m.lut.resolution > 0) {
    Writer w;
    w.put<uint32_t>(m.lut.resolution);
    w.put<float>(m.lut.extent);
    w.put<float>(m.lut.amplitude);
    w.put<float>(m.lut.period_factor);
    w.floats(m.lut.data);
    sections.push_back({tag("LUTS"), std::move(w.bytes)});
  }
  {
    Writer w;
    w.put<uint32_t>(static_cast<uint32_t>(m.provenance_json.size()));
    w.bytes.insert(w.bytes.end(), m.provenance_json.begin(), m.provenance_json.end());
    sections.push_back({tag("PROV"), std::move(w.bytes)});
  }
  return sections;
}

// The file: magic, version, section count and header checksum, then each section with its tag,
// checksum and size, padded to 4 bytes.
std::vector<uint8_t> frame_sections(const std::vector<std::pair<uint32_t, std::vector<uint8_t>>>& sections) {
  Writer out;
  out.bytes.insert(out.bytes.end(), kMagic, kMagic + 8);
  out.put<uint32_t>(kModelFileVersion);
  out.put<uint32_t>(static_cast<uint32_t>(sections.size()));
  out.put<uint32_t>(crc32_of(out.bytes));
  for (const auto& [t, payload] : sections) {
    const size_t at = out.bytes.size();
    out.put<uint32_t>(t);
    out.put<uint32_t>(0);  // the checksum, filled in below
    out.put<uint64_t>(payload.size());
    out.bytes.insert(out.bytes.end(), payload.begin(), payload.end());
    while (out.bytes.size() % 4) out.bytes.push_back(0);
    const uint32_t crc = section_crc(std::span(out.bytes).subspan(at));
    std::memcpy(out.bytes.data() + at + 4, &crc, 4);
  }
  return out.bytes;
}

}  // namespace

std::vector<uint8_t> encode_model(const SynergyModel& m) {
  m.validate("model");
  return frame_sections(model_sections(m));
}

namespace {

// The SKEL section's joints, appended to `skeleton`; then checks the reader is at its end.
void read_skeleton(Reader& r, Skeleton& skeleton) {
  const uint32_t joints = checked_count(r, kMaxJoints, "joint count");
  for (uint32_t j = 0; j < joints; ++j) {
    skeleton.parents.push_back(r.get<int32_t>());
    glm::vec3 o;
    for (int c = 0; c < 3; ++c) o[c] = r.get<float>();
    skeleton.offsets.push_back(o);
    skeleton.is_end_site.push_back(r.get<uint8_t>());
    skeleton.names.push_back(r.name("joint"));
  }
  r.done();
}

// The DOFS section's channels, appended to `dofs`.
void read_dofs(Reader& r, std::vector<DofChannel>& dofs) {
  const uint32_t n = checked_count(r, kMaxDofs, "DOF count");
  for (uint32_t i = 0; i < n; ++i) {
    DofChannel d;
    uint8_t kind = r.get<uint8_t>();
    if (kind > 2) r.fail("DOF " + std::to_string(i) + ": unknown kind " + std::to_string(kind));
    d.kind = static_cast<DofKind>(kind);
    d.joint = r.get<int32_t>();
    d.axis = r.get<uint8_t>();
    d.learned = r.get<uint8_t>() != 0;
    d.fill = r.get<float>();
    dofs.push_back(d);
  }
  r.done();
}

// The STYL section's styles, appended to `styles`: each with `learned` means and `learned` x
// `sources` weights.
void read_styles(Reader& r, size_t learned, uint32_t sources, std::vector<SynergyStyle>& styles) {
  const uint32_t n = checked_count(r, kMaxStyles, "style count");
  for (uint32_t s = 0; s < n; ++s) {
    SynergyStyle st;
    st.name = r.name("style");
    for (float* v : {&st.cycle_duration, &st.speed, &st.curvature, &st.left_contact_begin,
                     &st.left_contact_end, &st.right_contact_begin, &st.right_contact_end})
      *v = r.get<float>();
    st.means = r.floats(learned, "style means");
    st.weights = r.floats(uint64_t(learned) * sources, "style weights");
    styles.push_back(std::move(st));
  }
  r.done();
}

// The section table after the header (at byte 20, version 1: 16): each section's tag, checksum
// (version 1: flags) and size, checked against the file's end; the payloads by tag. `header`
// reports trailing bytes. InputError naming `source` and the section.
std::map<uint32_t, std::span<const uint8_t>> read_section_table(std::span<const uint8_t> bytes,
                                                                const std::string& source, bool checked,
                                                                uint32_t count, Reader& header) {
  std::map<uint32_t, std::span<const uint8_t>> sections;
  size_t pos = checked ? 20 : 16;
  for (uint32_t s = 0; s < count; ++s) {
    Reader h(bytes.subspan(std::min(pos, bytes.size())), source + ": section " + std::to_string(s));
    const uint32_t t = h.get<uint32_t>();
    Reader named(bytes.subspan(std::min(pos, bytes.size())),
                 source + ": section " + std::to_string(s) + " (" + tag_text(t) + ")");
    const uint32_t word = h.get<uint32_t>();  // version 1: flags (0); version 2: the checksum
    const uint64_t size = h.get<uint64_t>();
    Reader& at = checked ? named : h;  // version 1's messages name the section by its index only
    if (!checked && word != 0) at.fail("unsupported flags");
    if (size > bytes.size() - pos - 16)
      at.fail("payload of " + std::to_string(size) + " bytes runs past the end of the file");
    const size_t end = (pos + 16 + size + 3) / 4 * 4;
    if (end > bytes.size()) at.fail("padding after the payload is missing (truncated file)");
    if (checked) {
      const uint32_t computed = section_crc(bytes.subspan(pos, end - pos));
      if (word != computed) named.fail(mismatch(word, computed));
    }
    if (sections.count(t)) at.fail("duplicate section");
    sections[t] = bytes.subspan(pos + 16, size);
    pos = end;
  }
  if (pos < bytes.size()) header.fail(std::to_string(bytes.size() - pos) + " bytes after the last section");
  return sections;
}

}  // namespace

SynergyModel decode_model(std::span<const uint8_t> bytes, const std::string& source) {
  Reader header(bytes, source);
  char magic[8];
  for (char& c : magic) c = static_cast<char>(header.get<uint8_t>());
  if (std::memcmp(magic, kMagic, 8) != 0) header.fail("not a crowdsynth model file (bad magic)");
  const uint32_t version = header.get<uint32_t>();
  if (version != 1 && version != kModelFileVersion)
    header.fail("model file version " + std::to_string(version) + " is not supported (this build reads versions 1 and " +
                std::to_string(kModelFileVersion) + ")");
  const bool checked = version >= 2;
  const uint32_t count = header.get<uint32_t>();
  if (checked) {
    const uint32_t stored = header.get<uint32_t>();
    const uint32_t computed = crc32_of(bytes.first(16));
    if (stored != computed) header.fail("header: " + mismatch(stored, computed));
  }
  if (count > 64) header.fail("section count " + std::to_string(count) + " exceeds the limit 64");
  const std::map<uint32_t, std::span<const uint8_t>> sections =
      read_section_table(bytes, source, checked, count, header);

  auto section = [&](const char (&name)[5], bool required) -> std::optional<Reader> {
    auto it = sections.find(tag(name));
    if (it == sections.end()) {
      if (required) throw InputError(source + ": missing section " + name);
      return std::nullopt;
    }
    return Reader(it->second, source + ": section " + name);
  };

  SynergyModel m;
  {
    Reader r = *section("SKEL", true);
    read_skeleton(r, m.skeleton);
  }
  {
    Reader r = *section("DOFS", true);
    read_dofs(r, m.dofs);
  }
  const size_t learned = m.learned_count();
  {
    Reader r = *section("SRCS", true);
    m.sources = checked_count(r, 64, "source count");
    m.samples = checked_count(r, 4096, "samples per cycle");
    m.source_samples = r.floats(uint64_t(m.sources) * m.samples, "source samples");
    m.delays = r.floats(uint64_t(learned) * m.sources, "delays");
    r.done();
  }
  {
    Reader r = *section("STYL", true);
    read_styles(r, learned, m.sources, m.styles);
  }
  {
    Reader r = *section("OSCI", true);
    OscillatorParams& o = m.oscillator;
    for (double* v : {&o.lambda, &o.k, &o.w0, &o.alpha, &o.beta, &o.dt}) *v = r.get<double>();
    r.done();
  }
  if (auto r = section("LUTS", false)) {
    m.lut.resolution = checked_count(*r, 1024, "LUT resolution");
    m.lut.extent = r->get<float>();
    m.lut.amplitude = r->get<float>();
    m.lut.period_factor = r->get<float>();
    m.lut.data = r->floats(uint64_t(learned) * m.sources * m.lut.resolution * m.lut.resolution, "LUT data");
    r->done();
  }
  {
    Reader r = *section("PROV", true);
    const uint32_t n = checked_count(r, 16u << 20, "provenance length");
    m.provenance_json.resize(n);
    for (uint32_t i = 0; i < n; ++i) m.provenance_json[i] = static_cast<char>(r.get<uint8_t>());
    r.done();
  }
  m.validate(source);
  return m;
}

void save_model(const std::filesystem::path& path, const SynergyModel& model) {
  write_file_atomic(path, encode_model(model));
}

SynergyModel load_model(const std::filesystem::path& path) {
  return decode_model(read_input_bytes(path, "model file", kMaxFileBytes), path.string());
}

}  // namespace crowdsynth
