#pragma once
// The learner's configuration file (JSON), e.g. learning/configs/default.json:
//   {
//     "samples_per_cycle": 64,          // T (>= 16)
//     "sources": 3,                     // n of the model written to the model file
//     "styles": [
//       { "name": "straight",
//         "clips": [ { "file": "lasagnaphil-gengine_cmu16-retargeted-30fps/16_15_walk.bvh",
//                      "map": "cmu16_retargeted", "held_out": false }, ... ] }, ... ]
//   }
// "file" is relative to the mocap folder (--mocap, $CROWDSYNTH_MOCAP_DIR or ../shared/mocap);
// "map" names learning/configs/joint_maps/<map>.json (relative to the config file's folder) or
// is a path to a map file. "held_out" clips are kept out of the fit and used for held-out VAF.
#include <filesystem>
#include <string>
#include <vector>

#include "mocap_dataset.h"

namespace crowdsynth::learn {

struct LearnClip {
  std::filesystem::path file;  // resolved
  std::string map_name;
  std::filesystem::path map_file;  // resolved
  bool held_out = false;
};

struct LearnStyle {
  std::string name;
  std::vector<LearnClip> clips;
};

struct LearnConfig {
  std::filesystem::path source;  // the config file
  int samples_per_cycle = 64;
  int sources = 3;
  std::vector<LearnStyle> styles;

  // Training (held_out == false) or held-out clips as data-set entries, maps loaded.
  std::vector<MocapClipEntry> entries(bool held_out) const;
};

// Parses and validates; every error is an InputError naming the config file and the field
// (e.g. "default.json: styles[2].clips[0].file: ... does not exist").
LearnConfig load_learn_config(const std::filesystem::path& path, const std::filesystem::path& mocap_dir);

// The same from the config's text (what load_learn_config does after reading `path`): `path`
// names the config in messages and locates its joint_maps/ folder. Throws InputError likewise.
LearnConfig parse_learn_config(const std::string& text, const std::filesystem::path& path,
                               const std::filesystem::path& mocap_dir);

}  // namespace crowdsynth::learn
