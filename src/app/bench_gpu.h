#pragma once
// `crowdsynth bench` for the GPU crowd pipeline (the default): per-pass GPU timestamps
// (oscillators, mix, FK, cull + LOD, compute skinning, shadow map, draw, readback) with compute
// and with vertex-shader skinning, CPU time per frame, wall time per frame, and the CPU
// reference animation on the same crowd; optionally each pass against the device's ceilings.
#include <string>
#include <vector>

#include "app/ceiling_table.h"

namespace crowdsynth {
namespace vk {
class Context;
}

struct GpuBenchOptions {
  std::vector<int> counts{1000, 10000, 100000};
  int frames = 12;
  int warmup = 3;
  int cpu_steps = 5;       // CPU reference steps per size (fewer for 100,000: at most 2)
  int width = 1280;
  int height = 720;
  int samples = 1;
  float camera_distance = 40.0f;  // street-level view into the crowd, the same for every size
  std::vector<std::string> skinning{"compute", "vertex"};  // rows per size, in this order
};

// Prints the per-size table; with `ceilings` (measure_ceilings on the same device and resolution)
// also each pass as a multiple of the ceiling that bounds it (format_pass_ceiling_table).
void run_gpu_bench(const vk::Context& ctx, const GpuBenchOptions& options, const DeviceCeilings* ceilings = nullptr);

}  // namespace crowdsynth
