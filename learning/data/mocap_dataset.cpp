#include "data/mocap_dataset.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <stdexcept>

#include "io/bvh.h"
#include "data/retarget_to_canonical.h"

namespace crowdsynth::learn {
namespace {

std::string no_cycle_reason(const ClipCycles& cycles) {
  if (cycles.cycles.empty()) {
    const size_t strikes = cycles.contacts.left.strikes.size();
    char text[160];
    std::snprintf(text, sizeof text,
                  "no gait cycle detected (%zu left heel strike%s in %.2f s; a cycle runs from one "
                  "left heel strike to the next)",
                  strikes, strikes == 1 ? "" : "s", cycles.duration_s);
    return text;
  }
  std::string out = "all " + std::to_string(cycles.cycles.size()) + " cycles rejected:";
  for (size_t c = 0; c < cycles.cycles.size(); ++c)
    out += (c ? "; #" : " #") + std::to_string(c) + " " + cycles.cycles[c].rejection;
  return out;
}

}  // namespace

MocapDataset build_mocap_dataset(const std::vector<MocapClipEntry>& entries,
                                 const MocapDatasetOptions& options) {
  if (entries.empty()) throw std::invalid_argument("mocap data set: no clips");
  MocapDataset out;
  MocapDatasetReport& rep = out.report;
  std::map<std::string, int> style_index;
  std::vector<std::vector<Eigen::MatrixXd>> accepted;  // per clip
  for (size_t e = 0; e < entries.size(); ++e) {
    const MocapClipEntry& entry = entries[e];
    if (!style_index.count(entry.style)) {
      const int g = static_cast<int>(rep.styles.size());
      style_index[entry.style] = g;
      StyleReport s;
      s.name = entry.style;
      s.group = g;
      rep.styles.push_back(s);
    }
    const BvhClip clip = load_bvh(entry.path);
    const CanonicalMotion motion = retarget_clip(clip, entry.map);
    const JointAngleTrack track = joint_angles(motion, options.angles);
    ClipCycles cycles = segment_gait_cycles(motion, track, options.cycles);

    ClipReport cr;
    cr.path = entry.path.string();
    cr.style = entry.style;
    cr.map = entry.map.name;
    cr.frames = motion.frame_count;
    cr.duration_s = cycles.duration_s;
    cr.scale = motion.scale;
    cr.cycles_found = static_cast<int>(cycles.cycles.size());
    cr.cycles_accepted = cycles.accepted();
    if (cr.cycles_accepted == 0) cr.no_cycle_reason = no_cycle_reason(cycles);
    StyleReport& sr = rep.styles[style_index[entry.style]];
    sr.clips.push_back(cr.path);
    for (size_t c = 0; c < cycles.cycles.size(); ++c) {
      GaitCycle& gc = cycles.cycles[c];
      if (!gc.accepted) {
        rep.rejected.push_back(
            {cr.path, static_cast<int>(c), gc.start_frame, gc.end_frame, gc.rejection});
        gc.x.resize(0, 0);
        continue;
      }
      Trial t;
      t.x = gc.x;
      t.group = sr.group;
      out.trials.push_back(std::move(t));
      out.origins.push_back({static_cast<int>(e), static_cast<int>(c)});
      sr.cycles += 1;
      sr.mean_duration_s += gc.duration_s;
      sr.mean_speed_mps += gc.speed_mps;
      sr.mean_source_speed_mps += gc.source_speed_mps;
      sr.mean_curvature_deg += gc.curvature_deg;
      sr.mean_abs_curvature_deg += std::abs(gc.curvature_deg);
    }
    cr.cycles = std::move(cycles.cycles);
    rep.clips.push_back(std::move(cr));
  }
  for (StyleReport& s : rep.styles) {
    if (s.cycles == 0) {
      std::string detail;
      for (const ClipReport& c : rep.clips)
        if (c.style == s.name) detail += (detail.empty() ? "" : "; ") + c.path + ": " + c.no_cycle_reason;
      throw StyleWithoutCycles(s.name, detail);
    }
    const double n = s.cycles;
    s.mean_duration_s /= n;
    s.mean_speed_mps /= n;
    s.mean_source_speed_mps /= n;
    s.mean_curvature_deg /= n;
    s.mean_abs_curvature_deg /= n;
  }

  // Near-constant DOFs over all accepted samples.
  const int dofs = kJointAngleDofCount;
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(dofs), sq = Eigen::VectorXd::Zero(dofs);
  double count = 0.0;
  for (const Trial& t : out.trials) {
    sum += t.x.rowwise().sum();
    count += static_cast<double>(t.x.cols());
  }
  const Eigen::VectorXd mean = sum / count;
  for (const Trial& t : out.trials)
    sq += (t.x.colwise() - mean).array().square().matrix().rowwise().sum();
  const Eigen::VectorXd rms = (sq / count).cwiseSqrt();
  const double rad2deg = 180.0 / std::numbers::pi;
  for (int d = 0; d < dofs; ++d) {
    const bool height = d == kRootHeightDof;
    const double value = height ? rms[d] : rms[d] * rad2deg;
    const double limit = height ? options.min_height_rms_m : options.min_rotation_rms_deg;
    if (value < limit) {
      rep.dropped.push_back({d, dof_name(d), value, mean[d],
                             "RMS " + std::to_string(value) + (height ? " m" : " deg") + " < " +
                                 std::to_string(limit) + (height ? " m" : " deg") +
                                 " over all accepted cycles (near-constant)"});
    } else {
      rep.kept_dofs.push_back(d);
      rep.kept_names.push_back(dof_name(d));
    }
  }
  if (rep.kept_dofs.empty())
    throw InputError("mocap data set: every DOF is near-constant over the accepted cycles");
  if (!rep.dropped.empty()) {
    for (Trial& t : out.trials) {
      Eigen::MatrixXd x(static_cast<Eigen::Index>(rep.kept_dofs.size()), t.x.cols());
      for (size_t r = 0; r < rep.kept_dofs.size(); ++r)
        x.row(static_cast<Eigen::Index>(r)) = t.x.row(rep.kept_dofs[r]);
      t.x = std::move(x);
    }
  }
  validate_trials(out.trials);
  return out;
}

Eigen::MatrixXd expand_dofs(const Eigen::MatrixXd& kept, const MocapDatasetReport& report) {
  if (kept.rows() != static_cast<Eigen::Index>(report.kept_dofs.size()))
    throw std::invalid_argument("expand_dofs: expected " + std::to_string(report.kept_dofs.size()) +
                                " rows, got " + std::to_string(kept.rows()));
  Eigen::MatrixXd full(report.full_dof_count, kept.cols());
  for (const DroppedDof& d : report.dropped) full.row(d.dof).setConstant(d.value);
  for (size_t r = 0; r < report.kept_dofs.size(); ++r)
    full.row(report.kept_dofs[r]) = kept.row(static_cast<Eigen::Index>(r));
  return full;
}

}  // namespace crowdsynth::learn
