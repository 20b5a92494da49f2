// Pelvis speed ripple of motion-capture clips, as FootGroundStats measures a synthesized walk
// (anim/foot_ground_stats.h): the root joint's horizontal speed from frame to frame, per 1 s
// window (max - min) / mean, the mean over windows whose mean speed is >= 0.2 m/s; and the same
// over steady windows only (both neighbouring windows' mean speeds within 10 % of the window's),
// since the 100STYLE takes start, stop and change pace. Clips are read every k-th frame so that
// their rate is at most --fps (default 30, the exports' rate: per-frame differences of a 120 fps
// capture carry its marker noise). Prints a markdown table; docs/feet.md has the numbers.
// Usage: pelvis_ripple [--fps N] FILE.bvh...
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "io/bvh.h"

using namespace crowdsynth;

namespace {

constexpr double kMovingSpeed = 0.2;   // m/s, FootGroundStats' kMovingSpeed
constexpr double kSteadyShare = 0.10;  // neighbouring windows' mean speed within 10 %

int channel_of(const BvhJoint& root, BvhChannel c) {
  for (size_t i = 0; i < root.channels.size(); ++i)
    if (root.channels[i] == c) return root.first_channel + static_cast<int>(i);
  return -1;
}

}  // namespace

int main(int argc, char** argv) {
  double fps = 30.0;
  std::vector<std::string> files;
  for (int a = 1; a < argc; ++a) {
    if (!std::strcmp(argv[a], "--fps") && a + 1 < argc)
      fps = std::atof(argv[++a]);
    else
      files.push_back(argv[a]);
  }
  if (files.empty() || !(fps > 0.0)) {
    std::fprintf(stderr, "usage: pelvis_ripple [--fps N] FILE.bvh...\n");
    return 2;
  }
  std::printf(
      "| clip | fps | windows | ripple | steady windows | steady ripple | steady speed (m/s) |\n"
      "|---|---:|---:|---:|---:|---:|---:|\n");
  try {
    for (const std::string& file : files) {
      const BvhClip clip = load_bvh(file);
      const BvhJoint& root = clip.joints.at(0);
      const int cx = channel_of(root, BvhChannel::Xposition),
                cz = channel_of(root, BvhChannel::Zposition);
      if (cx < 0 || cz < 0) {
        std::fprintf(stderr, "pelvis_ripple: %s: the root has no X/Z position channels\n",
                     file.c_str());
        return 1;
      }
      const int step = std::max(1, static_cast<int>(std::lround(1.0 / (fps * clip.frame_time))));
      const double dt = step * clip.frame_time;
      std::vector<double> speed;
      for (int f = step; f < clip.frame_count; f += step) {
        const double dx = clip.value(f, cx) - clip.value(f - step, cx),
                     dz = clip.value(f, cz) - clip.value(f - step, cz);
        speed.push_back(std::hypot(dx, dz) * clip.metres_per_unit / dt);
      }
      const size_t w = static_cast<size_t>(std::max(1L, std::lround(1.0 / dt)));
      std::vector<double> mean, ripple;
      for (size_t i = 0; i + w <= speed.size(); i += w) {
        const auto [lo, hi] =
            std::minmax_element(speed.begin() + long(i), speed.begin() + long(i + w));
        double sum = 0.0;
        for (size_t k = i; k < i + w; ++k) sum += speed[k];
        mean.push_back(sum / double(w));
        ripple.push_back(mean.back() > 0.0 ? (*hi - *lo) / mean.back() : 0.0);
      }
      double all = 0.0, steady = 0.0, steady_speed = 0.0;
      int n_all = 0, n_steady = 0;
      for (size_t i = 0; i < mean.size(); ++i) {
        if (mean[i] < kMovingSpeed) continue;
        all += ripple[i];
        ++n_all;
        bool ok = true;
        for (size_t j : {i - 1, i + 1})
          if (j < mean.size() && std::abs(mean[j] - mean[i]) >= kSteadyShare * mean[i]) ok = false;
        if (!ok) continue;
        steady += ripple[i];
        steady_speed += mean[i];
        ++n_steady;
      }
      const std::string name = file.substr(file.find_last_of('/') + 1);
      std::printf("| %s | %.0f | %d | %.3f | %d | %.3f | %.2f |\n", name.c_str(), 1.0 / dt, n_all,
                  n_all ? all / n_all : 0.0, n_steady, n_steady ? steady / n_steady : 0.0,
                  n_steady ? steady_speed / n_steady : 0.0);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pelvis_ripple: %s\n", e.what());
    return 1;
  }
  return 0;
}
