#include "io/bvh.h"

#include <algorithm>
#include <cassert>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>
#include <optional>
#include <system_error>
#include <unordered_set>

#include "base/input_error.h"
#include "io/input_file.h"
#include "io/text_token.h"

namespace crowdsynth {
namespace {

// Limits that keep every input linear in time and bounded in memory (the parser is fuzzed).
// The deepest nesting in /work/shared/mocap is 11 levels (End Sites included) and the largest
// skeleton has 57 joints (salsa, End Sites included), so these are far above anything real.
constexpr int kMaxDepth = 256;
constexpr size_t kMaxJoints = 100'000;
// frames x channels; the largest file in /work/shared/mocap holds 376,056 values (elated, 3.7 MB).
constexpr int64_t kMaxMotionValues = 10'000'000;
// Files above this cannot hold a valid clip (10M values at ~12 bytes each is ~120 MB).
constexpr uintmax_t kMaxFileBytes = uintmax_t{1} << 30;
// MOTION and OFFSET values: |v| above this is refused (degrees or file units; the mocap here stays
// under 1e4: 360-degree turns, translations in cm of a few rooms). 1e6 keeps every value and the
// matrices built from it far from float overflow (3.4e38 rendered blank frames).
constexpr double kMaxMotionMagnitude = 1e6;
// Frame Time, seconds: the mocap here is at 30-120 Hz.
constexpr double kMinFrameTime = 1e-4;
constexpr double kMaxFrameTime = 10.0;

// Unit detection from the rest-pose height (max - min Y of all joint positions, End Sites
// included, in file units). Measured on every BVH in /work/shared/mocap:
//   salsa (DAZ, bvhacker-scaled to metres) 60_12/61_12 ........ 1.19
//   cgspeed CMU 16_11 ............................................ 23.88
//   cgspeed CMU 131_01/131_02 .................................... 24.27
//   SNU retargeted CMU 16 (26 files) ............................ 142.0 (cm)
//   imusim CMU 16_15 (MotionBuilder) ............................ 177.1 (cm)
//   100STYLE angry/elated/rushed ................................. 179.0 (cm)
// CMU units are 1/0.45 inch; cgspeed files measure ~24 units because the head End Site has a
// zero offset (no skull top) and the legs splay outwards in the rest pose. Anything under 4 is
// a person in metres (up to a 4 m giant); 4..80 covers CMU units from ~0.23 m to 4.5 m; 80 or
// more is centimetres (a person of 0.8 m or taller).
constexpr double kMetresBelow = 4.0;
constexpr double kCmuBelow = 80.0;
// 1 CMU unit = 1/0.45 inch (the ASF ":units length 0.45"), = 0.056444 m.
constexpr double kMetresPerCmuUnit = 0.0254 / 0.45;

struct Token {
  std::string_view text;  // empty at end of input
  int line = 1;
};

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}
bool is_brace(char c) {
  return c == '{' || c == '}';
}

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) !=
        std::tolower(static_cast<unsigned char>(b[i])))
      return false;
  return true;
}

// Splits text into whitespace-separated tokens; '{' and '}' are tokens of their own. Counts lines
// for LF, CRLF and lone CR endings.
class Lexer {
 public:
  explicit Lexer(std::string_view text) : text_(text) {
    if (text_.substr(0, 3) == "\xEF\xBB\xBF") pos_ = 3;  // UTF-8 byte order mark
  }

  Token next() {
    skip_space();
    if (pos_ >= text_.size()) return {{}, last_line_};
    const size_t start = pos_;
    if (is_brace(text_[pos_])) {
      ++pos_;
    } else {
      while (pos_ < text_.size() && !is_space(text_[pos_]) && !is_brace(text_[pos_])) ++pos_;
    }
    last_line_ = line_;
    return {text_.substr(start, pos_ - start), line_};
  }

  Token peek() {
    const size_t pos = pos_;
    const int line = line_, last = last_line_;
    Token t = next();
    pos_ = pos, line_ = line, last_line_ = last;
    return t;
  }

  // The rest of the current line, trimmed; the line break is not consumed.
  std::string_view rest_of_line() {
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t')) ++pos_;
    const size_t start = pos_;
    while (pos_ < text_.size() && text_[pos_] != '\n' && text_[pos_] != '\r') ++pos_;
    std::string_view s = text_.substr(start, pos_ - start);
    while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
    return s;
  }

