// compare_view_screenshot VIEW.png RENDER.png BAND_HEIGHT: checks a `crowdsynth view` screenshot
// against an offscreen `crowdsynth render` of the same scene, time and camera. Passes (exit 0)
// when both have one size; below the text band (its top BAND_HEIGHT rows) at most 1 % of the
// pixels differ by more than 24 in a channel (the lavapipe golden tolerance, with room for the
// float round trip of the orbit camera); the render is not one flat colour there (it shows a
// crowd); and the band holds both text ink (grey 255) and band background (grey 24). Prints the
// measurements either way.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <set>
#include <vector>

#include "io/png_writer.h"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: compare_view_screenshot VIEW.png RENDER.png BAND_HEIGHT\n");
    return 2;
  }
  try {
    int vw = 0, vh = 0, rw = 0, rh = 0;
    const std::vector<uint8_t> view = crowdsynth::read_png(argv[1], vw, vh);
    const std::vector<uint8_t> render = crowdsynth::read_png(argv[2], rw, rh);
    const int band = std::atoi(argv[3]);
    if (vw != rw || vh != rh) {
      std::printf("FAIL: view is %dx%d, render %dx%d\n", vw, vh, rw, rh);
      return 1;
    }
    if (band <= 0 || band >= vh) {
      std::printf("FAIL: band height %d outside 1..%d\n", band, vh - 1);
      return 1;
    }
    size_t differing = 0, compared = 0, ink = 0, background = 0;
    std::set<uint32_t> colours;
    for (int y = 0; y < vh; ++y)
      for (int x = 0; x < vw; ++x) {
        const size_t i = (size_t(y) * size_t(vw) + size_t(x)) * 4;
        if (y < band) {
          ink += view[i] == 255 && view[i + 1] == 255 && view[i + 2] == 255;
          background += view[i] == 24 && view[i + 1] == 24 && view[i + 2] == 24;
          continue;
        }
        int d = 0;
        for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(int(view[i + c]) - int(render[i + c])));
        differing += d > 24;
        ++compared;
        if (colours.size() < 1000) colours.insert(uint32_t(render[i]) << 16 | uint32_t(render[i + 1]) << 8 | render[i + 2]);
      }
    const double fraction = double(differing) / double(compared);
    std::printf("%dx%d: %zu of %zu pixels below the band differ (%.4f %%); render has %s%zu colours; band: %zu ink, "
                "%zu background pixels\n",
                vw, vh, differing, compared, 100.0 * fraction, colours.size() >= 1000 ? ">= " : "", colours.size(), ink,
                background);
    bool ok = true;
    if (fraction > 0.01) ok = (std::printf("FAIL: more than 1 %% of the pixels differ\n"), false);
    if (colours.size() < 50) ok = (std::printf("FAIL: the render is (nearly) flat: no crowd in view\n"), false);
    if (ink < 100) ok = (std::printf("FAIL: no text in the band\n"), false);
    if (background < size_t(vw) * size_t(band) / 4) ok = (std::printf("FAIL: the band background is missing\n"), false);
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::printf("FAIL: %s\n", e.what());
    return 1;
  }
}
