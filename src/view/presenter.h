// Shows float images in a GLFW window: a Vulkan surface and swapchain on the compute context's
// device, an 8-bit staging upload and a blit that scales the image to the window.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <vulkan/vulkan_raii.hpp>

#include "gpu/gpu_buffer.h"
#include "gpu/vulkan_context.h"
#include "io/image_io.h"

struct GLFWwindow;

namespace vmls {

/// 8-bit sRGB-encoded RGBA of a premultiplied image over black, as the PNG preview encodes it.
std::vector<uint8_t> toSrgbRgba8(const Image& image);

class Presenter {
public:
    /// The context must have been made with GpuOptions::canPresent for this window's display.
    Presenter(const GpuContext& ctx, GLFWwindow* window);
    ~Presenter();

    /// Copies `image` to the next swapchain image, scaled to the window, and presents it. A
    /// resized window or an out-of-date swapchain recreates the swapchain (the frame is dropped).
    void present(const Image& image);

private:
    void recreateSwapchain();
    void prepareSource(uint32_t width, uint32_t height);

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
    // The uploaded image at its own size, blitted to the swapchain image.
    std::unique_ptr<GpuBuffer> m_staging;
    vk::raii::Image m_source{nullptr};
    vk::raii::DeviceMemory m_sourceMemory{nullptr};
    uint32_t m_sourceWidth = 0, m_sourceHeight = 0;
};

}  // namespace vmls