  size_t remaining() const { return text_.size() - pos_; }

 private:
  void skip_space() {
    while (pos_ < text_.size() && is_space(text_[pos_])) {
      const char c = text_[pos_++];
      const bool line_break =
          c == '\n' || (c == '\r' && (pos_ >= text_.size() || text_[pos_] != '\n'));
      if (line_break && line_ < std::numeric_limits<int>::max()) ++line_;
    }
  }

  std::string_view text_;
  size_t pos_ = 0;
  int line_ = 1;
  int last_line_ = 1;  // line of the last token returned (reported for errors at end of input)
};

// A token as it appears in a message: quoted, at most 40 characters, non-printables escaped;
// no token at all is the end of the file.
std::string quote(std::string_view s) { return s.empty() ? "end of file" : quote_token(s); }

std::optional<BvhChannel> channel_from_name(std::string_view s) {
  static constexpr std::string_view kNames[] = {"Xposition", "Yposition", "Zposition",
                                                "Xrotation", "Yrotation", "Zrotation"};
  for (size_t i = 0; i < 6; ++i)
    if (iequals(s, kNames[i])) return static_cast<BvhChannel>(i);
  return std::nullopt;
}

class Parser {
 public:
  Parser(std::string_view text, std::string_view source) : lex_(text), source_(source) {}

  BvhClip parse(LengthUnit unit) {
    clip_.source = std::string(source_);
    const Token first = lex_.next();
    if (first.text.empty()) fail(1, "empty file (expected HIERARCHY)");
    if (!iequals(first.text, "HIERARCHY"))
      fail(first.line, "expected HIERARCHY, got " + quote(first.text));
    parse_hierarchy();
    parse_motion();
    resolve_unit(unit);
    return std::move(clip_);
  }

 private:
  struct Open {
    int32_t joint;
    int line;  // where its '{' is
    bool has_offset = false;
    bool has_channels = false;
    bool has_children = false;
    int end_sites = 0;  // End Sites named under this joint so far
  };

  [[noreturn]] void fail(int line, const std::string& problem) const {
    throw InputError(std::string(source_) + ":" + std::to_string(line) + ": " + problem);
  }

  [[noreturn]] void fail_number(const Token& t, NumberStatus status,
                                const std::string& where) const {
    switch (status) {
      case NumberStatus::NotFinite:
        fail(t.line,
             "value " + quote(t.text) + " in " + where + " is not finite (NaN or infinity)");
      case NumberStatus::OutOfRange:
        fail(t.line, "value " + quote(t.text) + " in " + where + " is out of range");
      default:
        fail(t.line, "invalid number " + quote(t.text) + " in " + where);
    }
  }

  const std::string& name_of(const Open& o) const { return clip_.joints[o.joint].name; }

  bool is_keyword(std::string_view s) const {
    return s == "{" || s == "}" || iequals(s, "OFFSET") || iequals(s, "CHANNELS") ||
           iequals(s, "JOINT") || iequals(s, "End") || iequals(s, "ROOT") || iequals(s, "MOTION");
  }

  // Reads a joint name (rest of the line) after ROOT/JOINT; a '{' at the end of it opens the body.
  // Returns true when that '{' was there.
  bool read_name(const Token& keyword, std::string& name) {
    std::string_view s = lex_.rest_of_line();
    bool brace = false;
    if (!s.empty() && s.back() == '{') {
      brace = true;
      s.remove_suffix(1);
      while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
    }
    if (s.empty()) fail(keyword.line, std::string(keyword.text) + " without a joint name");
    for (char c : s) {
      const unsigned char u = static_cast<unsigned char>(c);
      if ((u < 0x20 && c != '\t') || u == 0x7f)
        fail(keyword.line, "joint name " + quote(s) + " contains a control character");
      if (is_brace(c)) fail(keyword.line, "joint name " + quote(s) + " contains a brace");
    }
    name.assign(s);
    return brace;
  }

