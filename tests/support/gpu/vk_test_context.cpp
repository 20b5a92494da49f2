#include "support/gpu/vk_test_context.h"

#include <cstdlib>
#include <string>

namespace crowdsynth::test {

vk::Context& vk_context() {
  static std::unique_ptr<vk::Context> ctx = [] {
    vk::ContextOptions o;
    o.validation = true;  // always in tests, whatever the environment says
    o = vk::options_from_environment(o);
    return std::make_unique<vk::Context>(o);
  }();
  return *ctx;
}

void VkTest::SetUp() { messages_before_ = vk_context().validation_message_count(); }

uint64_t VkTest::take_validation_messages() {
  const uint64_t now = vk_context().validation_message_count();
  const uint64_t n = now - messages_before_;
  messages_before_ = now;
  return n;
}

void VkTest::TearDown() {
  const uint64_t now = vk_context().validation_message_count();
  if (now != messages_before_) {
    std::string all;
    for (const auto& m : vk_context().validation_messages()) all += m + "\n";
    ADD_FAILURE() << (now - messages_before_) << " Vulkan validation message(s) during this test:\n" << all;
  }
}

}  // namespace crowdsynth::test
