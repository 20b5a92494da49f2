#include "demixing/mixture_model.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "demixing/spectrum.h"
#include "demixing/vaf.h"

namespace crowdsynth::learn {

void validate_model(const MixtureModel& m) {
  const auto fail = [](const std::string& what) {
    throw std::invalid_argument("mixture model: " + what);
  };
  const Eigen::Index n = m.sources.rows();
  const Eigen::Index d = m.delays.rows();
  if (m.samples < 4 || m.sources.cols() != m.samples) fail("sources must be n x T with T >= 4");
  if (n < 1) fail("no sources");
  if (m.delays.cols() != n) fail("delays must be DOF x n");
  if (d < 1) fail("no DOFs");
  if (m.weights.empty()) fail("no groups");
  for (std::size_t g = 0; g < m.weights.size(); ++g) {
    if (m.weights[g].rows() != d || m.weights[g].cols() != n) {
      fail("weights of group " + std::to_string(g) + " must be DOF x n");
    }
    if (!m.weights[g].allFinite()) fail("weights of group " + std::to_string(g) + " not finite");
  }
  if (m.means.rows() != d || m.means.cols() != static_cast<Eigen::Index>(m.weights.size())) {
    fail("means must be DOF x groups");
  }
  if (!m.sources.allFinite()) fail("sources not finite");
  if (!m.delays.allFinite()) fail("delays not finite");
  if (!m.means.allFinite()) fail("means not finite");
}

std::vector<Eigen::MatrixXd> delayed_sources(const MixtureModel& m) {
  validate_model(m);
  const int n = m.source_count();
  const int d = m.dof_count();
  const int t_len = m.samples;
  const Eigen::MatrixXcd spec = row_spectra(m.sources);
  const int half = static_cast<int>(spec.cols());
  Eigen::MatrixXcd shifted(static_cast<Eigen::Index>(d) * n, half);
  for (int i = 0; i < d; ++i) {
    for (int j = 0; j < n; ++j) {
      const double tau = m.delays(i, j);
      const Eigen::VectorXcd f = delay_factors(tau, t_len, 0, half);
      const Eigen::Index row = static_cast<Eigen::Index>(i) * n + j;
      for (int k = 0; k < half; ++k) {
        const bool nyquist = k > 0 && 2 * k == t_len;
        shifted(row, k) =
            nyquist ? spec(j, k) * std::cos(std::numbers::pi * tau) : spec(j, k) * f[k];
      }
    }
  }
  const Eigen::MatrixXd time = rows_from_spectra(shifted, t_len);
  std::vector<Eigen::MatrixXd> out(static_cast<std::size_t>(d));
  for (int i = 0; i < d; ++i) out[static_cast<std::size_t>(i)] = time.middleRows(i * n, n);
  return out;
}

namespace {
Eigen::MatrixXd reconstruct_from(const MixtureModel& m, const std::vector<Eigen::MatrixXd>& ds,
                                 int group) {
  const int d = m.dof_count();
  Eigen::MatrixXd out(d, m.samples);
  const Eigen::MatrixXd& w = m.weights[static_cast<std::size_t>(group)];
  for (int i = 0; i < d; ++i) {
    out.row(i) = w.row(i) * ds[static_cast<std::size_t>(i)];
    out.row(i).array() += m.means(i, group);
  }
  return out;
}
}  // namespace

Eigen::MatrixXd reconstruct(const MixtureModel& m, int group) {
  validate_model(m);
  if (group < 0 || group >= m.group_count()) {
    throw std::invalid_argument("reconstruct: group " + std::to_string(group) +
                                " not in the model");
  }
  return reconstruct_from(m, delayed_sources(m), group);
}

std::vector<Eigen::MatrixXd> reconstruct(const MixtureModel& m, const TrialSet& trials) {
  validate_model(m);
  const std::vector<Eigen::MatrixXd> ds = delayed_sources(m);
  std::vector<Eigen::MatrixXd> cycles(static_cast<std::size_t>(m.group_count()));
  std::vector<Eigen::MatrixXd> out;
  out.reserve(trials.size());
  for (std::size_t r = 0; r < trials.size(); ++r) {
    const Trial& t = trials[r];
    if (t.x.rows() != m.dof_count() || t.x.cols() != m.samples) {
      throw std::invalid_argument("reconstruct: trial " + std::to_string(r) +
                                  " does not match the model's DOF x T");
    }
    if (t.group < 0 || t.group >= m.group_count()) {
      throw std::invalid_argument("reconstruct: trial " + std::to_string(r) + " has group " +
                                  std::to_string(t.group) + ", not in the model");
    }
    Eigen::MatrixXd& c = cycles[static_cast<std::size_t>(t.group)];
    if (c.size() == 0) c = reconstruct_from(m, ds, t.group);
    out.push_back(c);
  }
  return out;
}

double model_vaf(const MixtureModel& m, const TrialSet& trials) {
  return vaf(trials, reconstruct(m, trials));
}

}  // namespace crowdsynth::learn

#include <algorithm>
#include <numeric>

namespace crowdsynth::learn {

void canonicalize_sources(MixtureModel& m, const Eigen::VectorXd& group_weight) {
  validate_model(m);
  if (group_weight.size() != m.group_count()) {
    throw std::invalid_argument("canonicalize_sources: one weight per group");
  }
  const int n = m.source_count();
  std::vector<double> energy(static_cast<std::size_t>(n), 0.0);
  for (int j = 0; j < n; ++j) {
    double cubes = 0.0;
    for (int g = 0; g < m.group_count(); ++g) {
      const Eigen::MatrixXd& w = m.weights[static_cast<std::size_t>(g)];
      energy[static_cast<std::size_t>(j)] += group_weight[g] * w.col(j).squaredNorm();
      cubes += group_weight[g] * w.col(j).array().cube().sum();
    }
    if (cubes < 0.0) {
      m.sources.row(j) *= -1.0;
      for (Eigen::MatrixXd& w : m.weights) w.col(j) *= -1.0;
    }
  }
  std::vector<int> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return energy[static_cast<std::size_t>(a)] > energy[static_cast<std::size_t>(b)];
  });
  const Eigen::MatrixXd sources = m.sources;
  const Eigen::MatrixXd delays = m.delays;
  for (int j = 0; j < n; ++j) {
    const int from = order[static_cast<std::size_t>(j)];
    m.sources.row(j) = sources.row(from);
    m.delays.col(j) = delays.col(from);
  }
  for (Eigen::MatrixXd& w : m.weights) {
    const Eigen::MatrixXd old = w;
    for (int j = 0; j < n; ++j) w.col(j) = old.col(order[static_cast<std::size_t>(j)]);
  }
}

}  // namespace crowdsynth::learn
