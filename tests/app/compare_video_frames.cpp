// compare_video_frames PNG_DIR DECODED_DIR N MAX_MEAN: checks that a decoded video holds the
// frames of a PNG sequence of the same render, in order and nothing else: both folders hold
// frame_00000.png .. frame_<N-1>.png (one size), and for every k the decoded frame k is closer to
// PNG frame k than to any other PNG frame (mean absolute difference over the RGB channels, 0..255),
// and that difference is at most MAX_MEAN (H.264 with yuv420p chroma subsampling is lossy, so
// equality is not expected). A dropped, repeated or shifted frame makes some decoded frame k
// closer to a neighbour. Prints the N x N difference matrix's diagonal and each row's nearest
// other frame. Exit 0 when all hold, 1 otherwise.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "io/png_writer.h"

namespace {

std::vector<uint8_t> load(const std::string& dir, int k, int& w, int& h) {
  char name[32];
  std::snprintf(name, sizeof name, "/frame_%05d.png", k);
  return crowdsynth::read_png(dir + name, w, h);
}

double mean_abs_rgb(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b) {
  double sum = 0.0;
  for (size_t i = 0; i < a.size(); i += 4)
    for (size_t c = 0; c < 3; ++c) sum += std::abs(int(a[i + c]) - int(b[i + c]));
  return sum / double(a.size() / 4 * 3);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: compare_video_frames PNG_DIR DECODED_DIR N MAX_MEAN\n");
    return 2;
  }
  try {
    const int n = std::atoi(argv[3]);
    const double max_mean = std::atof(argv[4]);
    if (n < 2) {
      std::printf("FAIL: N must be at least 2, got %s\n", argv[3]);
      return 1;
    }
    std::vector<std::vector<uint8_t>> png(static_cast<size_t>(n)), video(static_cast<size_t>(n));
    int w0 = 0, h0 = 0;
    for (int k = 0; k < n; ++k) {
      int w = 0, h = 0, vw = 0, vh = 0;
      png[size_t(k)] = load(argv[1], k, w, h);
      video[size_t(k)] = load(argv[2], k, vw, vh);
      if (k == 0) w0 = w, h0 = h;
      if (w != w0 || h != h0 || vw != w0 || vh != h0) {
        std::printf("FAIL: frame %d is %dx%d (PNG) and %dx%d (video), frame 0 %dx%d\n", k, w, h, vw,
                    vh, w0, h0);
        return 1;
      }
    }
    bool ok = true;
    double worst_own = 0.0, best_margin = 1e30;
    for (int k = 0; k < n; ++k) {
      const double own = mean_abs_rgb(video[size_t(k)], png[size_t(k)]);
      double nearest = 1e30;
      int nearest_j = -1;
      for (int j = 0; j < n; ++j) {
        if (j == k) continue;
        const double d = mean_abs_rgb(video[size_t(k)], png[size_t(j)]);
        if (d < nearest) nearest = d, nearest_j = j;
      }
      std::printf(
          "decoded frame %2d: mean abs diff %.3f to PNG %d, %.3f to the nearest other (PNG %d)\n",
          k, own, k, nearest, nearest_j);
      worst_own = std::max(worst_own, own);
      best_margin = std::min(best_margin, nearest - own);
      if (!(own < nearest))
        ok = (std::printf("FAIL: decoded frame %d is closest to PNG %d\n", k, nearest_j), false);
      if (own > max_mean)
        ok = (std::printf("FAIL: decoded frame %d differs by %.3f > %.3f\n", k, own, max_mean),
              false);
    }
    std::printf(
        "%d frames %dx%d: largest own difference %.3f (limit %.3f), smallest margin to another "
        "frame %.3f\n",
        n, w0, h0, worst_own, max_mean, best_margin);
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::printf("FAIL: %s\n", e.what());
    return 1;
  }
}
