#pragma once
// A seeded random stream for the learner's restarts: std::mt19937_64 with an explicit seed and
// our own uniform/normal transforms (the std:: distributions are implementation-defined, so the
// same seed would give different numbers with another standard library).
#include <cstdint>
#include <random>

namespace crowdsynth::learn {

class SeededRandom {
 public:
  // seed: any value; stream: a second index (restart number) mixed into the seed so that
  // restarts of one run draw independent streams. Same (seed, stream) -> same numbers.
  explicit SeededRandom(std::uint64_t seed, std::uint64_t stream = 0);

  // Uniform in [0, 1), 53 random bits.
  double uniform();
  // Standard normal (Box-Muller on two uniforms).
  double normal();

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace crowdsynth::learn
