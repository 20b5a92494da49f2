#pragma once
// Gait cycles of a canonical motion: foot contacts from forward kinematics, left heel strikes,
// segmentation from one left heel strike to the next, periodic resampling to T samples, outlier
// rejection and per-cycle measurements (duration, speed, curvature, stance/swing, contact phases).
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "data/joint_angles.h"
#include "data/retarget_to_canonical.h"

namespace crowdsynth::learn {

// Thresholds; the defaults were measured on the shared mocap (see gait_cycles.cpp for the numbers).
struct GaitCycleOptions {
  int samples = 64;  // T, samples per resampled cycle (>= 4)
  // A foot point (ankle or toe joint) is in contact when it is less than contact_height_m above
  // that point's clip floor level (10th percentile of its height) and slower than its clip's
  // speed threshold: the larger of contact_speed_mps and stance_speed_factor x the point's
  // stance speed (its median speed over the frames where it is below contact_height_m). So a
  // stance foot that slides (a retargeted or synthesized walk whose planted foot moves at
  // 0.9 m/s) still makes contacts, while clean data keeps the absolute threshold.
  double contact_height_m = 0.04;
  double contact_speed_mps = 0.7;
  double stance_speed_factor = 2.0;
  // Contact runs shorter than this are noise; swing runs shorter than this are merged (s).
  double min_run_s = 0.1;
  // Cycles whose duration lies outside [min, max] x the clip's median are rejected.
  double min_duration_ratio = 0.7;
  double max_duration_ratio = 1.4;
  // Cycles whose mean forward speed (canonical body, m/s, along the heading) is below this are
  // rejected: walking in place, backwards or shuffling is not the forward walk the model learns.
  // -infinity disables the test (tests of the synthetic walk in place).
  double min_speed_mps = 0.2;
  // Cycles whose RMS distance (over all DOFs and samples, DOF units) to the clip's mean cycle is
  // above this factor x the clip's median distance are rejected (needs >= 3 cycles in the clip).
  double rms_outlier_factor = 2.5;
  // ... and above this absolute floor (DOF units: rad, m), so that cycles which repeat almost
  // exactly (a clean synthetic walk: distances ~1e-13) are not rejected for their rounding.
  double rms_outlier_floor = 0.005;
  // Subtract the linear drift end - start over each cycle so the resampled cycle is exactly
  // periodic (sample T would equal sample 0); the drift is reported per cycle.
  bool close_cycles = true;
};

// Per-frame contact signals of one foot.
struct FootContactTrack {
  std::vector<double> ankle_height;  // metres above the clip's ankle floor level
  std::vector<double> toe_height;    // metres above the clip's toe floor level
  std::vector<double> ankle_speed;   // m/s (3-D)
  std::vector<double> toe_speed;     // m/s (3-D)
  // The clip's contact speed thresholds of the two points (m/s, GaitCycleOptions).
  double ankle_speed_threshold = 0.0;
  double toe_speed_threshold = 0.0;
  std::vector<uint8_t> contact;      // ankle or toe in contact (after run cleaning)
  std::vector<int> strikes;          // frames where a contact run starts (heel strikes)
  // The same strikes in fractional frames: where the contact test's margin (the larger of height
  // / contact_height_m and speed / the point's speed threshold, minus 1, of the better foot point) crosses
  // zero between the frame before the strike and the strike frame, linearly interpolated.
  std::vector<double> strike_times;
};

struct FootContacts {
  double ankle_floor = 0.0;  // metres (world y) of the ankle floor level
  double toe_floor = 0.0;    // metres (world y) of the toe floor level
  FootContactTrack left, right;
};

// Contact signals of both feet. Throws std::invalid_argument for an empty motion.
FootContacts foot_contacts(const CanonicalMotion& motion, const GaitCycleOptions& options = {});

struct GaitCycle {
  int start_frame = 0;  // left heel strike
  int end_frame = 0;    // next left heel strike (= next cycle's start_frame)
  // The strikes in fractional frames (FootContactTrack::strike_times): the cycle is resampled
  // from start_time to end_time, and duration_s is their difference.
  double start_time = 0.0;
  double end_time = 0.0;
  double duration_s = 0.0;
  double speed_mps = 0.0;         // mean forward speed, canonical body
  double source_speed_mps = 0.0;  // the same in the source performer's metres (speed / scale)
  double curvature_deg = 0.0;     // heading change over the cycle, degrees, + = left (CCW)
  double yaw_rate_dps = 0.0;      // curvature_deg / duration_s
  double left_stance = 0.0;       // fraction of the cycle with the left foot in contact
  double right_stance = 0.0;
  double left_swing = 0.0;  // 1 - left_stance
  double right_swing = 0.0;
  // Contact phases (fractions of the cycle, 0 = this cycle's left heel strike): the first frame
  // of each foot's contact off (toe-off) and the right foot's heel strike; -1 if none in the cycle.
  double left_off_phase = -1.0;
  double right_on_phase = -1.0;
  double right_off_phase = -1.0;
  double closure_rms = 0.0;       // RMS of (end - start) over the DOFs before closing, DOF units
  double distance_to_mean = 0.0;  // RMS distance to the clip's mean cycle
  bool accepted = true;
  std::string rejection;  // why it was rejected (empty when accepted)
  Eigen::MatrixXd x;      // kJointAngleDofCount x samples
};

struct ClipCycles {
  std::string source;
  double duration_s = 0.0;
  double median_duration_s = 0.0;
  double median_distance = 0.0;
  FootContacts contacts;
  std::vector<GaitCycle> cycles;  // every heel strike to heel strike, accepted or not
  int accepted() const;
};

// Resamples the columns [start, end] of `track` (DOF x frames) periodically to `samples` columns:
// column k is the value at frame start + k (end - start) / samples (Catmull-Rom cubic between
// frames, clamped at the clip's ends). With `close`, the linear drift (x(end) - x(start)) k /
// samples is subtracted so the result is exactly periodic. Throws std::invalid_argument unless
// 0 <= start < end < track.cols() and samples >= 1.
Eigen::MatrixXd resample_cycle(const Eigen::MatrixXd& track, double start, double end, int samples,
                               bool close);

// Segments a motion (and its DOFs from joint_angles) into left-heel-strike cycles, resamples and
// measures them, and marks outliers (GaitCycleOptions). A clip with fewer than two left heel
// strikes yields no cycles (not an error). Throws std::invalid_argument when the motion and the
// track disagree in frame count or the options are invalid.
ClipCycles segment_gait_cycles(const CanonicalMotion& motion, const JointAngleTrack& track,
                               const GaitCycleOptions& options = {});

}  // namespace crowdsynth::learn
