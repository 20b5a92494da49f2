#pragma once
// Everyday clothing colours for crowd variety: linear RGB multipliers of the humanoid mesh's
// light neutral clothing (shirts, jackets, dresses; trousers, skirts). Chosen by eye on rendered
// crowds.
#include <cstddef>
#include <random>

#include <glm/glm.hpp>

namespace crowdsynth {

inline constexpr glm::vec3 kUpperClothing[] = {
    {0.80f, 0.80f, 0.78f}, {0.12f, 0.16f, 0.30f}, {0.45f, 0.08f, 0.10f}, {0.20f, 0.32f, 0.18f},
    {0.65f, 0.52f, 0.32f}, {0.15f, 0.15f, 0.16f}, {0.28f, 0.42f, 0.62f}, {0.70f, 0.35f, 0.12f},
    {0.50f, 0.50f, 0.52f}, {0.55f, 0.20f, 0.40f}};
inline constexpr glm::vec3 kLowerClothing[] = {
    {0.10f, 0.13f, 0.25f}, {0.14f, 0.14f, 0.15f}, {0.35f, 0.30f, 0.22f}, {0.22f, 0.30f, 0.45f},
    {0.45f, 0.42f, 0.36f}, {0.25f, 0.22f, 0.18f}};

// A palette entry with +-15 % brightness variation.
template <size_t N>
glm::vec3 clothing_color(std::mt19937_64& rng, const glm::vec3 (&palette)[N]) {
  std::uniform_int_distribution<size_t> pick(0, N - 1);
  std::uniform_real_distribution<float> shade(0.85f, 1.15f);
  // Two statements: the operands of one expression are evaluated in an unspecified order (GCC
  // and clang differ), which would give the same seed different clothes in different builds.
  const float brightness = shade(rng);
  const size_t entry = pick(rng);
  return palette[entry] * brightness;
}

}  // namespace crowdsynth
