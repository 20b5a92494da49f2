#pragma once
// Learned results -> the runtime's SynergyModel (src/anim/synergy_model.h), ready for
// save_model(): canonical skeleton, the full DOF layout (learned and dropped DOFs), the anechoic
// sources and delays, per-style weights, means, cadence, speed, curvature and foot-contact
// windows, default oscillator parameters and provenance.
#include <string>

#include <nlohmann/json.hpp>

#include "demixing/anechoic.h"
#include "anim/synergy_model.h"
#include "data/mocap_dataset.h"

namespace crowdsynth::learn {

// The runtime's DOF layout for the learner's DOF vector (joint_angles.h): kJointAngleDofCount
// channels in that order, learned where the data set kept the DOF, else fixed at its mean.
std::vector<DofChannel> canonical_dof_channels(const MocapDatasetReport& report);

// `provenance` is stored as the model's provenance JSON (with the learner version added).
// Throws std::invalid_argument when the fit does not match the data set (DOF or group counts).
SynergyModel build_synergy_model(const MocapDataset& data, const AnechoicFit& fit,
                                 nlohmann::json provenance);

}  // namespace crowdsynth::learn
