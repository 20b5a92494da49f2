#pragma once
// Mocap data set builder: BVH clips -> retargeted canonical joint angles -> gait cycles ->
// TrialSet (one Trial per accepted cycle, group = style index), with a report of what went where.
#include <Eigen/Dense>
#include <filesystem>
#include <string>
#include <vector>

#include "base/input_error.h"
#include "data/canonical_skeleton.h"
#include "data/gait_cycles.h"
#include "data/joint_angles.h"
#include "data/trial_set.h"

namespace crowdsynth::learn {

// One input clip: its file, the joint map of its skeleton family and its style name. Styles are
// numbered (groups 0..G-1) in order of first appearance.
struct MocapClipEntry {
  std::filesystem::path path;
  JointMap map;
  std::string style;
};

struct MocapDatasetOptions {
  GaitCycleOptions cycles;
  JointAngleOptions angles;
  // A rotation DOF is dropped when its RMS deviation from its mean, over every sample of every
  // accepted cycle of every style, is below this (degrees). 0.5 deg, measured on the 26 CMU-16
  // clips: their constant channels (toes, clavicles) have RMS < 1e-8 deg, the hand twist 0.001-
  // 0.002 deg, the knee twist/abduction residue of CMU's 1-DOF knee 0.22-0.44 deg, and the least
  // active real channels 0.78-0.91 deg (rhand.rx, radius ry). With 100STYLE no DOF is below 1.8
  // deg.
  double min_rotation_rms_deg = 0.5;
  // The same for the root height (metres): 1 mm (measured RMS: 1.8 cm on CMU-16, 3.1 cm with
  // 100STYLE).
  double min_height_rms_m = 0.001;
};

// Where one trial came from.
struct TrialOrigin {
  int clip = 0;   // index into the entries
  int cycle = 0;  // index into that clip's ClipCycles::cycles
};

struct ClipReport {
  std::string path;
  std::string style;
  std::string map;
  int frames = 0;
  double duration_s = 0.0;
  double scale = 1.0;  // canonical / source leg length
  int cycles_found = 0;
  int cycles_accepted = 0;
  // Why the clip gave no training cycle (empty when cycles_accepted > 0): "no gait cycle
  // detected (...)" when it has fewer than two left heel strikes (standing, too short, feet never
  // leave the floor), else "all N cycles rejected: #0 <reason>; #1 <reason>; ...".
  std::string no_cycle_reason;
  std::vector<GaitCycle> cycles;  // every cycle with its measurements (x kept for accepted ones)
};

struct RejectedCycle {
  std::string clip;
  int cycle = 0;
  int start_frame = 0;
  int end_frame = 0;
  std::string reason;
};

struct StyleReport {
  std::string name;
  int group = 0;
  std::vector<std::string> clips;
  int cycles = 0;                // accepted
  double mean_duration_s = 0.0;  // over accepted cycles
  double mean_speed_mps = 0.0;   // canonical body
  double mean_source_speed_mps = 0.0;
  double mean_curvature_deg = 0.0;
  double mean_abs_curvature_deg = 0.0;
};

struct DroppedDof {
  int dof = 0;  // index in the full DOF vector (joint_angles.h)
  std::string name;
  double rms = 0.0;    // degrees for rotations, metres for the root height
  double value = 0.0;  // its mean, used to refill the full vector
  std::string reason;
};

struct MocapDatasetReport {
  std::vector<ClipReport> clips;
  std::vector<StyleReport> styles;
  std::vector<RejectedCycle> rejected;
  std::vector<DroppedDof> dropped;
  // kept_dofs[r] = full DOF index of trial row r; kept_names[r] its name.
  std::vector<int> kept_dofs;
  std::vector<std::string> kept_names;
  int full_dof_count = kJointAngleDofCount;
};

struct MocapDataset {
  TrialSet trials;
  std::vector<TrialOrigin> origins;  // one per trial
  MocapDatasetReport report;
};

// A style that ends with no accepted gait cycle. what() is one line:
//   "style '<style>' has no accepted gait cycle: <detail>"
// where detail lists, per clip of the style, "<file>: <ClipReport::no_cycle_reason>" ("; "-separated).
class StyleWithoutCycles : public InputError {
 public:
  StyleWithoutCycles(const std::string& style, const std::string& detail)
      : InputError("style '" + style + "' has no accepted gait cycle: " + detail), style_(style), detail_(detail) {}
  const std::string& style() const { return style_; }
  const std::string& detail() const { return detail_; }

 private:
  std::string style_, detail_;
};

// Builds the data set. Throws InputError for unreadable or invalid BVH files and mismatched joint
// maps (naming the clip, the map and the joint), StyleWithoutCycles when no cycle is accepted in
// some style, InputError when every DOF is near-constant, and std::invalid_argument for an empty
// entry list or options that gait_cycles rejects. Clips without an accepted cycle in a style that
// has others are not an error: their ClipReport::no_cycle_reason says why.
MocapDataset build_mocap_dataset(const std::vector<MocapClipEntry>& entries,
                                 const MocapDatasetOptions& options = {});

// Full DOF matrix (kJointAngleDofCount x T) from a matrix of the kept rows (a trial or a
// synthesised cycle): kept rows are copied to their DOF index, dropped DOFs are filled with their
// mean. Throws std::invalid_argument when the row count differs from report.kept_dofs.size().
Eigen::MatrixXd expand_dofs(const Eigen::MatrixXd& kept, const MocapDatasetReport& report);

}  // namespace crowdsynth::learn
