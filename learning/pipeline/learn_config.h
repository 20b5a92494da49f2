#pragma once
// The learner's configuration file (JSON), e.g. learning/configs/default.json:
//   {
//     "comment": "...",                 // optional, ignored
//     "samples_per_cycle": 64,          // T, integer 16..1024 (default 64)
//     "sources": 3,                     // n of the model file, integer 1..16 (default 3)
//     "style_balance": 0,               // b, number in [0, 1] (default 0), see below
//     "styles": [                       // non-empty
//       { "name": "straight",           // [A-Za-z0-9_.-], 1..64 characters, unique
//         "comment": "...",             // optional
//         "clips": [ { "file": "lasagnaphil-gengine_cmu16-retargeted-30fps/16_15_walk.bvh",
//                      "map": "cmu16_retargeted", "held_out": false }, ... ] }, ... ]
//     "search": { "coarse_harmonics": 6, "grow": true, "restarts": 4, "max_runs": 4,
//                 "confirmations": 2, "delay_multistarts": 16, "multistart_rounds": 3,
//                 "seed": 1 }       // optional, each field too: the anechoic global search
//   }
// "search" sets the demixing's global search (demixing/anechoic.h: AnechoicOptions, and
// docs/learner.md); its defaults are the measured good ones. `crowdsynth learn --seed` overrides
// "seed".
// "style_balance" weights the styles in the anechoic fit: each training cycle of a style with c
// cycles counts (most / c)^b times, most the largest style's count (b = 0: every cycle once, so
// the styles weigh as their cycle counts; b = 1: every style weighs the same). The style mean
// cycles and each style's weights stay the style's own (demixing/anechoic.h: group_weight).
// "file" is relative to the mocap folder (--mocap, $CROWDSYNTH_MOCAP_DIR or ../shared/mocap) and
// names an existing file; no file may be listed twice. "map" is either a name, meaning
// <config folder>/joint_maps/<map>.json, or a path to a map file (it contains a '/' or ends in
// ".json"), relative to the config file's folder unless absolute. "held_out" (default false)
// clips are kept out of the fit and used for held-out VAF; every style needs a training clip.
// Style names are restricted so that the CLI can name them in lists (`render --styles a,b`,
// `export-bvh --blend a=0.5,b=0.5`). Unknown fields are errors (a misspelt "held_out" would
// otherwise silently train on a held-out clip).
#include <filesystem>
#include <string>
#include <vector>

#include "data/canonical_skeleton.h"
#include "data/mocap_dataset.h"
#include "demixing/anechoic.h"

namespace crowdsynth::learn {

struct LearnClip {
  std::filesystem::path file;  // resolved
  std::string map_name;
  std::filesystem::path map_file;  // resolved
  JointMap map;                    // loaded from map_file
  bool held_out = false;
  std::string field;  // "styles[s].clips[k]", for messages
};

struct LearnStyle {
  std::string name;
  std::vector<LearnClip> clips;
  std::string field;  // "styles[s]"
};

struct AnechoicSearch {
  AnechoicOptions options;  // sources and threads are set by the pipeline
  bool seed_given = false;  // "seed" was in the file
};

struct LearnConfig {
  std::filesystem::path source;  // the config file
  int samples_per_cycle = 64;
  int sources = 3;
  double style_balance = 0.0;  // b of "style_balance", in [0, 1]
  std::vector<LearnStyle> styles;
  AnechoicSearch search;

  // Training (held_out == false) or held-out clips as data-set entries.
  std::vector<MocapClipEntry> entries(bool held_out) const;
};

// Parses and validates, and loads every joint map. Every error is an InputError of one line that
// names the config file and the field, e.g.
//   "default.json: styles[2].clips[0].file: /m/16_99.bvh does not exist"
//   "default.json: sources: 0 is outside 1..16"
//   "default.json: styles[0].clips[1].map: <the joint map's own error>"
LearnConfig load_learn_config(const std::filesystem::path& path,
                              const std::filesystem::path& mocap_dir);

// build_mocap_dataset over the config's training clips; a style left without an accepted cycle
// is rethrown as an InputError naming the config file and the style's field:
//   "default.json: styles[1] 'mj': no accepted gait cycle: <clip>: <reason>; <clip>: <reason>"
// and more sources than the fit can have (config.sources > learned DOFs x styles) is an
// InputError naming "sources".
MocapDataset build_training_dataset(const LearnConfig& config, const MocapDatasetOptions& options);

// The anechoic fit's group weights for "style_balance" b (AnechoicOptions::group_weight):
// element g is (most / cycles[g])^b, most the largest count; empty when b == 0 (every cycle
// counts once, bitwise the unweighted fit). Throws std::invalid_argument unless every count is
// > 0 and 0 <= b <= 1.
std::vector<double> style_balance_weights(const std::vector<int>& cycles, double balance);

// Whether `name` is a valid style name: 1..64 characters of [A-Za-z0-9_.-].
bool valid_style_name(const std::string& name);

// The same from the config's text (what load_learn_config does after reading `path`): `path`
// names the config in messages and locates its joint_maps/ folder. Throws InputError likewise.
LearnConfig parse_learn_config(const std::string& text, const std::filesystem::path& path,
                               const std::filesystem::path& mocap_dir);

}  // namespace crowdsynth::learn