  // Adds a joint (or End Site) under the innermost open joint and opens its body.
  void open_joint(const Token& keyword, bool end_site) {
    if (clip_.joints.size() >= kMaxJoints)
      fail(keyword.line, "more than " + std::to_string(kMaxJoints) + " joints");
    if (stack_.size() >= static_cast<size_t>(kMaxDepth))
      fail(keyword.line, "joints nested deeper than " + std::to_string(kMaxDepth) + " levels");
    BvhJoint joint;
    joint.end_site = end_site;
    joint.parent = stack_.empty() ? -1 : stack_.back().joint;
    bool brace = false;
    if (end_site) {
      // "<parent>_end"; a second End Site under one joint (or a clash with a joint already
      // called that) gets a number: "_end2", "_end3", ... The counter lives in the parent, so
      // many End Sites stay linear.
      const std::string& parent = clip_.joints[joint.parent].name;
      int& k = stack_.back().end_sites;
      do {
        ++k;
        joint.name = parent + "_end" + (k > 1 ? std::to_string(k) : std::string());
      } while (names_.count(joint.name));
    } else {
      brace = read_name(keyword, joint.name);
      if (names_.count(joint.name)) fail(keyword.line, "duplicate joint name " + quote(joint.name));
    }
    names_.insert(joint.name);
    int brace_line = keyword.line;
    if (!brace) {
      const Token open = lex_.next();
      if (open.text != "{")
        fail(open.line, "expected '{' after " + std::string(end_site ? "End Site" : "joint") + " " +
                            quote(joint.name) + ", got " + quote(open.text));
      brace_line = open.line;
    }
    clip_.joints.push_back(std::move(joint));
    stack_.push_back({static_cast<int32_t>(clip_.joints.size() - 1), brace_line});
  }

  void read_offset(const Token& keyword, Open& open) {
    if (open.has_offset) fail(keyword.line, "second OFFSET for joint " + quote(name_of(open)));
    if (open.has_children)
      fail(keyword.line, "OFFSET of joint " + quote(name_of(open)) + " comes after its children");
    glm::dvec3& offset = clip_.joints[open.joint].offset;
    for (int k = 0; k < 3; ++k) {
      const Token t = lex_.next();
      if (t.text.empty() || t.line != keyword.line || is_keyword(t.text))
        fail(keyword.line, "OFFSET needs 3 numbers, got " + std::to_string(k) + " for joint " +
                               quote(name_of(open)));
      const NumberStatus status = parse_decimal(t.text, offset[k]);
      if (status != NumberStatus::Ok)
        fail_number(t, status, "OFFSET of joint " + quote(name_of(open)));
      if (std::abs(offset[k]) > kMaxMotionMagnitude)
        fail(t.line, "value " + quote(t.text) + " in OFFSET of joint " + quote(name_of(open)) +
                         " is out of range (|value| <= 1e6)");
    }
    const Token extra = lex_.peek();
    if (!extra.text.empty() && extra.line == keyword.line && !is_keyword(extra.text))
      fail(keyword.line, "OFFSET has more than 3 numbers for joint " + quote(name_of(open)));
    open.has_offset = true;
  }

  void read_channels(const Token& keyword, Open& open) {
    BvhJoint& joint = clip_.joints[open.joint];
    if (joint.end_site)
      fail(keyword.line, "End Site of " + quote(clip_.joints[joint.parent].name) + " has CHANNELS");
    if (open.has_channels) fail(keyword.line, "second CHANNELS for joint " + quote(joint.name));
    if (open.has_children)
      fail(keyword.line, "CHANNELS of joint " + quote(joint.name) + " comes after its children");
    const Token count_token = lex_.next();
    int count = -1;
    const char* end = count_token.text.data() + count_token.text.size();
    auto [ptr, ec] = std::from_chars(count_token.text.data(), end, count);
    if (count_token.text.empty() || ec != std::errc() || ptr != end ||
        count_token.line != keyword.line)
      fail(keyword.line, "CHANNELS needs a channel count, got " + quote(count_token.text) +
                             " for joint " + quote(joint.name));
    if (count < 0 || count > 6)
      fail(keyword.line, "bad channel count " + std::to_string(count) + " for joint " +
                             quote(joint.name) + " (must be 0 to 6)");
    for (int k = 0; k < count; ++k) {
      const Token t = lex_.next();
      if (t.text.empty() || t.line != keyword.line || is_keyword(t.text))
        fail(keyword.line, "CHANNELS declares " + std::to_string(count) + " channels but lists " +
                               std::to_string(k) + " for joint " + quote(joint.name));
      const std::optional<BvhChannel> channel = channel_from_name(t.text);
      if (!channel)
        fail(t.line, "unknown channel name " + quote(t.text) + " for joint " + quote(joint.name));
      if (std::find(joint.channels.begin(), joint.channels.end(), *channel) != joint.channels.end())
        fail(t.line, "duplicate channel " + quote(t.text) + " for joint " + quote(joint.name));
      joint.channels.push_back(*channel);
    }
    const Token extra = lex_.peek();
    if (!extra.text.empty() && extra.line == keyword.line && !is_keyword(extra.text))
      fail(keyword.line, "CHANNELS declares " + std::to_string(count) +
                             " channels but lists more for joint " + quote(joint.name));
    joint.first_channel = clip_.channel_count;
    clip_.channel_count += count;
    if (clip_.channel_count > kMaxMotionValues) fail(keyword.line, "too many channels");
    open.has_channels = true;
  }

