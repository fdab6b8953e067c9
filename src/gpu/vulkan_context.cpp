// Instance, device selection with reasons, validation messenger and one-shot submission.
#include "gpu/vulkan_context.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "core/error.h"

namespace vmls {
namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";
constexpr uint32_t kMinApi = VK_API_VERSION_1_2;

std::string versionString(uint32_t v) {
    return cat(VK_API_VERSION_MAJOR(v), ".", VK_API_VERSION_MINOR(v), ".", VK_API_VERSION_PATCH(v));
}

std::string typeString(vk::PhysicalDeviceType t) {
    switch (t) {
        case vk::PhysicalDeviceType::eDiscreteGpu: return "discrete";
        case vk::PhysicalDeviceType::eIntegratedGpu: return "integrated";
        case vk::PhysicalDeviceType::eVirtualGpu: return "virtual";
        case vk::PhysicalDeviceType::eCpu: return "cpu";
        default: return "other";
    }
}

int typeRank(vk::PhysicalDeviceType t) {
    switch (t) {
        case vk::PhysicalDeviceType::eDiscreteGpu: return 0;
        case vk::PhysicalDeviceType::eIntegratedGpu: return 1;
        case vk::PhysicalDeviceType::eVirtualGpu: return 2;
        case vk::PhysicalDeviceType::eCpu: return 3;
        default: return 4;
    }
}

// Whether a device's queue family can present; the instance is bound in.
using PresentTest = std::function<bool(VkPhysicalDevice, uint32_t)>;

// A compute queue family; with `canPresent`, one that can also present.
std::optional<uint32_t> computeQueueFamily(const vk::raii::PhysicalDevice& pd,
                                           const PresentTest& canPresent = {}) {
    auto families = pd.getQueueFamilyProperties();
    for (uint32_t i = 0; i < families.size(); ++i) {
        if (!(families[i].queueFlags & vk::QueueFlagBits::eCompute)) continue;
        if (canPresent && !canPresent(*pd, i))
            continue;
        return i;
    }
    return std::nullopt;
}

bool hasDeviceExtension(const vk::raii::PhysicalDevice& pd, const char* name) {
    for (const auto& e : pd.enumerateDeviceExtensionProperties())
        if (std::strcmp(e.extensionName, name) == 0) return true;
    return false;
}

// The verdict on one device; empty string = suitable.
std::string rejectionReason(const vk::raii::PhysicalDevice& pd, const PresentTest& canPresent = {}) {
    auto props = pd.getProperties();
    if (props.apiVersion < kMinApi)
        return cat("supports Vulkan ", versionString(props.apiVersion), ", vmls needs 1.2");
    if (!computeQueueFamily(pd)) return "has no compute queue";
    if (canPresent) {
        if (!hasDeviceExtension(pd, VK_KHR_SWAPCHAIN_EXTENSION_NAME))
            return "lacks VK_KHR_swapchain, so it cannot show a window";
        if (!computeQueueFamily(pd, canPresent))
            return "has no compute queue family that can present to this display";
    }
    if (props.limits.maxTexelBufferElements < (1u << 20))
        return cat("maxTexelBufferElements = ", props.limits.maxTexelBufferElements,
                   " is below 2^20");
    return {};
}

vk::raii::Instance makeInstance(const vk::raii::Context& context, bool validation,
                                const std::vector<std::string>& required = {}) {
    vk::ApplicationInfo app("vmls", 1, "vmls", 1, VK_API_VERSION_1_2);
    std::vector<const char*> layers, extensions;
    for (const auto& e : required) extensions.push_back(e.c_str());
    if (validation) {
        bool found = false;
        for (const auto& l : context.enumerateInstanceLayerProperties())
            if (std::strcmp(l.layerName, kValidationLayer) == 0) found = true;
        if (!found)
            fail("validation was requested but ", kValidationLayer,
                 " is not installed (Debian: apt-get install vulkan-validationlayers)");
        layers.push_back(kValidationLayer);
        extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    }
    vk::InstanceCreateInfo info({}, &app, layers, extensions);
    return vk::raii::Instance(context, info);
}

VKAPI_ATTR VkBool32 VKAPI_CALL onValidationMessage(
    VkDebugUtilsMessageSeverityFlagBitsEXT severity, VkDebugUtilsMessageTypeFlagsEXT,
    const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
    auto* counter = static_cast<ValidationCounter*>(user);
    if (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT)
        counter->errors++;
    else
        counter->warnings++;
    std::fprintf(stderr, "vulkan validation: %s\n", data->pMessage);
    return VK_FALSE;
}

}  // namespace

std::vector<DeviceInfo> GpuContext::enumerateDevices() {
    vk::raii::Context context;
    vk::raii::Instance instance = makeInstance(context, false);
    std::vector<DeviceInfo> out;
    vk::raii::PhysicalDevices devices(instance);
    for (uint32_t i = 0; i < devices.size(); ++i) {
        auto props = devices[i].getProperties();
        DeviceInfo d;
        d.index = i;
        d.name = props.deviceName.data();
        d.type = typeString(props.deviceType);
        d.apiVersion = versionString(props.apiVersion);
        d.reason = rejectionReason(devices[i]);
        d.suitable = d.reason.empty();
        out.push_back(d);
    }
    return out;
}

