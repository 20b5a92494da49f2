#include "demixing/refit.h"

#include <stdexcept>
#include <string>

#include "demixing/anechoic_als.h"
#include "demixing/spectral_problem.h"
#include "demixing/vaf.h"

namespace crowdsynth::learn {

namespace {
void check_sizes(const MixtureModel& model, const TrialSet& trials) {
  validate_model(model);
  validate_trials(trials);
  if (trials[0].x.rows() != model.dof_count() || trials[0].x.cols() != model.samples) {
    throw std::invalid_argument("refit: trials are " + std::to_string(trials[0].x.rows()) + "x" +
                                std::to_string(trials[0].x.cols()) + ", the model is " +
                                std::to_string(model.dof_count()) + "x" +
                                std::to_string(model.samples));
  }
}
}  // namespace

MixtureModel refit_weights(const MixtureModel& model, const TrialSet& trials) {
  check_sizes(model, trials);
  const GroupMeans data = group_means(trials);
  const int n = model.source_count();
  const int d = model.dof_count();
  const std::vector<Eigen::MatrixXd> ds = delayed_sources(model);
  MixtureModel out = model;
  out.weights.assign(static_cast<std::size_t>(data.groups), Eigen::MatrixXd(d, n));
  out.means.resize(d, data.groups);
  Eigen::MatrixXd design(model.samples, n + 1);
  Eigen::MatrixXd targets(model.samples, data.groups);
  for (int i = 0; i < d; ++i) {
    design.col(0).setOnes();
    design.rightCols(n) = ds[static_cast<std::size_t>(i)].transpose();
    for (int g = 0; g < data.groups; ++g) targets.col(g) = data.cycles.row(g * d + i).transpose();
    const Eigen::MatrixXd coef = design.completeOrthogonalDecomposition().solve(targets);
    for (int g = 0; g < data.groups; ++g) {
      out.means(i, g) = coef(0, g);
      out.weights[static_cast<std::size_t>(g)].row(i) = coef.col(g).tail(n).transpose();
    }
  }
  return out;
}

RefitResult refit_weights_and_delays(const MixtureModel& model, const TrialSet& trials,
                                     const RefitOptions& options) {
  check_sizes(model, trials);
  const GroupMeans data = group_means(trials);
  const SpectralProblem p = spectral_problem(data, max_harmonic(data.samples));
  SpectralState x = spectral_sources(p, model);
  x.w = Eigen::MatrixXd::Zero(p.rows(), model.source_count());
  for (int i = 0; i < p.dofs; ++i)
    for (int j = 0; j < x.sources(); ++j) x.tau(i, j) = wrap_delay(x.tau(i, j), p.samples);
  solve_weights(p, x);
  AlsSettings s;
  s.max_iterations = options.max_iterations;
  s.tolerance = options.tolerance;
  s.update_sources = false;
  AlsReport report;
  refine(p, x, s, report);
  RefitResult out;
  out.model = to_mixture_model(p, x);
  out.sse_history = std::move(report.sse_history);
  out.iterations = report.iterations;
  out.converged = report.converged;
  out.vaf = p.sst > 0.0 ? 1.0 - out.sse_history.back() / p.sst : 1.0;
  return out;
}

}  // namespace crowdsynth::learn
