#pragma once
// Golden-image comparison (HOUSE_STYLE "Tests"): a rendered RGBA8 image is compared with
// tests/golden/<name>.png. Failure modes, each its own message: missing golden, size mismatch,
// too many differing pixels. On any failure the actual image and a diff image (differing
// pixels in red over a darkened copy) are written to <build>/test_scratch/golden/.
// CROWDSYNTH_UPDATE_GOLDENS=1 writes the golden instead of comparing (tools/update-goldens).
#include <cstdint>
#include <span>
#include <string>

#include <gtest/gtest.h>

namespace crowdsynth::test {

struct GoldenTolerance {
  int max_channel_difference = 24;        // a pixel differs when any channel differs by more
  double max_differing_fraction = 0.002;  // allowed fraction of differing pixels
};

::testing::AssertionResult matches_golden(const std::string& name, std::span<const uint8_t> rgba,
                                          int width, int height, GoldenTolerance tol = {});

}  // namespace crowdsynth::test
