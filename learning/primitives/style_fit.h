#pragma once
// A new style against a learned model's frozen sources and delays (`crowdsynth learn
// --add-style`): per learned DOF i the mean m_i and weights w_ij of
//     x_i(t) = m_i + sum_j w_ij s_j(t + shift - tau_ij)
// by linear least squares over the style's mean cycle, with one phase shift for the whole style
// (the new clip's heel strike need not fall on the model's phase 0). The sources are evaluated as
// the runtime evaluates them (src/anim/synergy_mixing.h: periodic Catmull-Rom).
#include <Eigen/Dense>

#include "anim/synergy_model.h"

namespace crowdsynth::learn {

struct StyleFit {
  Eigen::MatrixXd weights;  // learned DOFs x sources
  Eigen::VectorXd means;    // learned DOFs
  // Samples: the cycle's sample t is the model's time t + shift, in [0, T). The style's heel
  // strike therefore falls at model phase shift / T.
  double shift = 0.0;
  // Mean-cycle VAF: 1 - SSE / SST over every learned DOF and sample, SST about each DOF's mean
  // (0 when the cycle is constant).
  double vaf = 0.0;
};

// Fits `cycle` (learned DOFs x model.samples, the DOFs in model.dofs order, DOF units) to the
// model's sources and delays. The shift is searched on a grid of shift_step samples over the
// whole cycle, then refined by golden-section search within one step of the grid's best. Throws
// std::invalid_argument when the cycle's size does not match the model or shift_step is not in
// (0, 1].
StyleFit fit_style_to_model(const SynergyModel& model, const Eigen::MatrixXd& cycle,
                            double shift_step = 0.25);

// The fitted style's cycle: x_i(t) of the fit, learned DOFs x model.samples.
Eigen::MatrixXd style_fit_cycle(const SynergyModel& model, const StyleFit& fit);

}  // namespace crowdsynth::learn
