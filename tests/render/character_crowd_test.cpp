// Retargeted glTF characters in the GPU crowd (GpuCrowdPipeline with several body types): the
// culling pass sorts every character into its own mesh type's lists, and two golden frames at
// 320x240 (look at them when they change):
//  - knights_walking.png: five textured KayKit Knights mid-stride on the gridded ground, seen
//    from the front right: grey-blue helmet with its visor open on a skin-coloured face, steel
//    armour with a red belt and gem from the texture; feet on the ground, arms at the sides, no
//    limb twisted or stretched, each with its shadow to the lower right.
//  - mixed_crowd.png: Knights walking among procedural humanoids of different heights, widths
//    and clothing tints; each figure with its own mesh, shadows and contact discs. The far
//    Knights (level 2) are flat-shaded steel grey with skin-coloured visors, the colours of the
//    near ones (no orange: anim/lod_uv_charts.h).
// The base-colour factor of a textured mesh multiplies its texture (a twin: factor x texel drawn
// the same as a texture holding the product).
#include <cmath>
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "anim/clothing_palette.h"
#include "anim/crowd_animation.h"
#include "anim/humanoid_mesh.h"
#include "io/character_file.h"
#include "io/model_file.h"
#include "render/gpu_crowd_pipeline.h"
#include "support/gpu/golden.h"
#include "support/gpu/vk_test_context.h"
#include "support/test_data.h"

