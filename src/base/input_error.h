#pragma once
// Error type for bad input files and arguments (BVH, glTF, model files, scenes, CLI values).
// The message names the file and, where it applies, the line or field, e.g.
//   "walk.bvh:42: expected 3 channels for joint 'lknee', got 2".
// The CLI maps InputError to exit code 2; other exceptions are internal errors (exit code 1).
#include <stdexcept>
#include <string>

namespace crowdsynth {

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace crowdsynth
