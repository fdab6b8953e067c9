// Shows float images in a GLFW window: a Vulkan surface and swapchain on the compute context's
// device, an 8-bit staging upload and a blit that scales the image to the window.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <vulkan/vulkan_raii.hpp>

#include "base/image.h"
#include "gpu/gpu_buffer.h"
#include "gpu/vulkan_context.h"

struct GLFWwindow;
struct ImDrawData;

namespace vmls {

class Presenter {
public:
    /// The context must have been made with GpuOptions::canPresent for this window's display.
    /// With `ui`, the Dear ImGui Vulkan backend is set up to draw over the image (the caller has
    /// made the ImGui context and its GLFW backend).
    Presenter(const GpuContext& ctx, GLFWwindow* window, bool ui);
    ~Presenter();

    /// Copies `image` to the next swapchain image, scaled to the window, draws `ui` over it (when
    /// given) and presents it. A resized window or an out-of-date swapchain recreates the
    /// swapchain (the frame is dropped). With `capture`, the frame as the window shows it is
    /// read back into it (8-bit sRGB RGBA, the window's size in captureWidth/Height).
    void present(const Image& image, ImDrawData* ui = nullptr, std::vector<uint8_t>* capture = nullptr);
    uint32_t captureWidth() const { return m_extent.width; }
    uint32_t captureHeight() const { return m_extent.height; }

private:
    void recreateSwapchain();
    void prepareSource(uint32_t width, uint32_t height);
    void initUi();

    const GpuContext& m_ctx;
    GLFWwindow* m_window;
    vk::raii::SurfaceKHR m_surface{nullptr};
    vk::SurfaceFormatKHR m_format{};
    bool m_srgbTarget = false;  // the swapchain encodes sRGB itself: upload linear values
    vk::raii::SwapchainKHR m_swapchain{nullptr};
    vk::Extent2D m_extent{};
    std::vector<vk::Image> m_images;
    std::vector<vk::raii::Semaphore> m_renderDone;  // one per swapchain image
    vk::raii::Semaphore m_acquired{nullptr};
    vk::raii::Fence m_frameDone{nullptr};
    vk::raii::CommandPool m_pool{nullptr};
    vk::raii::CommandBuffer m_cmd{nullptr};
    // The uploaded image in the top-left corner of one as large as any so far, blitted to the
    // swapchain image.
    std::unique_ptr<GpuBuffer> m_staging;
    vk::raii::Image m_source{nullptr};
    vk::raii::DeviceMemory m_sourceMemory{nullptr};
    uint32_t m_sourceWidth = 0, m_sourceHeight = 0;
    // The window's frame before it goes to the swapchain: the image scaled to the window, the
    // panel drawn over it (ImGui's render pass), then blitted to the swapchain image.
    vk::Format m_compositeFormat = vk::Format::eR8G8B8A8Unorm;
    vk::raii::Image m_composite{nullptr};
    vk::raii::DeviceMemory m_compositeMemory{nullptr};
    vk::raii::ImageView m_compositeView{nullptr};
    vk::raii::Framebuffer m_framebuffer{nullptr};
    vk::raii::RenderPass m_renderPass{nullptr};
    vk::raii::DescriptorPool m_uiPool{nullptr};
    bool m_ui = false;
    std::unique_ptr<GpuBuffer> m_capture;
};

}  // namespace vmls