  // Checks that the innermost open joint has what it needs before a child or its '}'.
  void require_header(const Open& open, int line, const char* before) const {
    const BvhJoint& joint = clip_.joints[open.joint];
    const std::string what = joint.end_site
                                 ? "End Site of " + quote(clip_.joints[joint.parent].name)
                                 : "joint " + quote(joint.name);
    if (!open.has_offset) fail(line, what + " has no OFFSET" + before);
    if (!joint.end_site && !open.has_channels) fail(line, what + " has no CHANNELS" + before);
  }

  void parse_hierarchy() {
    const Token root = lex_.next();
    if (root.text.empty()) fail(root.line, "no ROOT after HIERARCHY");
    if (!iequals(root.text, "ROOT"))
      fail(root.line, "expected ROOT, got " + quote(root.text) + " (no ROOT)");
    open_joint(root, false);
    while (!stack_.empty()) {
      const Token t = lex_.next();
      Open& open = stack_.back();
      if (t.text.empty()) {
        fail(t.line, "missing '}' for " +
                         std::string(clip_.joints[open.joint].end_site ? "End Site " : "joint ") +
                         quote(name_of(open)) + " opened at line " + std::to_string(open.line));
      } else if (iequals(t.text, "OFFSET")) {
        read_offset(t, open);
      } else if (iequals(t.text, "CHANNELS")) {
        read_channels(t, open);
      } else if (iequals(t.text, "JOINT") || iequals(t.text, "End")) {
        const bool end_site = iequals(t.text, "End");
        if (end_site) {
          const Token site = lex_.next();
          if (!iequals(site.text, "Site"))
            fail(site.line, "expected 'Site' after 'End', got " + quote(site.text));
        }
        if (clip_.joints[open.joint].end_site)
          fail(t.line, "End Site of " + quote(clip_.joints[clip_.joints[open.joint].parent].name) +
                           " cannot have children (missing '}'?)");
        require_header(open, t.line, " before its first child");
        open.has_children = true;
        open_joint(t, end_site);
      } else if (t.text == "}") {
        require_header(open, t.line, "");
        stack_.pop_back();
      } else if (t.text == "{") {
        fail(t.line, "unexpected '{' in joint " + quote(name_of(open)));
      } else if (iequals(t.text, "ROOT")) {
        fail(t.line, "ROOT inside joint " + quote(name_of(open)) + " (only one ROOT is allowed)");
      } else if (iequals(t.text, "MOTION")) {
        fail(t.line, "MOTION before joint " + quote(name_of(open)) +
                         " was closed (missing '}' for the brace at line " +
                         std::to_string(open.line) + ")");
      } else {
        fail(t.line, "unknown keyword " + quote(t.text) + " in joint " + quote(name_of(open)));
      }
    }
    const Token t = lex_.next();
    if (t.text.empty()) fail(t.line, "missing MOTION section");
    if (iequals(t.text, "ROOT"))
      fail(t.line, "more than one ROOT (only one skeleton per file is supported)");
    if (t.text == "}") fail(t.line, "unbalanced '}' after the ROOT joint closed");
    if (!iequals(t.text, "MOTION")) fail(t.line, "expected MOTION, got " + quote(t.text));
  }

  // Reads "<label>:" followed by a value token; the value may be glued to the colon.
  Token read_labelled(std::string_view label, std::string_view full_label) {
    Token t = lex_.next();
    if (t.text.size() < label.size() || !iequals(t.text.substr(0, label.size()), label))
      fail(t.line, "missing '" + std::string(full_label) + "', got " + quote(t.text));
    if (t.text.size() > label.size()) return {t.text.substr(label.size()), t.line};
    const Token value = lex_.next();
    if (value.text.empty() || value.line != t.line)
      fail(t.line, "'" + std::string(full_label) + "' has no value");
    return value;
  }

