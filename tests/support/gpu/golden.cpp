#include "support/gpu/golden.h"

#include <cstdlib>
#include <filesystem>
#include <vector>

#include "io/png_writer.h"
#include "support/test_data.h"

namespace crowdsynth::test {

::testing::AssertionResult matches_golden(const std::string& name, std::span<const uint8_t> rgba,
                                          int width, int height, GoldenTolerance tol) {
  const std::filesystem::path golden = source_dir() / "tests" / "golden" / (name + ".png");
  const std::filesystem::path out_dir = std::filesystem::path(CROWDSYNTH_BINARY_DIR) / "test_scratch" / "golden";
  std::filesystem::create_directories(out_dir);
  const std::filesystem::path actual = out_dir / (name + ".actual.png");
  const char* update = std::getenv("CROWDSYNTH_UPDATE_GOLDENS");
  if (update && std::string(update) == "1") {
    write_png(golden, rgba, width, height, 9);
    return ::testing::AssertionSuccess() << "updated " << golden;
  }
  if (!std::filesystem::exists(golden)) {
    write_png(actual, rgba, width, height, 6);
    return ::testing::AssertionFailure() << "missing golden " << golden << " (actual written to " << actual
                                         << "; run tools/update-goldens after checking it)";
  }
  int gw = 0, gh = 0;
  std::vector<uint8_t> ref = read_png(golden, gw, gh);
  if (gw != width || gh != height) {
    write_png(actual, rgba, width, height, 6);
    return ::testing::AssertionFailure() << "golden " << golden << " is " << gw << "x" << gh << ", rendered "
                                         << width << "x" << height;
  }
  const size_t pixels = size_t(width) * height;
  size_t differing = 0;
  int worst = 0;
  std::vector<uint8_t> diff(pixels * 4);
  for (size_t p = 0; p < pixels; ++p) {
    int d = 0;
    for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(int(rgba[p * 4 + c]) - int(ref[p * 4 + c])));
    worst = std::max(worst, d);
    const bool bad = d > tol.max_channel_difference;
    differing += bad;
    for (int c = 0; c < 3; ++c) diff[p * 4 + c] = bad ? (c == 0 ? 255 : 0) : uint8_t(ref[p * 4 + c] / 3);
    diff[p * 4 + 3] = 255;
  }
  const double fraction = double(differing) / double(pixels);
  if (fraction > tol.max_differing_fraction) {
    write_png(actual, rgba, width, height, 6);
    const std::filesystem::path diff_path = out_dir / (name + ".diff.png");
    write_png(diff_path, diff, width, height, 6);
    return ::testing::AssertionFailure() << name << ": " << differing << " pixels (" << fraction * 100.0
                                         << " %) differ by more than " << tol.max_channel_difference
                                         << " (max difference " << worst << "); allowed "
                                         << tol.max_differing_fraction * 100.0 << " %. Actual: " << actual
                                         << ", diff: " << diff_path;
  }
  return ::testing::AssertionSuccess() << differing << " pixels differ, max difference " << worst;
}

}  // namespace crowdsynth::test