namespace crowdsynth {
namespace {

struct Crowd {
  std::vector<CharacterControl> controls;
  std::vector<float> blends, phase;
  std::vector<gpu::InstanceData> tints;
  CrowdBodies bodies;
};

class CharacterCrowdTest : public test::VkTest {
 protected:
  void SetUp() override {
    VkTest::SetUp();
    model_ = load_model(test::source_dir() / "assets" / "default_model.csm");
    humanoid_ = make_humanoid_mesh(model_.skeleton);
  }
  // Loads the Knight (false when the shared folder is absent).
  bool load_knight() {
    if (!test::mocap_dir()) return false;
    knight_ = load_character_body(test::source_dir() / "assets" / "characters" / "knight.json",
                                  model_.skeleton, contact_rule(model_).ankle_height);
    return true;
  }
  // `n` characters in rows facing +Z; character i wears type types(i) with size jitter `jitter`.
  Crowd crowd(int n, int columns, float spacing, float jitter, uint64_t seed,
              uint32_t (*types)(int)) const {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    Crowd c;
    c.bodies.types.push_back({model_.skeleton, humanoid_.inverse_bind, 1.0f, 0.0f});
    c.bodies.types.push_back({knight_.body.skeleton, knight_.body.mesh.inverse_bind,
                              knight_.body.root_height_scale, knight_.body.root_height_offset});
    const int style = 0;
    for (int i = 0; i < n; ++i) {
      c.controls.push_back(
          {{(i % columns - 0.5f * (columns - 1)) * spacing + 0.2f * (unit(rng) - 0.5f),
            (i / columns) * -1.6f},
           0.0f,
           (0.95f + 0.1f * unit(rng)) / model_.styles[style].cycle_duration});
      c.phase.push_back(unit(rng));
      std::vector<float> row(model_.styles.size(), 0.0f);
      row[style] = 1.0f;
      c.blends.insert(c.blends.end(), row.begin(), row.end());
      c.tints.push_back({glm::vec4(clothing_color(rng, kUpperClothing), 1.0f),
                         glm::vec4(clothing_color(rng, kLowerClothing), 1.0f)});
      CharacterBody b;
      b.type = types(i);
      b.height_scale = 1.0f + jitter * (2.0f * unit(rng) - 1.0f);
      b.width_scale = 1.0f + jitter * (2.0f * unit(rng) - 1.0f);
      c.bodies.characters.push_back(b);
    }
    return c;
  }
  std::unique_ptr<GpuCrowdPipeline> pipeline(const Crowd& c, uint32_t w, uint32_t h) {
    const std::vector<SkinnedMesh> meshes = {humanoid_, knight_.body.mesh};
    const std::vector<TextureImage> textures = {TextureImage{}, knight_.texture};
    return std::make_unique<GpuCrowdPipeline>(ctx(), model_, c.bodies, meshes, textures, c.controls,
                                              c.blends, c.phase, c.tints,
                                              GpuCrowdPipelineDesc{w, h, 4});
  }
  static std::vector<uint8_t> frame_after(GpuCrowdPipeline& p, const Camera& cam, int steps) {
    for (int i = 0; i < steps; ++i) p.animation().step(1.0 / 60.0);
    p.animation().drain();
    EXPECT_FALSE(p.frame(0, 1.0 / 60.0, cam, SceneLook{}).has_value());
    std::vector<FinishedFrame> f = p.finish();
    EXPECT_EQ(f.size(), 1u);
    return std::move(f.at(0).rgba);
  }
  SynergyModel model_;
  SkinnedMesh humanoid_;
  LoadedCharacter knight_;
};

uint32_t all_knights(int) {
  return 1;
}
uint32_t every_third_knight(int i) {
  return i % 3 == 1 ? 1u : 0u;
}

TEST_F(CharacterCrowdTest, EachCharacterIsDrawnWithItsOwnMesh) {
  if (!load_knight()) GTEST_SKIP() << "../shared/mocap not found: the Knight is needed";
  const Crowd c = crowd(30, 6, 1.4f, 0.1f, 2, every_third_knight);
  auto p = pipeline(c, 320, 240);
  const Camera cam = orbit_camera({0.0f, 0.9f, -3.0f}, 14.0f, 150.0f, 25.0f);
  frame_after(*p, cam, 1);
  std::set<uint32_t> seen;
  for (int mesh = 0; mesh < 2; ++mesh)
    for (int lod = 0; lod < 3; ++lod)
      for (uint32_t ch : p->renderer().visible(lod, mesh)) {
        EXPECT_EQ(c.bodies.characters[ch].type, uint32_t(mesh)) << "character " << ch;
        EXPECT_TRUE(seen.insert(ch).second) << "character " << ch << " drawn twice";
      }
  EXPECT_EQ(seen.size(), 30u);  // the whole crowd is in view
}

TEST_F(CharacterCrowdTest, KnightsWalkingGolden) {
  if (!load_knight()) GTEST_SKIP() << "../shared/mocap not found: the Knight is needed";
  const Crowd c = crowd(5, 5, 1.3f, 0.0f, 5, all_knights);
  auto p = pipeline(c, 320, 240);
  const Camera cam = orbit_camera({0.0f, 0.8f, 0.3f}, 6.5f, 150.0f, 12.0f);
  const std::vector<uint8_t> img = frame_after(*p, cam, 40);
  EXPECT_TRUE(test::matches_golden("knights_walking", img, 320, 240));
}

float srgb_decode(uint8_t c) {
  const float s = c / 255.0f;
  return s <= 0.04045f ? s / 12.92f : std::pow((s + 0.055f) / 1.055f, 2.4f);
}
uint8_t srgb_encode(float l) {
  const float s = l <= 0.0031308f ? 12.92f * l : 1.055f * std::pow(l, 1.0f / 2.4f) - 0.055f;
  return static_cast<uint8_t>(std::lround(std::clamp(s, 0.0f, 1.0f) * 255.0f));
}

// Three humanoids wearing a 2 x 2 texture (every vertex at texel (0, 0)'s centre): drawn with
// baseColorFactor f, they look as with factor 1 and the texel replaced by f x texel (within
// 8-bit rounding of the product, 2 levels), and unlike factor 1 on the original texel.
TEST_F(CharacterCrowdTest, BaseColorFactorMultipliesTheTexture) {
  SkinnedMesh mesh = humanoid_;
  mesh.uvs.assign(mesh.vertex_count(), glm::vec2(0.25f));
  TextureImage tex;
  tex.width = tex.height = 2;
  tex.rgba = {200, 180, 160, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 0, 255, 255};
  const glm::vec4 factor(0.9f, 0.45f, 0.2f, 1.0f);
  TextureImage product = tex;
  for (int c = 0; c < 3; ++c) product.rgba[c] = srgb_encode(factor[c] * srgb_decode(tex.rgba[c]));
  std::vector<CharacterControl> controls;
  std::vector<float> blends, phase;
  std::vector<gpu::InstanceData> tints;
  for (int i = 0; i < 3; ++i) {
    controls.push_back({{(i - 1) * 1.2f, 0.0f}, 0.0f, 1.0f / model_.styles[0].cycle_duration});
    std::vector<float> row(model_.styles.size(), 0.0f);
    row[0] = 1.0f;
    blends.insert(blends.end(), row.begin(), row.end());
    phase.push_back(0.3f * i);
    tints.push_back({glm::vec4(1.0f), glm::vec4(1.0f)});
  }
  const CrowdBodies bodies = uniform_bodies(model_.skeleton, humanoid_.inverse_bind, 3);
  const Camera cam = orbit_camera({0.0f, 0.9f, 0.0f}, 5.0f, 160.0f, 10.0f);
  auto render = [&](const TextureImage& t, glm::vec4 f) {
    TextureImage tt = t;
    tt.factor = f;
    const std::vector<SkinnedMesh> meshes = {mesh};
    const std::vector<TextureImage> textures = {tt};
    GpuCrowdPipeline p(ctx(), model_, bodies, meshes, textures, controls, blends, phase, tints,
                       GpuCrowdPipelineDesc{160, 120, 1});
    return frame_after(p, cam, 10);
  };
  const std::vector<uint8_t> with_factor = render(tex, factor), baked = render(product, glm::vec4(1.0f)),
                             white = render(tex, glm::vec4(1.0f));
  int worst = 0, changed = 0;
  for (size_t i = 0; i < with_factor.size(); i += 4) {
    int d = 0, w = 0;
    for (int c = 0; c < 3; ++c) {
      d = std::max(d, std::abs(int(with_factor[i + c]) - int(baked[i + c])));
      w = std::max(w, std::abs(int(with_factor[i + c]) - int(white[i + c])));
    }
    worst = std::max(worst, d);
    changed += w > 30;
  }
  std::printf("factor vs baked product: max difference %d; pixels the factor changes by > 30: %d\n", worst,
              changed);
  EXPECT_LE(worst, 2);
  EXPECT_GT(changed, 300);  // the figures cover well over 300 of the 19,200 pixels
}

TEST_F(CharacterCrowdTest, MixedCrowdGolden) {
  if (!load_knight()) GTEST_SKIP() << "../shared/mocap not found: the Knight is needed";
  const Crowd c = crowd(24, 6, 1.4f, 0.12f, 9, every_third_knight);
  auto p = pipeline(c, 320, 240);
  const Camera cam = orbit_camera({0.0f, 0.8f, -2.4f}, 10.0f, 150.0f, 20.0f);
  const std::vector<uint8_t> img = frame_after(*p, cam, 40);
  EXPECT_TRUE(test::matches_golden("mixed_crowd", img, 320, 240));
}

}  // namespace
}  // namespace crowdsynth