  void parse_motion() {
    const Token frames_token = read_labelled("Frames:", "Frames:");
    int64_t frames = 0;
    const char* end = frames_token.text.data() + frames_token.text.size();
    auto [ptr, ec] = std::from_chars(frames_token.text.data(), end, frames);
    if (ec == std::errc::result_out_of_range)
      fail(frames_token.line, "Frames " + quote(frames_token.text) + " is too large");
    if (ec != std::errc() || ptr != end)
      fail(frames_token.line, "Frames must be a whole number, got " + quote(frames_token.text));
    if (frames <= 0)
      fail(frames_token.line, "Frames must be positive, got " + std::to_string(frames));
    if (frames > kMaxMotionValues || frames * clip_.channel_count > kMaxMotionValues)
      fail(frames_token.line, "MOTION too large: " + std::to_string(frames) + " frames x " +
                                  std::to_string(clip_.channel_count) + " channels exceeds " +
                                  std::to_string(kMaxMotionValues) + " values");

    const Token frame = lex_.next();
    if (!iequals(frame.text, "Frame"))
      fail(frame.line, "missing 'Frame Time:', got " + quote(frame.text));
    const Token time_token = read_labelled("Time:", "Frame Time:");
    double frame_time = 0.0;
    const NumberStatus status = parse_decimal(time_token.text, frame_time);
    if (status != NumberStatus::Ok) fail_number(time_token, status, "Frame Time");
    if (!(frame_time > 0.0))
      fail(time_token.line, "Frame Time must be positive, got " + quote(time_token.text));
    // 1e-4 s (10 kHz, ten times the fastest capture rates) to 10 s: a tiny frame time made
    // sampling overflow its frame index (1e-310 crashed, 1e-10 took 11 s for 5 frames).
    if (frame_time < kMinFrameTime || frame_time > kMaxFrameTime)
      fail(time_token.line, "Frame Time must be in [0.0001, 10] seconds, got " + quote(time_token.text));

    clip_.frame_count = static_cast<int32_t>(frames);
    clip_.frame_time = frame_time;
    const int64_t total = frames * clip_.channel_count;
    // Each value needs at least two bytes (a digit and a separator), so a short file cannot make
    // the parser reserve much memory.
    clip_.motion.reserve(static_cast<size_t>(std::min<int64_t>(total, lex_.remaining() / 2 + 1)));
    // One frame per line, exactly channel_count values on it: a short row followed by a long one
    // of the same total would otherwise shift every later value by a channel.
    const int64_t channels = clip_.channel_count;
    int row_line = time_token.line;  // the line of the current frame's row
    for (int64_t i = 0; i < total; ++i) {
      const Token t = lex_.next();
      const int64_t f = i / channels, c = i % channels;
      if (t.text.empty())
        fail(t.line, "MOTION truncated: expected " + std::to_string(frames) + " frames x " +
                         std::to_string(channels) + " channels = " + std::to_string(total) +
                         " values, got " + std::to_string(i) + " (frame " + std::to_string(f) +
                         " is incomplete)");
      if (c == 0) {
        if (t.line == row_line)
          fail(t.line, f == 0 ? std::string("MOTION frame 0 starts on the Frame Time line")
                              : "MOTION frame " + std::to_string(f - 1) + " has more than " +
                                    std::to_string(channels) + " values on its line");
        row_line = t.line;
      } else if (t.line != row_line) {
        fail(row_line, "MOTION frame " + std::to_string(f) + " has " + std::to_string(c) +
                           " values on its line, expected " + std::to_string(channels) +
                           " (one frame per line)");
      }
      double v = 0.0;
      NumberStatus s = parse_decimal(t.text, v);
      const std::string where = "MOTION frame " + std::to_string(f) + ", channel " + std::to_string(c);
      if (s != NumberStatus::Ok) fail_number(t, s, where);
      if (std::abs(v) > kMaxMotionMagnitude)
        fail(t.line, "value " + quote(t.text) + " in " + where + " is out of range (|value| <= 1e6)");
      clip_.motion.push_back(static_cast<float>(v));
    }
    const Token extra = lex_.next();
    if (!extra.text.empty() && extra.line == row_line)
      fail(extra.line, "MOTION frame " + std::to_string(frames - 1) + " has more than " +
                           std::to_string(channels) + " values on its line");
    if (!extra.text.empty())
      fail(extra.line, "extra values after the declared " + std::to_string(frames) +
                           " frames: " + quote(extra.text));
  }

