// Vulkan core on lavapipe: device selection, buffers, one-shot submission, offscreen readback
// with a padded row pitch, timestamps, and the validation gate itself.
#include <cstring>
#include <numeric>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "support/gpu/vk_test_context.h"
#include "vk/buffer.h"
#include "vk/check.h"
#include "vk/commands.h"
#include "vk/offscreen_target.h"
#include "vk/timestamps.h"

namespace crowdsynth {
namespace {

using test::VkTest;

TEST_F(VkTest, PicksLavapipeWithValidation) {
  // CTest pins VK_DRIVER_FILES to lavapipe, so whatever the machine has, tests run on it.
  EXPECT_NE(ctx().info().name.find("llvmpipe"), std::string::npos) << ctx().info().name;
  EXPECT_TRUE(ctx().validation_enabled());
  EXPECT_EQ(ctx().info().type, "CPU");
}

TEST_F(VkTest, UnknownDeviceNameIsAClearError) {
  vk::ContextOptions o;
  o.device_name = "no-such-gpu-1234";
  try {
    vk::Context c(o);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    std::string msg = e.what();
    EXPECT_NE(msg.find("no-such-gpu-1234"), std::string::npos) << msg;
    EXPECT_NE(msg.find("llvmpipe"), std::string::npos) << "message should list the devices: " << msg;
  }
}

TEST_F(VkTest, DeviceLocalBufferRoundTrip) {
  std::vector<uint32_t> data(10000);
  std::iota(data.begin(), data.end(), 7u);
  const VkDeviceSize bytes = data.size() * 4;
  vk::Buffer gpu(ctx(), bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, vk::MemoryUse::DeviceLocal, "test");
  gpu.upload(ctx(), data.data(), bytes);
  vk::Buffer back(ctx(), bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, vk::MemoryUse::Readback, "test readback");
  vk::submit_one_shot(ctx(), [&](VkCommandBuffer cmd) {
    VkBufferCopy region{0, 0, bytes};
    vkCmdCopyBuffer(cmd, gpu.get(), back.get(), 1, &region);
    vk::memory_barrier(cmd, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                       VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
  });
  back.invalidate(ctx());
  EXPECT_EQ(std::memcmp(back.mapped(), data.data(), bytes), 0);
}

// A width whose rows are not a multiple of the copy alignment: read_pixels must unpad.
TEST_F(VkTest, OffscreenClearReadbackHonoursRowPitch) {
  for (uint32_t samples : {1u, 4u}) {
    vk::OffscreenTargetDesc d;
    d.width = 333;
    d.height = 77;
    d.samples = VkSampleCountFlagBits(samples);
    d.color_format = VK_FORMAT_R8G8B8A8_UNORM;
    d.readback_slots = 1;
    vk::OffscreenTarget target(ctx(), d);
    EXPECT_GT(target.row_pitch(), d.width * 4);
    EXPECT_EQ(target.row_pitch() % 256, 0u);
    const float clear[4] = {1.0f, 0.5f, 0.0f, 1.0f};
    vk::submit_one_shot(ctx(), [&](VkCommandBuffer cmd) {
      target.begin_rendering(cmd, clear);
      target.end_rendering(cmd);
      target.record_readback(cmd, 0);
    });
    std::vector<uint8_t> px(d.width * d.height * 4);
    target.read_pixels(ctx(), 0, px);
    for (size_t i = 0; i < px.size(); i += 4) {
      ASSERT_EQ(px[i + 0], 255) << "pixel " << i / 4 << " samples " << samples;
      ASSERT_NEAR(px[i + 1], 128, 1) << "pixel " << i / 4;
      ASSERT_EQ(px[i + 2], 0);
      ASSERT_EQ(px[i + 3], 255);
    }
  }
}

TEST_F(VkTest, TimestampsAreMonotonic) {
  vk::TimestampPool pool(ctx(), 3);
  vk::Buffer a(ctx(), 1 << 20, VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
               vk::MemoryUse::DeviceLocal);
  vk::Buffer b(ctx(), 1 << 20, VK_BUFFER_USAGE_TRANSFER_DST_BIT, vk::MemoryUse::DeviceLocal);
  vk::submit_one_shot(ctx(), [&](VkCommandBuffer cmd) {
    pool.reset(cmd);
    pool.write(cmd, 0, VK_PIPELINE_STAGE_2_TOP_OF_PIPE_BIT);
    vkCmdFillBuffer(cmd, a.get(), 0, VK_WHOLE_SIZE, 0x12345678u);
    // ALL_TRANSFER, not CLEAR: see SynchronizationGateCatchesAMissingBarrier.
    vk::memory_barrier(cmd, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                       VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
    pool.write(cmd, 1, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT);
    VkBufferCopy region{0, 0, 1 << 20};
    vkCmdCopyBuffer(cmd, a.get(), b.get(), 1, &region);
    pool.write(cmd, 2, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT);
  });
  std::vector<double> ns = pool.read_ns(ctx(), 3);
  EXPECT_EQ(ns[0], 0.0);
  EXPECT_GE(ns[1], ns[0]);
  EXPECT_GE(ns[2], ns[1]);
}

TEST_F(VkTest, VkCheckNamesTheResult) {
  try {
    VK_CHECK(VK_ERROR_OUT_OF_DEVICE_MEMORY);
    FAIL();
  } catch (const vk::VulkanError& e) {
    EXPECT_EQ(e.result(), VK_ERROR_OUT_OF_DEVICE_MEMORY);
    EXPECT_NE(std::string(e.what()).find("VK_ERROR_OUT_OF_DEVICE_MEMORY"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("vk_core_test.cpp"), std::string::npos);
  }
}

// The gate works: an invalid call (a zero-sized buffer violates VUID-VkBufferCreateInfo-size-00912)
// is reported by the validation layer and counted.
TEST_F(VkTest, ValidationGateCatchesMisuse) {
  VkBufferCreateInfo ci{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  ci.size = 0;
  ci.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
  VkBuffer buffer = VK_NULL_HANDLE;
  VkResult r = vkCreateBuffer(ctx().device(), &ci, nullptr, &buffer);
  if (r == VK_SUCCESS) vkDestroyBuffer(ctx().device(), buffer, nullptr);
  EXPECT_GE(take_validation_messages(), 1u);
}

// The synchronization gate works: a transfer write (fill) followed by a transfer read (copy) of the
// same buffer with no barrier between them is a read-after-write hazard, reported by
// synchronization validation (CTest runs every GPU test with CROWDSYNTH_VALIDATION=sync); the same
// commands with the barrier are clean.
TEST_F(VkTest, SynchronizationGateCatchesAMissingBarrier) {
  ASSERT_TRUE(ctx().synchronization_validation_enabled())
      << "GPU tests must run with CROWDSYNTH_VALIDATION=sync (tests/CMakeLists.txt sets it)";
  constexpr VkDeviceSize kBytes = 4096;
  const VkBufferUsageFlags usage = VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
  vk::Buffer src(ctx(), kBytes, usage, vk::MemoryUse::DeviceLocal, "sync gate source");
  vk::Buffer dst(ctx(), kBytes, usage, vk::MemoryUse::Readback, "sync gate destination");
  auto record = [&](bool with_barrier) {
    vk::submit_one_shot(ctx(), [&](VkCommandBuffer cmd) {
      vkCmdFillBuffer(cmd, src.get(), 0, kBytes, 0x5a5a5a5au);
      // Source stage ALL_TRANSFER (= CLEAR | COPY | ...): the spec puts vkCmdFillBuffer in the
      // CLEAR stage, the validation layer of Debian 12 (1.3.239) tracks it in COPY and reports a
      // CLEAR-only barrier as a hazard (Vulkan-ValidationLayers issue 7406, fixed in 1.3.280 by
      // PR 7543). ALL_TRANSFER is correct under both readings.
      if (with_barrier)
        vk::memory_barrier(cmd, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                           VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
      const VkBufferCopy region{0, 0, kBytes};
      vkCmdCopyBuffer(cmd, src.get(), dst.get(), 1, &region);
      vk::memory_barrier(cmd, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                         VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
    });
  };
  record(false);
  const uint64_t broken = take_validation_messages();
  EXPECT_GE(broken, 1u) << "a fill followed by a copy without a barrier was not reported";
  bool hazard = false;
  for (const std::string& m : ctx().validation_messages()) hazard |= m.find("SYNC-HAZARD-READ") != std::string::npos;
  EXPECT_TRUE(hazard) << "no SYNC-HAZARD-READ-AFTER-WRITE among the messages";
  record(true);
  EXPECT_EQ(take_validation_messages(), 0u) << "the same commands with the barrier were reported";
  dst.invalidate(ctx());
  EXPECT_EQ(dst.mapped_as<uint32_t>()[kBytes / 4 - 1], 0x5a5a5a5au);
}

}  // namespace
}  // namespace crowdsynth
