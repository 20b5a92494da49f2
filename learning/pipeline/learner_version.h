#pragma once
// Version of the offline learner, recorded in every model file's provenance so a model can be
// traced to the code that produced it. Bump the minor number when learned results change.
namespace crowdsynth::learn {

inline constexpr const char* kLearnerVersion = "0.5";

// The version string above; a function so the library has a linkable symbol from day one.
const char* learner_version();

}  // namespace crowdsynth::learn
