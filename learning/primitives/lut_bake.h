#pragma once
// Baking the source maps f_ij (svr_maps.h) into the model's SynergyLut (docs/algorithms.md section 3)
// and measuring what the bake costs in accuracy: bilinear LUT lookup (src/anim/lut_sampling.h,
// the GPU sampler's twin) against direct svm_predict.
#include <cstdint>

#include "anim/synergy_model.h"
#include "primitives/svr_maps.h"

namespace crowdsynth::learn {

// Half width of the baked square in normalized state units: the training band reaches 1.3
// (svr_maps.h), 1.5 leaves 0.2 for transients beyond it before the edge clamps.
inline constexpr float kLutExtent = 1.5f;

// Default resolution. Rule: the smallest of 16, 32, 64, 128 whose LUT-vs-SVR RMS error in the
// band (all maps of assets/default_model.csm, scaled by |w_ij|) is below 0.1 degree. Measured by
// tools/lut_study: band RMS 0.27 / 0.067 / 0.017 / 0.004 deg at 16 / 32 / 64 / 128 (max 5.6 / 1.6 /
// 0.47 / 0.11 deg; the held-out SVR error itself is ~0.13 deg RMS), so 32 (0.7 MB for 174 maps).
inline constexpr uint32_t kDefaultLutResolution = 32;

// Evaluates every f_ij at the texel centres (lut_texel_centre) of a resolution x resolution grid
// over [-extent, extent]^2, layer dof * sources + source. Throws std::invalid_argument for
// resolution 0 or extent <= 0.
SynergyLut bake_synergy_lut(const SvrMapSet& maps, uint32_t resolution, float extent = kLutExtent);

// What map (dof, source) contributes to the joint angle per unit of source: max over styles of
// |w_ij|, times 180 / pi for rotation DOFs (result in degrees) or 1000 for the root height
// (millimetres). `height` tells which.
double contribution_scale(const SynergyModel& model, int dof, int source, bool& height);

struct LutError {
  // Rotation DOFs, degrees of joint angle (error x contribution_scale): at random points in the
  // band (random phase, radial scale in [band_min, band_max]) and on the limit cycle.
  double band_max_deg = 0.0, band_rms_deg = 0.0;
  double cycle_max_deg = 0.0, cycle_rms_deg = 0.0;
  // Root height DOFs (both point sets), millimetres. 0 when the model learns no height.
  double height_max_mm = 0.0, height_rms_mm = 0.0;
};

// LUT (sample_lut) against evaluate_svr_map at `points` band points and `points` cycle points
// (seeded, the same for every LUT). Throws std::invalid_argument when the LUT's layer count does
// not match the maps.
LutError measure_lut_error(const SynergyModel& model, const SvrMapSet& maps, const SynergyLut& lut,
                           int points = 2000, double band_min = 0.7, double band_max = 1.3,
                           uint64_t seed = 7);

}  // namespace crowdsynth::learn
