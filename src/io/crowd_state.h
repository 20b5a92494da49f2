#pragma once
// Recorded crowd state (`crowdsynth simulate --out state.bin`, read by `render --state`): per
// output frame, everything the GPU animation's mix + FK passes and the renderer need to draw that
// frame without re-simulating it.
//
// File layout, version 7 (little-endian, no padding; every float is IEEE-754 binary32, the exact
// value the GPU consumes, so nothing narrower would reproduce the frames bit for bit):
//   offset  size  field
//        0     8  magic "CSSTATE1" (the format family; the version field tells the layout)
//        8     4  u32 version (7; versions 1 .. 6 are still read, see below)
//       12     4  u32 header bytes (80)
//       16     4  u32 characters        (1 .. 1,000,000)
//       20     4  u32 styles            (1 .. 64, the model's styles)
//       24     4  u32 sources           (1 .. 64, oscillators per character)
//       28     4  u32 joints            (1 .. 1024, the model's skeleton)
//       32     8  u64 frames            (1 .. 10,000,000)
//       40     8  f64 fps               ([1, 1000], frame f shows time f / fps)
//       48     8  u64 model fingerprint (FNV-1a 64 of the model file's bytes)
//       56     8  u64 scene fingerprint (FNV-1a 64 of the scene file's bytes and --count)
//       64     4  u32 body types T      (1 .. 256; type 0 is the model's procedural humanoid)
//       68     4  u32 character file table bytes (the sum over types 1 .. T-1 of 12 + path bytes)
//       72     4  u32 CRC-32 (io/checksum.h) of the tints, character files and bodies
//       76     4  u32 CRC-32 of bytes 0 .. 75
//       80        tints: characters x 8 f32 (upper RGBA, lower RGBA; finite)
//        then     character files, one per body type 1 .. T-1: u64 body fingerprint
//                   (crowd/scene_bodies.h), u32 path bytes L (1 .. 4096), L bytes of path (UTF-8,
//                   no NUL): the character file as the recording resolved it (absolute)
//        then     bodies: characters x (u32 type (< T), f32 height scale, f32 width scale
//                   (each finite, in (0, 100]))
//        then     frames x frame record, each frame_bytes(header) long:
//                   7 f32 camera: position xyz, target xyz, vertical fov (degrees, (0, 180));
//                                 position and target at least 1 mm apart
//                   characters x 4 f32 control: root x, root z, heading (rad), cadence (Hz, > 0)
//                   characters x styles f32 blend weights (finite, >= 0)
//                   characters x sources f32 oscillator y, then the same for y' (finite)
//                   characters x f32 stride amplitude (CharacterControl::gait, in [0, 1])
//                   characters x 8 f32 foot plants (CharacterControl::plant): left target x, z,
//                                 weight, clearance, right target x, z, weight, clearance
//                                 (targets finite, within +-1e6 m; FootPlant::weight and
//                                 FootPlant::clear, each in [0, 1], both above 0 for a foot
//                                 being let go)
//                   u32 CRC-32 of the frame's floats
// The file size must be exactly the sum of the parts. Frames have a fixed size, so a range render
// seeks straight to its first frame; a damaged byte is refused naming the header, the preamble
// (tints, character files, bodies) or the frame. Version 6 is the same with 6 f32 foot plants
// per character: left target x, z, weight, right target x, z, weight, weights in [-1, 1] (a
// weight w > 0 the plant's, w < 0 the unplanted foot's clearance -w: never both above 0).
// Version 5 is version 6 with plant weights in [0, 1] only (no swing clearance). Version 4 is the same without the foot plants
// (no foot is planted: the roots of a version-4 file were anchored to the feet). Version 3 is
// version 4 without the stride
// amplitudes (every character walks at amplitude 1). Version 2 is the same without the checksums
// (header bytes 72, no CRC after a frame). Version 1 is version 2 without offsets 64 .. 71 (header
// bytes 64), the character files and the bodies: every character wears the humanoid at scale 1.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace crowdsynth {

inline constexpr uint32_t kCrowdStateVersion = 7;
inline constexpr uint32_t kCrowdStateHeaderBytesV1 = 64;
inline constexpr uint32_t kCrowdStateHeaderBytesV2 = 72;
inline constexpr uint32_t kCrowdStateHeaderBytes = 80;

// The fixed header. `version` is the layout a reader found or a writer writes (1 .. 6; a writer
// writes version 1 only for files without bodies, so old files read back to their bytes).
struct CrowdStateHeader {
  uint32_t version = kCrowdStateVersion;
  uint32_t characters = 0, styles = 0, sources = 0, joints = 0;
  uint64_t frames = 0;
  double fps = 30.0;
  uint64_t model_fingerprint = 0, scene_fingerprint = 0;
};

// One character's clothing tints (as gpu::InstanceData's).
struct CrowdStateTint {
  glm::vec4 upper{1.0f}, lower{1.0f};
};

