#include "demixing/anechoic_starts.h"

#include <cmath>
#include <complex>
#include <stdexcept>

namespace crowdsynth::learn {

namespace {

// ALS iterations of each one-source fit: with one source the fit converges in tens of
// iterations (measured on the synthetic mixtures of tests/learning); it is only a start.
constexpr int kOneSourceIterations = 50;

// Best one-source instantaneous fit y_r(k) ~ w_r S(k), w real: rank-one SVD of the rows
// [Re y_r, Im y_r] scaled by sqrt(rho_r).
SpectralState rank_one_start(const SpectralProblem& q) {
  const int rows = q.rows();
  const int kk = q.harmonics;
  Eigen::MatrixXd m(rows, 2 * kk);
  for (int r = 0; r < rows; ++r) {
    const double s = std::sqrt(q.row_weight[r]);
    m.row(r).head(kk) = q.y.row(r).real() * s;
    m.row(r).tail(kk) = q.y.row(r).imag() * s;
  }
  const Eigen::BDCSVD<Eigen::MatrixXd> svd(m, Eigen::ComputeThinU | Eigen::ComputeThinV);
  SpectralState x;
  x.s.resize(1, kk);
  x.w.resize(rows, 1);
  x.tau = Eigen::MatrixXd::Zero(q.dofs, 1);
  const double sigma = svd.singularValues()[0];
  for (int k = 0; k < kk; ++k) {
    x.s(0, k) = std::complex<double>(svd.matrixV()(k, 0), svd.matrixV()(kk + k, 0));
  }
  for (int r = 0; r < rows; ++r)
    x.w(r, 0) = svd.matrixU()(r, 0) * sigma / std::sqrt(q.row_weight[r]);
  return x;
}

AlsSettings one_source_settings(const AlsSettings& joint) {
  AlsSettings one;
  one.max_iterations = kOneSourceIterations;
  one.tolerance = joint.tolerance;
  one.reseat_every = 0;  // one source: every delay search is already global
  one.reseat_when_stalled = false;
  one.threads = joint.threads;
  return one;
}

void append_source(SpectralState& x, const SpectralState& one) {
  const Eigen::Index n = x.s.rows();
  SpectralState y;
  y.s.resize(n + 1, one.s.cols());
  y.w.resize(one.w.rows(), n + 1);
  y.tau.resize(one.tau.rows(), n + 1);
  if (n > 0) {
    y.s.topRows(n) = x.s;
    y.w.leftCols(n) = x.w;
    y.tau.leftCols(n) = x.tau;
  }
  y.s.row(n) = one.s.row(0);
  y.w.col(n) = one.w.col(0);
  y.tau.col(n) = one.tau.col(0);
  x = std::move(y);
}

}  // namespace

SpectralState start_from_model(const SpectralProblem& p, const MixtureModel& model) {
  if (model.group_count() != p.groups) {
    throw std::invalid_argument("start_from_model: model and data differ in group count");
  }
  SpectralState x = spectral_sources(p, model);
  x.w.resize(p.rows(), model.source_count());
  for (int g = 0; g < p.groups; ++g) {
    x.w.middleRows(g * p.dofs, p.dofs) = model.weights[static_cast<std::size_t>(g)];
  }
  return x;
}

SpectralState start_grow(const SpectralProblem& p, const SpectralState& fewer,
                         const AlsSettings& joint) {
  if (fewer.s.cols() != p.harmonics || fewer.w.rows() != p.rows() || fewer.tau.rows() != p.dofs ||
      fewer.sources() >= p.rows()) {
    throw std::invalid_argument("grow: the smaller model does not match the problem");
  }
  SpectralProblem residual = p;
  residual.y = p.y - model_spectra(p, fewer);
  SpectralState s = rank_one_start(residual);
  AlsReport r1;
  refine(residual, s, one_source_settings(joint), r1);
  SpectralState x = fewer;
  append_source(x, s);
  AlsReport rj;
  refine(p, x, joint, rj);
  return x;
}

SpectralState start_stagewise(const SpectralProblem& p, int sources, const AlsSettings& joint) {
  if (sources < 1 || sources > p.rows()) {
    throw std::invalid_argument("stagewise: sources must be 1..rows");
  }
  SpectralState x;
  x.s.resize(0, p.harmonics);
  x.w.resize(p.rows(), 0);
  x.tau.resize(p.dofs, 0);
  SpectralProblem residual = p;
  const AlsSettings one = one_source_settings(joint);
  for (int m = 0; m < sources; ++m) {
    if (m > 0) residual.y = p.y - model_spectra(p, x);
    SpectralState s = rank_one_start(residual);
    AlsReport r1;
    refine(residual, s, one, r1);
    append_source(x, s);
    AlsReport rj;
    refine(p, x, joint, rj);
  }
  return x;
}

}  // namespace crowdsynth::learn
