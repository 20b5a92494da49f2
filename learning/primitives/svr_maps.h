#pragma once
// The source maps of docs/algorithms.md section 3, "Mapping": for every learned DOF i and source j an
// epsilon-SVR with RBF kernel (libsvm) f_ij(u, v) ~ s_j(phi T - tau_ij), where (u, v) =
// (y / A, y' / (A w0)) is the normalized state of source j's oscillator and phi its cycle fraction
// (limit_cycle.h). Offline only: the runtime samples the baked LUT (lut_bake.h,
// src/anim/lut_sampling.h).
#include <cstdint>
#include <memory>
#include <vector>

#include <svm.h>

#include "anim/synergy_model.h"
#include "primitives/limit_cycle.h"

namespace crowdsynth::learn {

struct SvrHyper {
  double C = 10.0;        // libsvm cost
  double gamma = 4.0;     // RBF exp(-gamma |x - x'|^2), x in normalized (u, v)
  double epsilon = 0.01;  // insensitive-tube half width, in units of the target scale (below)
};

struct SvrSettings {
  // Training set per map (the inputs are shared by all maps): cycle_points states equally spaced
  // on the limit cycle, plus band_points at random phases with (u, v) scaled by a random factor in
  // [band_min, band_max] keeping the cycle point's target, so transients map like the cycle point
  // on the same ray and the map does not depend on the amplitude. 96 + 224 = 320 points train a
  // map in ~ms (measured by tools/lut_study).
  int cycle_points = 96;
  int band_points = 224;
  double band_min = 0.7, band_max = 1.3;
  // Held-out points (same distribution, other seed) for the hyper-parameter search and the
  // reported validation error.
  int validation_points = 400;
  // Grid searched per source j on the map (0, j); the best validation RMS is used for every map
  // of that source (the maps of one source differ only by the phase shift tau_ij).
  std::vector<double> C_grid{1.0, 10.0, 100.0};
  std::vector<double> gamma_grid{1.0, 4.0, 16.0};
  std::vector<double> epsilon_grid{0.002, 0.01};
  uint64_t seed = 1;
  int threads = 2;  // training threads (the maps are independent)
};

struct SvrModelDeleter {
  void operator()(svm_model* m) const { svm_free_and_destroy_model(&m); }
};

// One trained map: f(u, v) = offset + scale * svr(u, v), in the source's units.
struct SvrMap {
  std::unique_ptr<svm_model, SvrModelDeleter> model;
  double offset = 0.0, scale = 1.0;  // per source: its mean and max |s_j - mean|
  double validation_rms = 0.0, validation_max = 0.0;  // held-out error, source units
  int support_vectors = 0;
};

// All maps of a model, index dof * sources + source (learned DOFs). Move-only. The support vectors
// of the libsvm models point into `inputs`, which the set owns.
struct SvrMapSet {
  int dofs = 0, sources = 0;
  LimitCycle cycle;
  std::vector<SvrHyper> chosen;      // per source
  std::vector<double> chosen_rms;    // per source: the validation RMS (source units) of the choice
  std::vector<SvrMap> maps;
  double search_seconds = 0.0, train_seconds = 0.0;  // wall clock
  std::unique_ptr<std::vector<svm_node>> inputs;     // training inputs, 3 nodes per point
};

// Trains every f_ij of `model` on the limit cycle of model.oscillator. Throws std::invalid_argument
// for a model without sources or learned DOFs or for empty grids / non-positive point counts.
SvrMapSet train_svr_maps(const SynergyModel& model, const SvrSettings& settings = {});

// f_ij(u, v) in source j's units (the same units as model.source_samples). No allocation.
double evaluate_svr_map(const SvrMapSet& set, int dof, int source, double u, double v);

// Target of f_ij at cycle fraction phi: s_j(phi T - tau_ij).
double svr_map_target(const SynergyModel& model, int dof, int source, double phi);

}  // namespace crowdsynth::learn