// A body type besides the procedural humanoid: the character file (docs/characters.md) it was
// loaded from, as the recording resolved it, and the fingerprint of the body it built
// (body_type_fingerprint in crowd/scene_bodies.h), which render --state checks after loading it.
struct CrowdStateCharacterFile {
  std::string path;
  uint64_t body_fingerprint = 0;
};

// One character's body (as anim/crowd_bodies.h's CharacterBody).
struct CrowdStateBody {
  uint32_t type = 0;  // 0: the humanoid, t > 0: files[t - 1]
  float height_scale = 1.0f, width_scale = 1.0f;
};

// What the characters wear: body types 1 .. files.size() and one body per character. Empty
// `characters` means every character wears the humanoid at scale 1 (all a version-1 file holds).
struct CrowdStateBodies {
  std::vector<CrowdStateCharacterFile> files;
  std::vector<CrowdStateBody> characters;
};

// One frame: the camera, then per character the control, blend row and oscillator state of the
// simulation step the frame shows.
struct CrowdStateFrame {
  glm::vec3 camera_position{0.0f}, camera_target{0.0f};
  float camera_fov_degrees = 40.0f;
  std::vector<glm::vec4> controls;  // characters: x, z, heading, cadence
  std::vector<float> blends;        // characters x styles
  std::vector<float> y, ydot;       // characters x sources each
  // characters: stride amplitudes (CharacterControl::gait); a writer takes empty as all 1, and a
  // version below 4 can only record 1; a reader of those versions gives all 1.
  std::vector<float> gait;
  // characters x 8: left target x, z, weight, clearance, right target x, z, weight, clearance
  // (CharacterControl::plant); a writer takes empty as no plants, a version below 5 can only
  // record weights and clearances 0, version 5 no clearance and version 6 no foot with both; a
  // reader of versions below 5 gives all 0.
  std::vector<float> plants;
};

// Bytes of one frame record (h.version's layout: version 3 adds the record's checksum).
uint64_t crowd_state_frame_bytes(const CrowdStateHeader& h);

// FNV-1a, 64 bit (the fingerprints above).
uint64_t fnv1a64(std::span<const uint8_t> bytes, uint64_t seed = 0xcbf29ce484222325ull);

// Streams a state file to "<path>.tmp" and renames it to `path` in finish(); destroyed without
// finish() (an exception, an interrupt) it removes the temporary file. Throws InputError for a
// header outside the limits above, bodies out of range (or any body at all in a version-1 header)
// or a frame of the wrong sizes or with bad values (the reader's checks, so nothing is written
// that cannot be read), std::runtime_error on I/O failure.
class CrowdStateWriter {
 public:
  CrowdStateWriter(std::filesystem::path path, const CrowdStateHeader& header,
                   std::span<const CrowdStateTint> tints, const CrowdStateBodies& bodies = {});
  ~CrowdStateWriter();
  CrowdStateWriter(const CrowdStateWriter&) = delete;
  CrowdStateWriter& operator=(const CrowdStateWriter&) = delete;
  void add(const CrowdStateFrame& frame);
  // Throws std::logic_error unless exactly header.frames frames were added.
  void finish();

 private:
  std::filesystem::path path_, tmp_;
  CrowdStateHeader header_;
  std::ofstream out_;
  std::vector<float> scratch_;
  uint64_t added_ = 0;
  bool finished_ = false;
};

// Reads a state file (version 1 .. 4): the constructor validates the header, the tints, the
// character files' paths, the bodies and the file size; a frame
// is validated when it is read. Every problem is an InputError "<file>: <what>" in one line.
class CrowdStateReader {
 public:
  explicit CrowdStateReader(const std::filesystem::path& path);
  // The same over bytes in memory (kept by reference; `source` names them in messages).
  CrowdStateReader(std::span<const uint8_t> bytes, std::string source);
  ~CrowdStateReader();
  CrowdStateReader(const CrowdStateReader&) = delete;
  CrowdStateReader& operator=(const CrowdStateReader&) = delete;

  const CrowdStateHeader& header() const { return header_; }
  const std::vector<CrowdStateTint>& tints() const { return tints_; }
  // Always one body per character (a version-1 file: the humanoid at scale 1 for all).
  const CrowdStateBodies& bodies() const { return bodies_; }
  const std::string& source() const { return source_; }
  // Frame f (< header().frames) into `frame` (resized as needed).
  void read_frame(uint64_t f, CrowdStateFrame& frame);

  class Bytes;  // the file or the memory behind the reader

 private:
  void open();
  std::string source_;
  std::unique_ptr<Bytes> bytes_;
  CrowdStateHeader header_;
  std::vector<CrowdStateTint> tints_;
  CrowdStateBodies bodies_;
  uint64_t frames_offset_ = 0;
  std::vector<float> scratch_;
};

}  // namespace crowdsynth
