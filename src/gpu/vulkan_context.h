// Vulkan compute context: instance (with the validation layer on request), the chosen physical
// device, a compute queue and a command pool; headless unless a window asks for presentation.
// Knows nothing of volumes or MLS.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <vulkan/vulkan_raii.hpp>

namespace vmls {

struct GpuOptions {
    int device = -1;          // index into enumerateDevices(); -1 = best suitable
    bool validation = false;  // enable VK_LAYER_KHRONOS_validation and count its messages
    /// Presentation (vmls view): instance extensions the window system needs, e.g. from
    /// glfwGetRequiredInstanceExtensions. Empty = headless.
    std::vector<std::string> instanceExtensions;
    /// Presentation: whether queue family `family` of a device can present to the window; when
    /// set, the device gets VK_KHR_swapchain and a queue family that computes and presents.
    std::function<bool(VkInstance, VkPhysicalDevice, uint32_t family)> canPresent;
};

/// A physical device and whether vmls can use it (reason says why not).
struct DeviceInfo {
    uint32_t index = 0;
    std::string name;
    std::string type;  // "discrete", "integrated", "cpu", ...
    std::string apiVersion;
    bool suitable = false;
    std::string reason;  // empty when suitable
};

/// Counts validation-layer messages; a test fails on any.
struct ValidationCounter {
    std::atomic<uint32_t> errors{0};
    std::atomic<uint32_t> warnings{0};
};

class GpuContext {
public:
    explicit GpuContext(const GpuOptions& options);
    ~GpuContext();

    /// All physical devices with the verdict for each (creates a throwaway instance).
    static std::vector<DeviceInfo> enumerateDevices();

    const vk::raii::Instance& instance() const { return m_instance; }
    const vk::raii::Device& device() const { return m_device; }
    const vk::raii::PhysicalDevice& physicalDevice() const { return m_physicalDevice; }
    const vk::raii::Queue& queue() const { return m_queue; }
    uint32_t queueFamily() const { return m_queueFamily; }
    const std::string& deviceName() const { return m_deviceName; }
    /// Nanoseconds per timestamp tick; 0 if the queue has no timestamps.
    double timestampPeriodNs() const { return m_timestampPeriodNs; }
    const vk::PhysicalDeviceLimits& limits() const { return m_limits; }
    const ValidationCounter& validation() const { return *m_validation; }
    /// Device memory held by GpuBuffers now and at most since the context was made (bytes).
    uint64_t deviceBytes() const { return m_deviceBytes; }
    uint64_t peakDeviceBytes() const { return m_peakDeviceBytes; }
    /// GpuBuffer's accounting of its allocations (`bytes` < 0: freed).
    void countDeviceBytes(int64_t bytes) const;
    bool validationEnabled() const { return m_validationEnabled; }

    /// Memory type index with all `required` flags, preferring also `preferred`; throws if none.
    uint32_t memoryType(uint32_t typeBits, vk::MemoryPropertyFlags required,
                        vk::MemoryPropertyFlags preferred) const;

    /// Records commands into a one-time command buffer, submits it and waits for completion.
    void submitAndWait(const std::function<void(const vk::raii::CommandBuffer&)>& record) const;

private:
    mutable std::atomic<uint64_t> m_deviceBytes{0}, m_peakDeviceBytes{0};
    vk::raii::Context m_context;
    vk::raii::Instance m_instance{nullptr};
    vk::raii::DebugUtilsMessengerEXT m_messenger{nullptr};
    vk::raii::PhysicalDevice m_physicalDevice{nullptr};
    vk::raii::Device m_device{nullptr};
    vk::raii::Queue m_queue{nullptr};
    vk::raii::CommandPool m_commandPool{nullptr};
    uint32_t m_queueFamily = 0;
    std::string m_deviceName;
    double m_timestampPeriodNs = 0.0;
    vk::PhysicalDeviceLimits m_limits{};
    std::unique_ptr<ValidationCounter> m_validation;
    bool m_validationEnabled = false;
};

}  // namespace vmls
