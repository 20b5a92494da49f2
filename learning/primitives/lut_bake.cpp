#include "primitives/lut_bake.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "anim/lut_sampling.h"
#include "demixing/seeded_random.h"

namespace crowdsynth::learn {

SynergyLut bake_synergy_lut(const SvrMapSet& maps, uint32_t resolution, float extent) {
  if (resolution == 0) throw std::invalid_argument("bake_synergy_lut: resolution 0");
  if (!(extent > 0.0f)) throw std::invalid_argument("bake_synergy_lut: extent <= 0");
  SynergyLut lut;
  lut.resolution = resolution;
  lut.extent = extent;
  lut.amplitude = static_cast<float>(maps.cycle.amplitude);
  lut.period_factor = static_cast<float>(maps.cycle.period * maps.cycle.w0 / (2.0 * 3.14159265358979323846));
  const size_t layer_size = size_t(resolution) * resolution;
  lut.data.resize(layer_size * maps.maps.size());
  for (int i = 0; i < maps.dofs; ++i) {
    for (int j = 0; j < maps.sources; ++j) {
      float* layer = lut.data.data() + (size_t(i) * maps.sources + j) * layer_size;
      for (uint32_t r = 0; r < resolution; ++r) {
        const double v = lut_texel_centre(r, extent, resolution);
        for (uint32_t c = 0; c < resolution; ++c) {
          const double u = lut_texel_centre(c, extent, resolution);
          layer[r * resolution + c] = static_cast<float>(evaluate_svr_map(maps, i, j, u, v));
        }
      }
    }
  }
  return lut;
}

double contribution_scale(const SynergyModel& model, int dof, int source, bool& height) {
  int learned = -1;
  height = false;
  for (const DofChannel& ch : model.dofs) {
    if (ch.learned && ++learned == dof) {
      height = ch.kind == DofKind::RootHeight;
      break;
    }
  }
  double w = 0.0;
  for (const SynergyStyle& s : model.styles) {
    w = std::max(w, double(std::abs(s.weights[size_t(dof) * model.sources + source])));
  }
  return w * (height ? 1000.0 : 180.0 / std::numbers::pi);
}

LutError measure_lut_error(const SynergyModel& model, const SvrMapSet& maps, const SynergyLut& lut,
                           int points, double band_min, double band_max, uint64_t seed) {
  const size_t layer_size = size_t(lut.resolution) * lut.resolution;
  if (lut.resolution == 0 || lut.data.size() != layer_size * maps.maps.size()) {
    throw std::invalid_argument("measure_lut_error: LUT layers do not match the maps");
  }
  // Points: band (random phase and radius) then cycle (random phase).
  std::vector<double> bu, bv, cu, cv;
  SeededRandom rng(seed, 3);
  for (int k = 0; k < points; ++k) {
    double u, v;
    limit_cycle_state(maps.cycle, rng.uniform(), u, v);
    const double r = band_min + (band_max - band_min) * rng.uniform();
    bu.push_back(u * r);
    bv.push_back(v * r);
    limit_cycle_state(maps.cycle, rng.uniform(), u, v);
    cu.push_back(u);
    cv.push_back(v);
  }
  LutError out;
  double band_sum = 0.0, cycle_sum = 0.0, height_sum = 0.0;
  size_t band_n = 0, cycle_n = 0, height_n = 0;
  for (int i = 0; i < maps.dofs; ++i) {
    for (int j = 0; j < maps.sources; ++j) {
      bool height = false;
      const double w = contribution_scale(model, i, j, height);
      const uint32_t layer = uint32_t(i * maps.sources + j);
      for (int set = 0; set < 2; ++set) {
        const std::vector<double>& us = set == 0 ? bu : cu;
        const std::vector<double>& vs = set == 0 ? bv : cv;
        for (size_t k = 0; k < us.size(); ++k) {
          const double direct = evaluate_svr_map(maps, i, j, us[k], vs[k]);
          const double baked = sample_lut(lut, layer, float(us[k]), float(vs[k]));
          const double e = std::abs(baked - direct) * w;
          if (height) {
            out.height_max_mm = std::max(out.height_max_mm, e);
            height_sum += e * e;
            ++height_n;
          } else if (set == 0) {
            out.band_max_deg = std::max(out.band_max_deg, e);
            band_sum += e * e;
            ++band_n;
          } else {
            out.cycle_max_deg = std::max(out.cycle_max_deg, e);
            cycle_sum += e * e;
            ++cycle_n;
          }
        }
      }
    }
  }
  out.band_rms_deg = band_n ? std::sqrt(band_sum / band_n) : 0.0;
  out.cycle_rms_deg = cycle_n ? std::sqrt(cycle_sum / cycle_n) : 0.0;
  out.height_rms_mm = height_n ? std::sqrt(height_sum / height_n) : 0.0;
  return out;
}

}  // namespace crowdsynth::learn