  void resolve_unit(LengthUnit unit) {
    if (unit == LengthUnit::Auto) {
      std::vector<double> y(clip_.joints.size());
      double lo = 0.0, hi = 0.0;
      for (size_t i = 0; i < clip_.joints.size(); ++i) {
        const BvhJoint& j = clip_.joints[i];
        y[i] = (j.parent < 0 ? 0.0 : y[j.parent]) + j.offset.y;
        lo = i == 0 ? y[i] : std::min(lo, y[i]);
        hi = i == 0 ? y[i] : std::max(hi, y[i]);
      }
      const double height = hi - lo;
      unit = height < kMetresBelow ? LengthUnit::Metres
             : height < kCmuBelow  ? LengthUnit::CmuUnits
                                   : LengthUnit::Centimetres;
    }
    clip_.metres_per_unit = metres_per_unit(unit);
  }

  Lexer lex_;
  std::string_view source_;
  BvhClip clip_;
  std::vector<Open> stack_;
  std::unordered_set<std::string> names_;
};

}  // namespace

double metres_per_unit(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::Metres:
      return 1.0;
    case LengthUnit::Centimetres:
      return 0.01;
    case LengthUnit::CmuUnits:
      return kMetresPerCmuUnit;
    case LengthUnit::Auto:
      break;
  }
  return 0.0;
}

BvhClip parse_bvh(std::string_view text, std::string_view source, LengthUnit unit) {
  return Parser(text, source).parse(unit);
}

BvhClip load_bvh(const std::filesystem::path& path, LengthUnit unit) {
  return parse_bvh(read_input_text(path, "BVH file", kMaxFileBytes), path.string(), unit);
}

Skeleton skeleton_from_bvh(const BvhClip& clip) {
  assert(clip.metres_per_unit > 0.0);
  Skeleton s;
  const size_t n = clip.joints.size();
  s.names.reserve(n);
  s.parents.reserve(n);
  s.offsets.reserve(n);
  s.is_end_site.reserve(n);
  for (const BvhJoint& j : clip.joints) {
    s.names.push_back(j.name);
    s.parents.push_back(j.parent);
    s.offsets.push_back(glm::vec3(j.offset * clip.metres_per_unit));
    s.is_end_site.push_back(j.end_site ? 1 : 0);
  }
  return s;
}

void bvh_frame_pose(const BvhClip& clip, int frame, std::span<glm::quat> local_rotations,
                    std::span<glm::vec3> local_translations) {
  assert(local_rotations.size() == clip.joints.size());
  assert(local_translations.size() == clip.joints.size());
  assert(frame >= 0 && frame < clip.frame_count);
  // Out-of-range arguments are clamped in release builds rather than read out of bounds; a clip
  // whose motion is shorter than frame_count x channel_count (not one parse_bvh makes) gives
  // the rest pose.
  const size_t n =
      std::min({clip.joints.size(), local_rotations.size(), local_translations.size()});
  frame = std::clamp(frame, 0, std::max(clip.frame_count - 1, 0));
  const size_t row_end =
      (static_cast<size_t>(frame) + 1) * static_cast<size_t>(std::max(clip.channel_count, 0));
  const bool has_motion = clip.frame_count > 0 && clip.motion.size() >= row_end;
  static const glm::dvec3 kAxes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (size_t i = 0; i < n; ++i) {
    const BvhJoint& joint = clip.joints[i];
    glm::dquat rotation(1.0, 0.0, 0.0, 0.0);
    glm::dvec3 translation = joint.offset;
    for (size_t c = 0; c < joint.channels.size() && has_motion; ++c) {
      const int index = joint.first_channel + static_cast<int>(c);
      if (index < 0 || index >= clip.channel_count) break;
      const double v = clip.value(frame, index);
      const int channel = static_cast<int>(joint.channels[c]);
      if (channel < 3) {
        translation[channel] = v;  // a position channel replaces the OFFSET on its axis
      } else {
        rotation = rotation * glm::angleAxis(glm::radians(v), kAxes[channel - 3]);
      }
    }
    local_rotations[i] = glm::quat(glm::normalize(rotation));
    local_translations[i] = glm::vec3(translation * clip.metres_per_unit);
  }
}

}  // namespace crowdsynth
