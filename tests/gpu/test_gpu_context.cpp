// The Vulkan context: device listing, and that the validation counter the GPU tests rely on really
// counts (a test that fails on validation messages is only as good as this).
#include <gtest/gtest.h>

#include "gpu/compute_kernel.h"
#include "gpu/gpu_buffer.h"
#include "gpu/vulkan_context.h"
#include "shader_registry.h"
#include "shared/hull_layout.h"
#include "shared/raycast_layout.h"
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

class ComputeKernelTest : public vmls::testing::GpuTest {};

TEST_F(ComputeKernelTest, BindingOutsideTheLayoutIsAnError) {
    // Without the validation layer a write to an undeclared binding corrupts nothing visible and
    // fails nothing; the kernel refuses it (and a binding of another type) itself.
    using T = vk::DescriptorType;
    ComputeKernel kernel(ctx(), shaderSpirv(ShaderId::HullIntervals),
                         {{VMLS_BINDING_PARAMS, T::eUniformBuffer},
                          {VMLS_BINDING_VIEW, T::eStorageBuffer},
                          {VMLS_BINDING_HULL_NODES, T::eUniformTexelBuffer},
                          {VMLS_BINDING_HULL_TRIANGLES, T::eUniformTexelBuffer},
                          {VMLS_BINDING_HULL_BINS, T::eUniformTexelBuffer},
                          {VMLS_BINDING_HULL_RAYS, T::eStorageBuffer},
                          {VMLS_BINDING_HULL_OUT, T::eStorageBuffer}},
                         {{VMLS_SC_WORKGROUP_X, 8u}, {VMLS_SC_WORKGROUP_Y, 8u}},
                         sizeof(shared::HullPush));
    GpuBuffer buffer(ctx(), 256, vk::BufferUsageFlagBits::eStorageBuffer);
    EXPECT_NO_THROW(kernel.bindBuffer(VMLS_BINDING_HULL_OUT, T::eStorageBuffer, buffer.buffer()));
    EXPECT_THROW(kernel.bindBuffer(VMLS_BINDING_RAYS, T::eStorageBuffer, buffer.buffer()), Error);
    EXPECT_THROW(kernel.bindBuffer(VMLS_BINDING_PARAMS, T::eStorageBuffer, buffer.buffer()), Error);
}
