// The Vulkan context: device listing, and that the validation counter the GPU tests rely on really
// counts (a test that fails on validation messages is only as good as this).
#include <gtest/gtest.h>

#include "gpu/vulkan_context.h"
#include "gpu_fixture.h"

using namespace vmls;

TEST(GpuContextTest, ListsDevicesWithVerdicts) {
    std::vector<DeviceInfo> devices;
    try {
        devices = GpuContext::enumerateDevices();
    } catch (const std::exception& e) {
        GTEST_SKIP() << "no Vulkan loader or driver: " << e.what();
    }
    if (devices.empty()) GTEST_SKIP() << "no Vulkan device";
    for (const auto& d : devices) {
        EXPECT_FALSE(d.name.empty());
        EXPECT_EQ(d.suitable, d.reason.empty()) << d.name;
    }
}

TEST(GpuContextTest, ValidationCounterCountsInvalidUsage) {
    std::string why;
    if (!vmls::testing::sharedContext(&why)) GTEST_SKIP() << "no usable Vulkan device: " << why;
    GpuOptions options;
    options.validation = true;
    GpuContext ctx(options);
    ASSERT_TRUE(ctx.validationEnabled());
    ASSERT_EQ(ctx.validation().errors, 0u);
    // A buffer with no usage flags violates VUID-VkBufferCreateInfo-usage-requiredbitmask.
    vk::BufferCreateInfo info({}, 256, vk::BufferUsageFlags{});
    try {
        vk::raii::Buffer buffer(ctx.device(), info);
    } catch (const vk::SystemError&) {
        // A driver may refuse it too; the layer must still have reported it.
    }
    EXPECT_GE(ctx.validation().errors, 1u) << "the validation layer did not report invalid usage";
}
