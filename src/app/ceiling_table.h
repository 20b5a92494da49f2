#pragma once
// The tables of `crowdsynth bench` that compare the device with itself: the ceilings it measured
// (src/app/bench_ceilings.h) and each crowd pass as a multiple of the ceiling that bounds it. Plain
// C++ (no Vulkan), so the arithmetic and the layout are unit-tested with known numbers.
#include <cstdint>
#include <span>
#include <string>

namespace crowdsynth {

// One measured ceiling: `work` units per repetition (triangles, pixels, bytes, clears, characters),
// `repetitions` per timed run, `unit_ms` the median over the timed runs of the GPU time of one
// repetition, `spread` (max - min) / median of the runs.
struct CeilingMeasurement {
  double work = 0.0;
  uint32_t repetitions = 0;
  uint32_t runs = 0;
  double unit_ms = 0.0;
  double spread = 0.0;
  // Units per second (0 when nothing was measured).
  double rate() const { return unit_ms > 0.0 ? work / (unit_ms * 1e-3) : 0.0; }
};

// The device's ceilings and what each repetition did.
struct DeviceCeilings {
  std::string device;
  uint32_t width = 0, height = 0, samples = 1;  // the bench resolution (fill, empty-fragment draw)
  uint32_t depth_size = 0;  // the depth-only target and the cleared one (square)
  uint32_t patch_triangles = 0, draw_instances = 0;  // triangle ceilings: one draw per repetition
  uint32_t characters = 0;  // compute ceilings: one dispatch per repetition
  uint32_t joints = 0;      // store-only: skin matrices per character
  uint32_t sources = 0, substeps = 0, lut_groups = 0, lut_resolution = 0;  // RK4 + LUT
  CeilingMeasurement depth_only;                                           // work: triangles
  CeilingMeasurement empty_fragment;                                       // work: triangles
  CeilingMeasurement fill;         // work: pixels (width x height per full-screen triangle)
  CeilingMeasurement depth_clear;  // work: 1 (one clear of the depth_size^2 D32 target)
  // work: 1 (one frame's colour + depth target at width x height x samples, cleared and, when
  // multisampled, resolved)
  CeilingMeasurement frame_target;
  CeilingMeasurement store;        // work: bytes
  CeilingMeasurement rk4_lut;      // work: characters
};

// What one row of the GPU bench measured and drew (ms per frame; work per frame).
struct PassWork {
  int characters = 0;
  std::string skinning;
  double osc_mix_ms = 0.0, fk_ms = 0.0, shadow_ms = 0.0, draw_ms = 0.0;
  double fk_bytes = 0.0;          // what FK writes: skin matrices, foot feedback, bounds
  double shadow_triangles = 0.0;  // drawn into the sun's shadow map
  double view_triangles = 0.0;    // drawn into the view
  double pixels = 0.0;            // of the view (width x height)
};

// The time (ms) each pass would take at its ceiling: oscillators + mix at the RK4 + LUT rate, FK
// at the store-only rate of its output bytes, the shadow map as its clear plus its triangles at
// the depth-only rate, the draw as its frame target (clear and resolve) plus its triangles at the
// empty-fragment rate plus its pixels at the fill rate. A ceiling that was not measured (rate 0)
// contributes 0.
struct PassCeilings {
  double osc_mix_ms = 0.0, fk_ms = 0.0, shadow_ms = 0.0, draw_ms = 0.0;
};
PassCeilings pass_ceilings(const DeviceCeilings& ceilings, const PassWork& work);

// Markdown table of the ceilings with a footnote on how they were measured.
std::string format_ceiling_table(const DeviceCeilings& ceilings);
// Markdown table "pass / ceiling": per row the pass's time, its ceiling's time and the ratio, with
// a footnote on what each ceiling includes.
std::string format_pass_ceiling_table(const DeviceCeilings& ceilings,
                                      std::span<const PassWork> rows);

}  // namespace crowdsynth
