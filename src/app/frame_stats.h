#pragma once
// Where a render's frames spent their time: the GPU passes' timestamps of every finished frame and
// the CPU time of every frame's simulation and command recording, summarised as medians (what
// `render` prints after its frames, so a user sees which pass bounds a scene).
#include <cstddef>
#include <string>
#include <vector>

#include "render/offscreen_renderer.h"

namespace crowdsynth {

class FrameStats {
 public:
  // Room for `frames` frames (no allocation while they are added).
  explicit FrameStats(size_t frames);
  void add_gpu(const GpuFrameTimes& t);
  void add_cpu(double simulate_and_record_ms);
  // One line: "median of N frames: CPU simulation + recording X ms; GPU animation A (oscillators
  // a, mix b, FK c), cull C, shadow map S, draw D ms" (scenes step their GPU animation in their own
  // submissions: then its time is inside the CPU figure); empty when no frame was added.
  std::string summary() const;

 private:
  std::vector<GpuFrameTimes> gpu_;
  std::vector<double> cpu_;
};

}  // namespace crowdsynth
