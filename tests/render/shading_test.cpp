// Shading of the GPU crowd frame (GpuCrowdPipeline) checked as properties, each on a small frame
// of one to three procedural humanoids:
//  - the sun shadow: a golden (tests/golden/sun_shadow.png: one walker under a low sun from the
//    left-back, its long shadow falling across the gridded ground towards the lower right) and,
//    against the same frame with shadows off, ground points along the shadow's line are darker
//    and nothing is brighter;
//  - distance fog: far ground is closer to the fog colour (the clear colour of the sky) than near
//    ground, and closer than the same ground without fog;
//  - MSAA: at 4x a figure's silhouette has pixels of intermediate colour that 1x does not.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "anim/humanoid_mesh.h"
#include "io/model_file.h"
#include "render/gpu_crowd_pipeline.h"
#include "support/gpu/golden.h"
#include "support/gpu/vk_test_context.h"
#include "support/test_data.h"

namespace crowdsynth {
namespace {

class ShadingTest : public test::VkTest {
 protected:
  void SetUp() override {
    VkTest::SetUp();
    model_ = load_model(test::source_dir() / "assets" / "default_model.csm");
    humanoid_ = make_humanoid_mesh(model_.skeleton);
  }
  // `n` walkers 1.5 m apart along x at z = 0, heading +Z, after one 1/60 s step.
  std::vector<uint8_t> render(int n, const Camera& cam, const SceneLook& look, uint32_t w,
                              uint32_t h, uint32_t samples) {
    std::vector<CharacterControl> controls;
    std::vector<float> blends, phase;
    std::vector<gpu::InstanceData> tints;
    for (int i = 0; i < n; ++i) {
      controls.push_back(
          {{(i - 0.5f * (n - 1)) * 1.5f, 0.0f}, 0.0f, 1.0f / model_.styles[0].cycle_duration});
      std::vector<float> row(model_.styles.size(), 0.0f);
      row[0] = 1.0f;
      blends.insert(blends.end(), row.begin(), row.end());
      phase.push_back(0.25f + 0.3f * i);
      tints.push_back({glm::vec4(0.25f, 0.35f, 0.6f, 1.0f), glm::vec4(0.4f, 0.38f, 0.35f, 1.0f)});
    }
    GpuCrowdPipeline p(ctx(), model_, humanoid_, controls, blends, phase, tints,
                       GpuCrowdPipelineDesc{w, h, samples});
    p.animation().step(1.0 / 60.0);
    p.animation().drain();
    EXPECT_FALSE(p.frame(0, 1.0 / 60.0, cam, look).has_value());
    std::vector<FinishedFrame> f = p.finish();
    EXPECT_EQ(f.size(), 1u);
    return std::move(f.at(0).rgba);
  }
  SynergyModel model_;
  SkinnedMesh humanoid_;
};

int luminance(const std::vector<uint8_t>& img, size_t pixel) {
  return (2 * img[4 * pixel] + 5 * img[4 * pixel + 1] + img[4 * pixel + 2]) / 8;
}

// The pixel of world point p, or false when it is off screen.
bool project(const Camera& cam, glm::vec3 p, int w, int h, int& x, int& y) {
  const glm::vec4 c = cam.view_projection(float(w) / float(h)) * glm::vec4(p, 1.0f);
  if (c.w <= 0.0f) return false;
  x = int(std::floor((c.x / c.w * 0.5f + 0.5f) * w));
  y = int(std::floor((c.y / c.w * 0.5f + 0.5f) * h));
  return x >= 0 && y >= 0 && x < w && y < h;
}

TEST_F(ShadingTest, LowSunCastsALongShadowOnTheGround) {
  const int w = 320, h = 240;
  SceneLook look;
  const float elevation = glm::radians(20.0f);
  const glm::vec3 towards_sun_flat = glm::normalize(glm::vec3(-0.8f, 0.0f, -0.6f));
  look.sun_direction =
      glm::normalize(towards_sun_flat * std::cos(elevation) + glm::vec3(0, std::sin(elevation), 0));
  const Camera cam = orbit_camera({1.2f, 0.6f, 0.9f}, 7.5f, 200.0f, 30.0f);
  const std::vector<uint8_t> on = render(1, cam, look, w, h, 4);
  EXPECT_TRUE(test::matches_golden("sun_shadow", on, w, h));
  SceneLook off = look;
  off.shadows = false;
  const std::vector<uint8_t> dark = render(1, cam, off, w, h, 4);
  int darker = 0, brighter = 0;
  for (size_t i = 0; i < size_t(w) * h; ++i) {
    const int d = luminance(dark, i) - luminance(on, i);
    darker += d > 10;
    brighter += d < -2;
  }
  // The shadow of a 1.75 m figure under a 20 degree sun is 4.8 m long: ground points 2-4 m from
  // the feet, away from the sun, lie in the shadow of the torso (measured: luminance 177 -> 135,
  // 161 -> 119 on a grid line; 1.5 m falls between the striding legs).
  int along = 0, checked = 0;
  for (float s = 2.0f; s <= 4.0f; s += 0.5f) {
    int x, y;
    ASSERT_TRUE(project(cam, -towards_sun_flat * s, w, h, x, y)) << s;
    const size_t i = size_t(y) * w + x;
    ++checked;
    along += luminance(dark, i) - luminance(on, i) > 25;
  }
  std::printf(
      "shadow: %d pixels darker by > 10, %d brighter; %d of %d points along the shadow darker by > "
      "25\n",
      darker, brighter, along, checked);
  EXPECT_GT(darker, 800);
  EXPECT_EQ(brighter, 0);
  EXPECT_EQ(along, checked);
}

// Mean absolute difference (0-255 per channel) between the pixels of rows [y0, y1), columns
// [0, x1) and `ref`.
double band_distance(const std::vector<uint8_t>& img, int w, int y0, int y1, int x1,
                     const uint8_t* ref) {
  double sum = 0.0;
  int n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < x1; ++x, ++n)
      for (int c = 0; c < 3; ++c)
        sum += std::abs(int(img[4 * (size_t(y) * w + x) + c]) - int(ref[c])) / 3.0;
  return sum / n;
}

TEST_F(ShadingTest, FogPullsFarGroundToTheFogColour) {
  const int w = 320, h = 240;
  const Camera cam = orbit_camera({0.0f, 0.5f, 30.0f}, 40.0f, 0.0f, 4.0f);  // low, looking +Z
  SceneLook look, clear = look;
  clear.fog_density = 0.0f;
  const std::vector<uint8_t> fog = render(1, cam, look, w, h, 1),
                             none = render(1, cam, clear, w, h, 1);
  int hx, horizon;  // the ground 350 m ahead, just below the horizon
  ASSERT_TRUE(project(cam, {0.0f, 0.0f, 350.0f}, w, h, hx, horizon));
  ASSERT_GT(horizon, 20);
  ASSERT_LT(horizon, h - 40);
  // The left quarter of the frame (the walker is in the middle): far ground a few rows under the
  // horizon (about 60-200 m away), near ground the bottom rows (about 10 m); the fog colour is
  // the sky's (the clear colour goes through the same tonemap).
  const uint8_t* sky = &fog[4 * size_t(w / 8)];
  const double far_fog = band_distance(fog, w, horizon + 2, horizon + 8, w / 4, sky);
  const double near_fog = band_distance(fog, w, h - 10, h, w / 4, sky);
  const double far_none = band_distance(none, w, horizon + 2, horizon + 8, w / 4, sky);
  const double near_none = band_distance(none, w, h - 10, h, w / 4, sky);
  std::printf(
      "fog: horizon row %d; distance to the fog colour: far %.1f near %.1f (no fog: far %.1f near "
      "%.1f)\n",
      horizon, far_fog, near_fog, far_none, near_none);
  EXPECT_LT(far_fog, 0.5 * near_fog);
  EXPECT_LT(far_fog, 0.5 * far_none);
}

// Pixels strictly between two neighbours across an edge: horizontal or vertical neighbours whose
// luminance differs by more than 100 (a blue shirt or dark shoe on the light ground), the pixel
// more than 30 from both. 1x has some too (limbs one or two pixels wide); the thresholds are the
// ones of 9 tried (contrast 60/80/100, margin 10/20/30) that separate 1x and 4x best (82 and 275
// pixels).
int intermediate_pixels(const std::vector<uint8_t>& img, int w, int h) {
  const int contrast = 100, margin = 30;
  int n = 0;
  for (int y = 1; y + 1 < h; ++y)
    for (int x = 1; x + 1 < w; ++x) {
      const int p = luminance(img, size_t(y) * w + x);
      bool mid = false;
      for (const auto& [a, b] : {std::pair{size_t(y) * w + x - 1, size_t(y) * w + x + 1},
                                 std::pair{size_t(y - 1) * w + x, size_t(y + 1) * w + x}}) {
        const int la = luminance(img, a), lb = luminance(img, b);
        mid = mid || (std::abs(la - lb) > contrast && p > std::min(la, lb) + margin &&
                      p < std::max(la, lb) - margin);
      }
      n += mid;
    }
  return n;
}

TEST_F(ShadingTest, MsaaGivesSilhouettesIntermediatePixels) {
  const int w = 240, h = 180;
  const Camera cam = orbit_camera({0.0f, 0.9f, 0.0f}, 6.0f, 160.0f, 10.0f);
  SceneLook look;  // no shadows (their soft edges are intermediate at 1x too)
  look.shadows = false;
  const int one = intermediate_pixels(render(3, cam, look, w, h, 1), w, h);
  const int four = intermediate_pixels(render(3, cam, look, w, h, 4), w, h);
  std::printf("msaa: intermediate edge pixels 1x %d, 4x %d\n", one, four);
  EXPECT_GT(four, 2 * one);
}

}  // namespace
}  // namespace crowdsynth
