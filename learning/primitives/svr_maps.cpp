#include "primitives/svr_maps.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>

#include "anim/synergy_mixing.h"
#include "demixing/seeded_random.h"

namespace crowdsynth::learn {
namespace {

void quiet_print(const char*) {}

struct Sample {
  double u = 0.0, v = 0.0, phi = 0.0;
};

// cycle_points on the cycle, then band_points at random phase and radial scale.
std::vector<Sample> draw_samples(const LimitCycle& cycle, int cycle_points, int band_points,
                                 double band_min, double band_max, uint64_t seed) {
  std::vector<Sample> out;
  out.reserve(size_t(cycle_points + band_points));
  SeededRandom rng(seed, 17);
  const double offset = rng.uniform();  // cycle points at (k + offset) / cycle_points
  for (int k = 0; k < cycle_points; ++k) {
    Sample s;
    s.phi = (k + offset) / cycle_points;
    limit_cycle_state(cycle, s.phi, s.u, s.v);
    out.push_back(s);
  }
  for (int k = 0; k < band_points; ++k) {
    Sample s;
    s.phi = rng.uniform();
    const double r = band_min + (band_max - band_min) * rng.uniform();
    limit_cycle_state(cycle, s.phi, s.u, s.v);
    s.u *= r;
    s.v *= r;
    out.push_back(s);
  }
  return out;
}

std::vector<svm_node> to_nodes(const std::vector<Sample>& samples) {
  std::vector<svm_node> nodes;
  nodes.reserve(samples.size() * 3);
  for (const Sample& s : samples) {
    nodes.push_back({1, s.u});
    nodes.push_back({2, s.v});
    nodes.push_back({-1, 0.0});
  }
  return nodes;
}

svm_parameter make_parameter(const SvrHyper& h) {
  svm_parameter p{};
  p.svm_type = EPSILON_SVR;
  p.kernel_type = RBF;
  p.gamma = h.gamma;
  p.C = h.C;
  p.p = h.epsilon;
  p.eps = 1e-3;  // solver stopping tolerance (the libsvm default; 1e-4 trained the default
                 // model 4-5x slower for the same held-out error, tools/lut_study)
  p.cache_size = 16;  // MB: the 320 x 320 kernel matrix fits (0.8 MB)
  p.shrinking = 1;
  p.probability = 0;
  p.nr_weight = 0;
  return p;
}

struct Trained {
  std::unique_ptr<svm_model, SvrModelDeleter> model;
  double rms = 0.0, max = 0.0;
};

// Trains on `nodes` (targets normalized by offset/scale) and measures held-out error in source
// units on `validation`. The problem's x pointers are only needed during svm_train; the model's
// SVs point into `nodes` itself.
Trained train_one(const std::vector<svm_node>& nodes, std::vector<double>& targets,
                  const std::vector<svm_node>& validation, const std::vector<double>& validation_targets,
                  double offset, double scale, const SvrHyper& hyper) {
  const int l = static_cast<int>(targets.size());
  std::vector<svm_node*> x(static_cast<size_t>(l));
  for (int k = 0; k < l; ++k) x[size_t(k)] = const_cast<svm_node*>(&nodes[size_t(k) * 3]);
  svm_problem problem{};
  problem.l = l;
  problem.y = targets.data();
  problem.x = x.data();
  const svm_parameter param = make_parameter(hyper);
  if (const char* err = svm_check_parameter(&problem, &param)) {
    throw std::invalid_argument(std::string("train_svr_maps: libsvm: ") + err);
  }
  Trained t;
  t.model.reset(svm_train(&problem, &param));
  double sum = 0.0;
  const size_t m = validation_targets.size();
  for (size_t k = 0; k < m; ++k) {
    double value = 0.0;
    svm_predict_values(t.model.get(), &validation[k * 3], &value);
    const double e = offset + scale * value - validation_targets[k];
    sum += e * e;
    t.max = std::max(t.max, std::abs(e));
  }
  t.rms = m ? std::sqrt(sum / m) : 0.0;
  return t;
}

template <typename F>
void parallel_for(int count, int threads, F&& f) {
  threads = std::max(1, std::min(threads, count));
  std::atomic<int> next{0};
  std::vector<std::thread> pool;
  std::exception_ptr error;
  std::atomic<bool> failed{false};
  auto worker = [&] {
    for (int k = next++; k < count; k = next++) {
      if (failed) return;
      try {
        f(k);
      } catch (...) {
        if (!failed.exchange(true)) error = std::current_exception();
      }
    }
  };
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

double svr_map_target(const SynergyModel& model, int dof, int source, double phi) {
  const double tau = model.delays[size_t(dof) * model.sources + size_t(source)];
  return sample_source(model, source, phi * model.samples - tau);
}

double evaluate_svr_map(const SvrMapSet& set, int dof, int source, double u, double v) {
  const SvrMap& m = set.maps[size_t(dof) * set.sources + size_t(source)];
  const svm_node x[3] = {{1, u}, {2, v}, {-1, 0.0}};
  double value = 0.0;
  svm_predict_values(m.model.get(), x, &value);
  return m.offset + m.scale * value;
}

SvrMapSet train_svr_maps(const SynergyModel& model, const SvrSettings& settings) {
  const int n = static_cast<int>(model.sources);
  const int dofs = static_cast<int>(model.learned_count());
  if (n < 1 || dofs < 1 || model.samples < 4) {
    throw std::invalid_argument("train_svr_maps: model has no sources, samples or learned DOFs");
  }
  if (settings.cycle_points + settings.band_points < 8 || settings.validation_points < 1 ||
      settings.C_grid.empty() || settings.gamma_grid.empty() || settings.epsilon_grid.empty()) {
    throw std::invalid_argument("train_svr_maps: empty grid or too few points");
  }
  svm_set_print_string_function(&quiet_print);

  SvrMapSet set;
  set.dofs = dofs;
  set.sources = n;
  set.cycle = simulate_limit_cycle(model.oscillator);
  const std::vector<Sample> train = draw_samples(set.cycle, settings.cycle_points, settings.band_points,
                                                 settings.band_min, settings.band_max, settings.seed);
  // Validation: a quarter on the cycle, the rest in the band, other seed.
  const int vc = settings.validation_points / 4;
  const std::vector<Sample> valid =
      draw_samples(set.cycle, vc, settings.validation_points - vc, settings.band_min, settings.band_max,
                   settings.seed + 0x9e3779b97f4a7c15ull);
  set.inputs = std::make_unique<std::vector<svm_node>>(to_nodes(train));
  const std::vector<svm_node> valid_nodes = to_nodes(valid);

  // Per-source target normalization.
  std::vector<double> offset(static_cast<size_t>(n)), scale(static_cast<size_t>(n));
  for (int j = 0; j < n; ++j) {
    const float* s = &model.source_samples[size_t(j) * model.samples];
    double mean = 0.0;
    for (uint32_t t = 0; t < model.samples; ++t) mean += s[t];
    mean /= model.samples;
    double dev = 0.0;
    for (uint32_t t = 0; t < model.samples; ++t) dev = std::max(dev, std::abs(s[t] - mean));
    offset[size_t(j)] = mean;
    scale[size_t(j)] = dev > 0.0 ? dev : 1.0;
  }
  auto targets_for = [&](int i, int j, const std::vector<Sample>& pts, bool normalized) {
    std::vector<double> y(pts.size());
    for (size_t k = 0; k < pts.size(); ++k) {
      const double t = svr_map_target(model, i, j, pts[k].phi);
      y[k] = normalized ? (t - offset[size_t(j)]) / scale[size_t(j)] : t;
    }
    return y;
  };

  // Hyper-parameter search per source on map (0, j).
  auto t0 = std::chrono::steady_clock::now();
  std::vector<SvrHyper> grid;
  for (double c : settings.C_grid)
    for (double g : settings.gamma_grid)
      for (double e : settings.epsilon_grid) grid.push_back({c, g, e});
  std::vector<double> grid_rms(grid.size() * size_t(n));
  parallel_for(static_cast<int>(grid_rms.size()), settings.threads, [&](int k) {
    const int j = k / static_cast<int>(grid.size());
    const SvrHyper& h = grid[size_t(k) % grid.size()];
    std::vector<double> y = targets_for(0, j, train, true);
    const std::vector<double> yv = targets_for(0, j, valid, false);
    grid_rms[size_t(k)] =
        train_one(*set.inputs, y, valid_nodes, yv, offset[size_t(j)], scale[size_t(j)], h).rms;
  });
  set.chosen.resize(size_t(n));
  set.chosen_rms.resize(size_t(n));
  for (int j = 0; j < n; ++j) {
    size_t best = 0;
    for (size_t g = 1; g < grid.size(); ++g) {
      if (grid_rms[size_t(j) * grid.size() + g] < grid_rms[size_t(j) * grid.size() + best]) best = g;
    }
    set.chosen[size_t(j)] = grid[best];
    set.chosen_rms[size_t(j)] = grid_rms[size_t(j) * grid.size() + best];
  }
  set.search_seconds = seconds_since(t0);

  // Every map with its source's choice.
  t0 = std::chrono::steady_clock::now();
  set.maps.resize(size_t(dofs) * n);
  parallel_for(dofs * n, settings.threads, [&](int k) {
    const int i = k / n, j = k % n;
    std::vector<double> y = targets_for(i, j, train, true);
    const std::vector<double> yv = targets_for(i, j, valid, false);
    Trained t = train_one(*set.inputs, y, valid_nodes, yv, offset[size_t(j)], scale[size_t(j)],
                          set.chosen[size_t(j)]);
    SvrMap& m = set.maps[size_t(k)];
    m.support_vectors = t.model->l;
    m.model = std::move(t.model);
    m.offset = offset[size_t(j)];
    m.scale = scale[size_t(j)];
    m.validation_rms = t.rms;
    m.validation_max = t.max;
  });
  set.train_seconds = seconds_since(t0);
  return set;
}

}  // namespace crowdsynth::learn
