// Measurements of the source maps f_ij (learning/primitives/svr_maps.h) and their baked LUT
// (learning/primitives/lut_bake.h, src/anim/lut_sampling.h) on a model file; prints markdown tables to
// stdout. Not a test: the numbers feed kDefaultLutResolution and the SVR settings' comments.
//   (a) training time, chosen hyper-parameters per source, held-out SVR error
//   (b) LUT-vs-SVR error (max / RMS, degrees of joint angle) per resolution, and the chosen one
//   (c) cost per character-frame of evaluating every map with libsvm vs the LUT (single thread)
// Usage: lut_study [model.csm] [--threads N]   (default assets/default_model.csm, 2 threads)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "anim/lut_sampling.h"
#include "io/model_file.h"
#include "primitives/lut_bake.h"
#include "demixing/seeded_random.h"
#include "primitives/svr_maps.h"

using namespace crowdsynth;
using namespace crowdsynth::learn;

namespace {

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

int main(int argc, char** argv) {
  std::string path = "assets/default_model.csm";
  SvrSettings settings;
  for (int a = 1; a < argc; ++a) {
    if (!std::strcmp(argv[a], "--threads") && a + 1 < argc) {
      settings.threads = std::atoi(argv[++a]);
    } else {
      path = argv[a];
    }
  }
  const SynergyModel model = load_model(path);
  const int dofs = static_cast<int>(model.learned_count()), n = static_cast<int>(model.sources);
  std::printf("# LUT study: %s\n\n%d learned DOFs x %d sources = %d maps, T = %u samples, "
              "w0 = %.4f rad/s, lambda = %.3g, k = %.3g\n\n",
              path.c_str(), dofs, n, dofs * n, model.samples, model.oscillator.w0,
              model.oscillator.lambda, model.oscillator.k);

  const SvrMapSet maps = train_svr_maps(model, settings);
  std::printf("## Limit cycle\n\n| A | period (s) | 2 pi / w0 (s) |\n|---|---|---|\n| %.6f | %.6f | %.6f |\n\n",
              maps.cycle.amplitude, maps.cycle.period, 2.0 * 3.14159265358979 / model.oscillator.w0);

  int sv_min = 1 << 30, sv_max = 0;
  double sv_sum = 0.0;
  for (const SvrMap& m : maps.maps) {
    sv_min = std::min(sv_min, m.support_vectors);
    sv_max = std::max(sv_max, m.support_vectors);
    sv_sum += m.support_vectors;
  }
  const size_t grid = settings.C_grid.size() * settings.gamma_grid.size() * settings.epsilon_grid.size();
  std::printf("## Training (%d threads)\n\n| points per map | grid fits | search (s) | maps | training (s) | "
              "SVs min / mean / max |\n|---|---|---|---|---|---|\n| %d + %d band | %zu | %.2f | %zu | %.2f | %d / %.0f / %d |\n\n",
              settings.threads, settings.cycle_points, settings.band_points, grid * n,
              maps.search_seconds, maps.maps.size(), maps.train_seconds, sv_min,
              sv_sum / maps.maps.size(), sv_max);

  std::printf("## Chosen hyper-parameters (grid C x gamma x epsilon on map (0, j), held-out RMS)\n\n"
              "| source | C | gamma | epsilon (x scale) | held-out RMS (source units) | source scale | "
              "held-out RMS over its maps (deg) | held-out max over its maps (deg) |\n|---|---|---|---|---|---|---|---|\n");
  for (int j = 0; j < n; ++j) {
    double sum = 0.0, mx = 0.0;
    int cnt = 0;
    for (int i = 0; i < dofs; ++i) {
      bool height = false;
      const double w = contribution_scale(model, i, j, height);
      if (height) continue;
      const SvrMap& m = maps.maps[size_t(i) * n + j];
      sum += std::pow(m.validation_rms * w, 2);
      mx = std::max(mx, m.validation_max * w);
      ++cnt;
    }
    const SvrHyper& h = maps.chosen[size_t(j)];
    std::printf("| %d | %g | %g | %g | %.3g | %.3g | %.3f | %.3f |\n", j, h.C, h.gamma, h.epsilon,
                maps.chosen_rms[size_t(j)], maps.maps[size_t(j)].scale, cnt ? std::sqrt(sum / cnt) : 0.0, mx);
  }

  std::printf("\n## LUT vs SVR (2000 band points, radius 0.7-1.3, and 2000 cycle points per map; "
              "error x max_style |w_ij|)\n\n| resolution | bake (s) | MB (float) | band max (deg) | band RMS (deg) | "
              "cycle max (deg) | cycle RMS (deg) | height max / RMS (mm) |\n|---|---|---|---|---|---|---|---|\n");
  uint32_t chosen = 0;
  for (uint32_t res : {16u, 32u, 64u, 128u}) {
    const double t0 = now_s();
    const SynergyLut lut = bake_synergy_lut(maps, res);
    const double bake = now_s() - t0;
    const LutError e = measure_lut_error(model, maps, lut);
    std::printf("| %u | %.2f | %.2f | %.4f | %.4f | %.4f | %.4f | %.3f / %.3f |\n", res, bake,
                lut.data.size() * 4.0 / 1e6, e.band_max_deg, e.band_rms_deg, e.cycle_max_deg,
                e.cycle_rms_deg, e.height_max_mm, e.height_rms_mm);
    if (!chosen && e.band_rms_deg < 0.1) chosen = res;
  }
  std::printf("\nRule: smallest resolution with band RMS < 0.1 deg -> **%u** (kDefaultLutResolution = %u)\n\n",
              chosen, kDefaultLutResolution);

  // (c) per character-frame cost: every (i, j) map at its source's state, single thread.
  const SynergyLut lut = bake_synergy_lut(maps, kDefaultLutResolution);
  const int frames = 2000;
  std::vector<float> su(size_t(frames) * n), sv(size_t(frames) * n);
  SeededRandom rng(11);
  for (size_t k = 0; k < su.size(); ++k) {
    double u, v;
    limit_cycle_state(maps.cycle, rng.uniform(), u, v);
    const double r = 0.8 + 0.4 * rng.uniform();
    su[k] = float(u * r);
    sv[k] = float(v * r);
  }
  double sink = 0.0;
  double t0 = now_s();
  for (int f = 0; f < frames; ++f)
    for (int i = 0; i < dofs; ++i)
      for (int j = 0; j < n; ++j) sink += evaluate_svr_map(maps, i, j, su[size_t(f) * n + j], sv[size_t(f) * n + j]);
  const double svr_us = (now_s() - t0) / frames * 1e6;
  const int lut_reps = 100;
  t0 = now_s();
  for (int rep = 0; rep < lut_reps; ++rep)
    for (int f = 0; f < frames; ++f)
      for (int i = 0; i < dofs; ++i)
        for (int j = 0; j < n; ++j)
          sink += sample_lut(lut, uint32_t(i * n + j), su[size_t(f) * n + j], sv[size_t(f) * n + j]);
  const double lut_us = (now_s() - t0) / (frames * lut_reps) * 1e6;
  std::printf("## Cost per character-frame (%d maps, single thread, %d frames)\n\n| libsvm predict (us) | "
              "LUT %u (us) | speed-up |\n|---|---|---|\n| %.1f | %.3f | %.0fx |\n\n(checksum %.3g)\n",
              dofs * n, frames, kDefaultLutResolution, svr_us, lut_us, svr_us / lut_us, sink);
  return 0;
}