GpuContext::GpuContext(const GpuOptions& options)
    : m_validation(std::make_unique<ValidationCounter>()) {
    const char* env = std::getenv("VMLS_VALIDATION");
    m_validationEnabled = options.validation || (env && env[0] == '1');
    m_instance = makeInstance(m_context, m_validationEnabled, options.instanceExtensions);
    PresentTest canPresent;
    if (options.canPresent) {
        VkInstance instance = *m_instance;
        canPresent = [instance, test = options.canPresent](VkPhysicalDevice pd, uint32_t family) {
            return test(instance, pd, family);
        };
    }
    if (m_validationEnabled) {
        using S = vk::DebugUtilsMessageSeverityFlagBitsEXT;
        using T = vk::DebugUtilsMessageTypeFlagBitsEXT;
        vk::DebugUtilsMessengerCreateInfoEXT info(
            {}, S::eWarning | S::eError, T::eGeneral | T::eValidation | T::ePerformance,
            &onValidationMessage, m_validation.get());
        m_messenger = vk::raii::DebugUtilsMessengerEXT(m_instance, info);
    }

    vk::raii::PhysicalDevices devices(m_instance);
    if (devices.empty())
        fail("no Vulkan device found; install a driver (Debian: apt-get install mesa-vulkan-drivers "
             "for the lavapipe software device)");
    int chosen = -1;
    if (options.device >= 0) {
        if (size_t(options.device) >= devices.size())
            fail("--device ", options.device, " does not exist: there are ", devices.size(),
                 " devices (see 'vmls devices')");
        std::string reason = rejectionReason(devices[size_t(options.device)], canPresent);
        if (!reason.empty()) fail("--device ", options.device, " cannot be used: it ", reason);
        chosen = options.device;
    } else {
        std::string reasons;
        for (size_t i = 0; i < devices.size(); ++i) {
            std::string reason = rejectionReason(devices[i], canPresent);
            if (!reason.empty()) {
                reasons += cat("\n  device ", i, " (", devices[i].getProperties().deviceName.data(),
                               ") ", reason);
                continue;
            }
            if (chosen < 0 || typeRank(devices[i].getProperties().deviceType) <
                                  typeRank(devices[size_t(chosen)].getProperties().deviceType))
                chosen = int(i);
        }
        if (chosen < 0) fail("no suitable Vulkan device:", reasons);
    }
    m_physicalDevice = std::move(devices[size_t(chosen)]);
    auto props = m_physicalDevice.getProperties();
    m_deviceName = props.deviceName.data();
    m_limits = props.limits;
    m_queueFamily = *computeQueueFamily(m_physicalDevice, canPresent);
    auto family = m_physicalDevice.getQueueFamilyProperties()[m_queueFamily];
    m_timestampPeriodNs = family.timestampValidBits > 0 ? double(props.limits.timestampPeriod) : 0.0;

    float priority = 1.0f;
    vk::DeviceQueueCreateInfo queueInfo({}, m_queueFamily, 1, &priority);
    std::vector<const char*> deviceExtensions;
    if (canPresent) deviceExtensions.push_back(VK_KHR_SWAPCHAIN_EXTENSION_NAME);
    vk::DeviceCreateInfo deviceInfo({}, queueInfo, {}, deviceExtensions);
    m_device = vk::raii::Device(m_physicalDevice, deviceInfo);
    m_queue = vk::raii::Queue(m_device, m_queueFamily, 0);
    m_commandPool = vk::raii::CommandPool(
        m_device, vk::CommandPoolCreateInfo(vk::CommandPoolCreateFlagBits::eResetCommandBuffer,
                                            m_queueFamily));
}

GpuContext::~GpuContext() {
    if (*m_device) m_device.waitIdle();
}

uint32_t GpuContext::memoryType(uint32_t typeBits, vk::MemoryPropertyFlags required,
                                vk::MemoryPropertyFlags preferred) const {
    auto mem = m_physicalDevice.getMemoryProperties();
    int fallback = -1;
    for (uint32_t i = 0; i < mem.memoryTypeCount; ++i) {
        if (!(typeBits & (1u << i))) continue;
        auto flags = mem.memoryTypes[i].propertyFlags;
        if ((flags & required) != required) continue;
        if ((flags & preferred) == preferred) return i;
        if (fallback < 0) fallback = int(i);
    }
    if (fallback < 0) fail("the Vulkan device has no host-visible memory type for vmls buffers");
    return uint32_t(fallback);
}

void GpuContext::submitAndWait(
    const std::function<void(const vk::raii::CommandBuffer&)>& record) const {
    vk::raii::CommandBuffers cmds(
        m_device, vk::CommandBufferAllocateInfo(*m_commandPool, vk::CommandBufferLevel::ePrimary, 1));
    const vk::raii::CommandBuffer& cmd = cmds[0];
    cmd.begin(vk::CommandBufferBeginInfo(vk::CommandBufferUsageFlagBits::eOneTimeSubmit));
    record(cmd);
    cmd.end();
    vk::raii::Fence fence(m_device, vk::FenceCreateInfo());
    vk::CommandBuffer raw = *cmd;
    m_queue.submit(vk::SubmitInfo({}, {}, raw), *fence);
    auto result = m_device.waitForFences(*fence, VK_TRUE, UINT64_MAX);
    if (result != vk::Result::eSuccess) fail("waiting for the Vulkan device failed: ", vk::to_string(result));
}

void GpuContext::countDeviceBytes(int64_t bytes) const {
    const uint64_t now = m_deviceBytes += uint64_t(bytes);
    uint64_t peak = m_peakDeviceBytes;
    while (now > peak && !m_peakDeviceBytes.compare_exchange_weak(peak, now)) {
    }
}

}  // namespace vmls
