#include "primitives/model_builder.h"

#include <cmath>
#include <stdexcept>

#include "data/canonical_skeleton.h"
#include "data/joint_angles.h"
#include "pipeline/learner_version.h"

namespace crowdsynth::learn {
namespace {

// Mean of the valid (>= 0) phases of the style's accepted cycles, or `fallback`.
double mean_phase(const MocapDataset& data, int group, double GaitCycle::*field, double fallback) {
  double sum = 0.0;
  int n = 0;
  for (size_t t = 0; t < data.trials.size(); ++t) {
    if (data.trials[t].group != group) continue;
    const TrialOrigin& o = data.origins[t];
    const GaitCycle& c = data.report.clips[o.clip].cycles[o.cycle];
    if (c.*field >= 0.0) {
      sum += c.*field;
      ++n;
    }
  }
  return n ? sum / n : fallback;
}

}  // namespace

std::vector<DofChannel> canonical_dof_channels(const MocapDatasetReport& report) {
  const int pelvis = canonical_skeleton_index(kPelvis);
  std::vector<int> kept_row(kJointAngleDofCount, -1);
  for (size_t r = 0; r < report.kept_dofs.size(); ++r) kept_row[report.kept_dofs[r]] = static_cast<int>(r);
  std::vector<DofChannel> out;
  for (int d = 0; d < kJointAngleDofCount; ++d) {
    DofChannel c;
    if (d == kRootHeightDof) {
      c.kind = DofKind::RootHeight;
      c.joint = pelvis;
    } else {
      const int joint = (d - 1) / 3;
      c.kind = joint == kPelvis ? DofKind::RootRotation : DofKind::JointRotation;
      c.joint = canonical_skeleton_index(joint);
      c.axis = static_cast<uint8_t>((d - 1) % 3);
    }
    c.learned = kept_row[d] >= 0;
    if (!c.learned)
      for (const DroppedDof& dd : report.dropped)
        if (dd.dof == d) c.fill = static_cast<float>(dd.value);
    out.push_back(c);
  }
  return out;
}

SynergyModel build_synergy_model(const MocapDataset& data, const AnechoicFit& fit, nlohmann::json provenance) {
  const MixtureModel& mm = fit.model;
  const auto& kept = data.report.kept_dofs;
  if (mm.dof_count() != static_cast<int>(kept.size()))
    throw std::invalid_argument("fit has " + std::to_string(mm.dof_count()) + " DOFs, data set keeps " +
                                std::to_string(kept.size()));
  if (mm.group_count() != static_cast<int>(data.report.styles.size()))
    throw std::invalid_argument("fit has a different number of styles than the data set");

  SynergyModel m;
  m.skeleton = canonical_skeleton();
  m.dofs = canonical_dof_channels(data.report);
  m.sources = static_cast<uint32_t>(mm.source_count());
  m.samples = static_cast<uint32_t>(mm.samples);
  for (int j = 0; j < mm.source_count(); ++j)
    for (int t = 0; t < mm.samples; ++t) m.source_samples.push_back(static_cast<float>(mm.sources(j, t)));
  for (int i = 0; i < mm.dof_count(); ++i)
    for (int j = 0; j < mm.source_count(); ++j) m.delays.push_back(static_cast<float>(mm.delays(i, j)));

  for (const StyleReport& sr : data.report.styles) {
    SynergyStyle s;
    s.name = sr.name;
    s.cycle_duration = static_cast<float>(sr.mean_duration_s);
    s.speed = static_cast<float>(sr.mean_speed_mps);
    s.curvature = static_cast<float>(sr.mean_curvature_deg);
    // Contact windows: the left foot lands at phase 0 (cycles start at left heel strikes).
    s.left_contact_begin = 0.0f;
    s.left_contact_end = static_cast<float>(mean_phase(data, sr.group, &GaitCycle::left_off_phase, 0.6));
    s.right_contact_begin = static_cast<float>(mean_phase(data, sr.group, &GaitCycle::right_on_phase, 0.5));
    s.right_contact_end = static_cast<float>(mean_phase(data, sr.group, &GaitCycle::right_off_phase, 0.1));
    const Eigen::MatrixXd& w = mm.weights[sr.group];
    for (int i = 0; i < mm.dof_count(); ++i) {
      s.means.push_back(static_cast<float>(mm.means(i, sr.group)));
      for (int j = 0; j < mm.source_count(); ++j) s.weights.push_back(static_cast<float>(w(i, j)));
    }
    m.styles.push_back(std::move(s));
  }
  // Oscillator defaults (oscillator_network.h), with the eigenfrequency of the first style's
  // measured cadence.
  m.oscillator = OscillatorParams{};
  m.oscillator.w0 = 2.0 * 3.14159265358979323846 / m.styles.front().cycle_duration;
  provenance["learner_version"] = learner_version();
  m.provenance_json = provenance.dump(1);
  m.validate("learned model");
  return m;
}

}  // namespace crowdsynth::learn
