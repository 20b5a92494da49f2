#pragma once
// GPU tests share one Vulkan context per test binary, created with validation on (tests run
// with CROWDSYNTH_VALIDATION=sync and VK_DRIVER_FILES pinned to lavapipe by CTest). Every test
// that uses it fails if any validation message appeared while it ran.
#include <memory>

#include <gtest/gtest.h>

#include "vk/context.h"

namespace crowdsynth::test {

// The process-wide context (created on first use). Throws if Vulkan is unavailable.
vk::Context& vk_context();

class VkTest : public ::testing::Test {
 protected:
  void SetUp() override;
  void TearDown() override;
  vk::Context& ctx() { return vk_context(); }
  // For tests that provoke validation messages on purpose: returns how many appeared since
  // SetUp (or the last call) and stops them from failing the test.
  uint64_t take_validation_messages();

 private:
  uint64_t messages_before_ = 0;
};

}  // namespace crowdsynth::test
