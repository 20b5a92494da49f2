#pragma once
// `crowdsynth bench --ceilings`: the device's own limits for the work of the crowd passes,
// measured with GPU timestamps on the device it runs on (src/app/ceiling_draws.h,
// src/app/ceiling_compute.h): triangles per second of a depth-only and of an empty-fragment draw,
// the fill rate, a D32 clear and a frame's target (clear and MSAA resolve), the store-only compute
// rate and the RK4 + LUT rate per character.
// The GPU bench (src/app/bench_gpu.h) prints each pass as a multiple of these.
#include <cstdint>

#include "app/ceiling_table.h"

namespace crowdsynth {

namespace vk {
class Context;
}
struct SynergyModel;

struct CeilingOptions {
  // The bench resolution (fill rate and the empty-fragment draw).
  uint32_t width = 1280, height = 720, samples = 1;
  // GPU time each run is sized to: tens of ms, where this VM's run-to-run variation (~20 %) is
  // larger than the timestamps' resolution and the first/last tile's imbalance.
  double target_ms = 30.0;
  uint32_t runs = 5;  // timed runs after one warm-up run; the median is reported
  // The per-character work of the model's passes (ceiling_work_of).
  uint32_t joints = 24, sources = 3, lut_groups = 15, lut_resolution = 32, substeps = 2;
};

// `options` with the model's work per character: joints (skin matrices), sources, DOF groups
// (one RGBA map per source and joint with DOFs, as GpuCrowdAnimation packs them) and the maps'
// resolution. Substeps stay as given (a 60 Hz frame: 2 substeps of OscillatorParams::dt).
CeilingOptions ceiling_work_of(const SynergyModel& model, CeilingOptions options);

// Measures every ceiling (a few seconds on lavapipe at the defaults). Throws std::invalid_argument
// for options the device cannot run (MSAA samples, zero sizes, runs or target), VulkanError on
// failure.
DeviceCeilings measure_ceilings(const vk::Context& ctx, const CeilingOptions& options);

}  // namespace crowdsynth
