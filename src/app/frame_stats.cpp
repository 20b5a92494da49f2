#include "app/frame_stats.h"

#include <algorithm>
#include <cstdio>

namespace crowdsynth {
namespace {

// The median of `v` (the upper one of an even count); 0 when empty.
double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + std::ptrdiff_t(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

template <class F>
double median_of(const std::vector<GpuFrameTimes>& frames, F field) {
  std::vector<double> v;
  v.reserve(frames.size());
  for (const GpuFrameTimes& t : frames) v.push_back(field(t));
  return median(std::move(v));
}

}  // namespace

FrameStats::FrameStats(size_t frames) {
  gpu_.reserve(frames);
  cpu_.reserve(frames);
}

void FrameStats::add_gpu(const GpuFrameTimes& t) {
  if (gpu_.size() < gpu_.capacity()) gpu_.push_back(t);
}

void FrameStats::add_cpu(double ms) {
  if (cpu_.size() < cpu_.capacity()) cpu_.push_back(ms);
}

std::string FrameStats::summary() const {
  if (gpu_.empty() && cpu_.empty()) return {};
  const double osc = median_of(gpu_, [](const GpuFrameTimes& t) { return t.oscillators_ms; });
  const double mix = median_of(gpu_, [](const GpuFrameTimes& t) { return t.mix_ms; });
  const double fk = median_of(gpu_, [](const GpuFrameTimes& t) { return t.fk_ms; });
  const double anim =
      median_of(gpu_, [](const GpuFrameTimes& t) { return t.oscillators_ms + t.mix_ms + t.fk_ms; });
  const double cull = median_of(gpu_, [](const GpuFrameTimes& t) { return t.cull_ms + t.skin_ms; });
  const double shadow = median_of(gpu_, [](const GpuFrameTimes& t) { return t.shadow_ms; });
  const double draw = median_of(gpu_, [](const GpuFrameTimes& t) { return t.draw_ms; });
  char line[320];
  if (anim < 0.05) {  // scenes: the animation runs in its own submissions, one per simulation step
    std::snprintf(line, sizeof line,
                  "median of %zu frames: CPU simulation + GPU animation + recording %.1f ms; GPU "
                  "cull %.1f, shadow "
                  "map %.1f, draw %.1f ms",
                  gpu_.size(), median(cpu_), cull, shadow, draw);
    return line;
  }
  std::snprintf(line, sizeof line,
                "median of %zu frames: CPU simulation + recording %.1f ms; GPU animation %.1f "
                "(oscillators %.1f, "
                "mix %.1f, FK %.1f), cull %.1f, shadow map %.1f, draw %.1f ms",
                gpu_.size(), median(cpu_), anim, osc, mix, fk, cull, shadow, draw);
  return line;
}

}  // namespace crowdsynth
