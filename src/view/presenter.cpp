// Swapchain creation and recreation, the staging upload and the blit to the window.
#include "view/presenter.h"

#include <algorithm>
#include <array>
#include <cmath>

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>

#include <imgui.h>
#include <backends/imgui_impl_vulkan.h>

#include "core/error.h"

namespace vmls {
namespace {

// The window's framebuffer size in pixels (0 x 0 while minimized).
vk::Extent2D framebufferExtent(GLFWwindow* window) {
    int w = 0, h = 0;
    glfwGetFramebufferSize(window, &w, &h);
    return vk::Extent2D(uint32_t(std::max(w, 0)), uint32_t(std::max(h, 0)));
}

// A 2D image of `size` in device-local memory.
void makeImage(const GpuContext& ctx, vk::Extent2D size, vk::Format format, vk::ImageUsageFlags usage,
               vk::raii::Image& image, vk::raii::DeviceMemory& memory) {
    image = vk::raii::Image(
        ctx.device(), vk::ImageCreateInfo({}, vk::ImageType::e2D, format,
                                          vk::Extent3D(size.width, size.height, 1), 1, 1,
                                          vk::SampleCountFlagBits::e1, vk::ImageTiling::eOptimal, usage));
    auto req = image.getMemoryRequirements();
    uint32_t type = ctx.memoryType(req.memoryTypeBits, {}, vk::MemoryPropertyFlagBits::eDeviceLocal);
    memory = vk::raii::DeviceMemory(ctx.device(), vk::MemoryAllocateInfo(req.size, type));
    image.bindMemory(*memory, 0);
}

void barrier(const vk::raii::CommandBuffer& cmd, vk::Image image, vk::ImageLayout from,
             vk::ImageLayout to, vk::AccessFlags srcAccess, vk::AccessFlags dstAccess,
             vk::PipelineStageFlags srcStage, vk::PipelineStageFlags dstStage) {
    vk::ImageMemoryBarrier b(srcAccess, dstAccess, from, to, VK_QUEUE_FAMILY_IGNORED,
                             VK_QUEUE_FAMILY_IGNORED, image,
                             vk::ImageSubresourceRange(vk::ImageAspectFlagBits::eColor, 0, 1, 0, 1));
    cmd.pipelineBarrier(srcStage, dstStage, {}, {}, {}, b);
}

}  // namespace

void checkUi(VkResult r) {
    if (r < 0) fail("the panel's Vulkan backend (Dear ImGui) failed: ", vk::to_string(vk::Result(r)));
}

Presenter::Presenter(const GpuContext& ctx, GLFWwindow* window, bool ui)
    : m_ctx(ctx), m_window(window), m_ui(ui) {
    VkSurfaceKHR raw = VK_NULL_HANDLE;
    VkResult r = glfwCreateWindowSurface(*ctx.instance(), window, nullptr, &raw);
    if (r != VK_SUCCESS)
        fail("cannot create a Vulkan surface for the window (", vk::to_string(vk::Result(r)),
             "); use 'vmls render SCENE' to render to a file instead");
    m_surface = vk::raii::SurfaceKHR(ctx.instance(), raw);
    if (!ctx.physicalDevice().getSurfaceSupportKHR(ctx.queueFamily(), *m_surface))
        fail("the Vulkan device ", ctx.deviceName(),
             " cannot present to this window; use 'vmls render SCENE' to render to a file instead");

    // Prefer a UNORM target and encode sRGB on the CPU (as the PNG preview does); an sRGB target
    // encodes by itself, so it gets linear values.
    auto formats = ctx.physicalDevice().getSurfaceFormatsKHR(*m_surface);
    if (formats.empty()) fail("the window's Vulkan surface offers no formats");
    m_format = formats[0];
    for (const auto& f : formats)
        if (f.format == vk::Format::eB8G8R8A8Unorm || f.format == vk::Format::eR8G8B8A8Unorm) {
            m_format = f;
            break;
        }
    m_srgbTarget = m_format.format == vk::Format::eB8G8R8A8Srgb ||
                   m_format.format == vk::Format::eR8G8B8A8Srgb;
    auto features = ctx.physicalDevice().getFormatProperties(m_format.format).optimalTilingFeatures;
    if (!(features & vk::FormatFeatureFlagBits::eBlitDst))
        fail("the window's surface format ", vk::to_string(m_format.format),
             " cannot be a blit target on ", ctx.deviceName());

    m_acquired = vk::raii::Semaphore(ctx.device(), vk::SemaphoreCreateInfo());
    m_frameDone = vk::raii::Fence(ctx.device(), vk::FenceCreateInfo(vk::FenceCreateFlagBits::eSignaled));
    m_pool = vk::raii::CommandPool(
        ctx.device(), vk::CommandPoolCreateInfo(vk::CommandPoolCreateFlagBits::eResetCommandBuffer,
                                                ctx.queueFamily()));
    vk::raii::CommandBuffers cmds(
        ctx.device(), vk::CommandBufferAllocateInfo(*m_pool, vk::CommandBufferLevel::ePrimary, 1));
    m_cmd = std::move(cmds[0]);

    // The panel's pass: loads the scaled image, draws over it, leaves it to be copied out.
    vk::AttachmentDescription color({}, m_compositeFormat, vk::SampleCountFlagBits::e1,
                                    vk::AttachmentLoadOp::eLoad, vk::AttachmentStoreOp::eStore,
                                    vk::AttachmentLoadOp::eDontCare, vk::AttachmentStoreOp::eDontCare,
                                    vk::ImageLayout::eTransferDstOptimal,
                                    vk::ImageLayout::eTransferSrcOptimal);
    vk::AttachmentReference ref(0, vk::ImageLayout::eColorAttachmentOptimal);
    vk::SubpassDescription subpass({}, vk::PipelineBindPoint::eGraphics, {}, ref);
    using S = vk::PipelineStageFlagBits;
    using A = vk::AccessFlagBits;
    std::array<vk::SubpassDependency, 2> deps = {
        vk::SubpassDependency(VK_SUBPASS_EXTERNAL, 0, S::eTransfer, S::eColorAttachmentOutput,
                              A::eTransferWrite, A::eColorAttachmentRead | A::eColorAttachmentWrite),
        vk::SubpassDependency(0, VK_SUBPASS_EXTERNAL, S::eColorAttachmentOutput, S::eTransfer,
                              A::eColorAttachmentWrite, A::eTransferRead)};
    m_renderPass = vk::raii::RenderPass(ctx.device(), vk::RenderPassCreateInfo({}, color, subpass, deps));
    recreateSwapchain();
    if (m_ui) initUi();
}

void Presenter::initUi() {
    vk::DescriptorPoolSize size(vk::DescriptorType::eCombinedImageSampler, 4);
    m_uiPool = vk::raii::DescriptorPool(
        m_ctx.device(),
        vk::DescriptorPoolCreateInfo(vk::DescriptorPoolCreateFlagBits::eFreeDescriptorSet, 4, size));
    ImGui_ImplVulkan_InitInfo info{};
    info.Instance = *m_ctx.instance();
    info.PhysicalDevice = *m_ctx.physicalDevice();
    info.Device = *m_ctx.device();
    info.QueueFamily = m_ctx.queueFamily();
    info.Queue = *m_ctx.queue();
    info.DescriptorPool = *m_uiPool;
    info.Subpass = 0;
    info.MinImageCount = 2;
    info.ImageCount = uint32_t(std::max<size_t>(2, m_images.size()));
    info.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
    info.CheckVkResultFn = checkUi;
    if (!ImGui_ImplVulkan_Init(&info, *m_renderPass)) fail("the panel's Vulkan backend (Dear ImGui) failed to start");
    // The font atlas, uploaded once.
    m_cmd.reset();
    m_cmd.begin(vk::CommandBufferBeginInfo(vk::CommandBufferUsageFlagBits::eOneTimeSubmit));
    ImGui_ImplVulkan_CreateFontsTexture(*m_cmd);
    m_cmd.end();
    vk::CommandBuffer raw = *m_cmd;
    m_ctx.device().resetFences(*m_frameDone);
    m_ctx.queue().submit(vk::SubmitInfo({}, {}, raw), *m_frameDone);
    auto waited = m_ctx.device().waitForFences(*m_frameDone, VK_TRUE, UINT64_MAX);
    if (waited != vk::Result::eSuccess) fail("uploading the panel's font failed");
    ImGui_ImplVulkan_DestroyFontUploadObjects();
}

Presenter::~Presenter() {
    if (*m_ctx.device()) m_ctx.device().waitIdle();
    if (m_ui) ImGui_ImplVulkan_Shutdown();
}

void Presenter::recreateSwapchain() {
    m_ctx.device().waitIdle();
    vk::Extent2D size = framebufferExtent(m_window);
    while (size.width == 0 || size.height == 0) {  // minimized: wait until it has a size again
        glfwWaitEvents();
        if (glfwWindowShouldClose(m_window)) return;
        size = framebufferExtent(m_window);
    }
    auto caps = m_ctx.physicalDevice().getSurfaceCapabilitiesKHR(*m_surface);
    if (caps.currentExtent.width != UINT32_MAX) {
        size = caps.currentExtent;
    } else {
        size.width = std::clamp(size.width, caps.minImageExtent.width, caps.maxImageExtent.width);
        size.height = std::clamp(size.height, caps.minImageExtent.height, caps.maxImageExtent.height);
    }
    if (!(caps.supportedUsageFlags & vk::ImageUsageFlagBits::eTransferDst))
        fail("the window's swapchain images cannot be transfer targets on ", m_ctx.deviceName());
    // Mailbox where offered: a frame never waits for the display's refresh (FIFO, always there,
    // otherwise).
    vk::PresentModeKHR mode = vk::PresentModeKHR::eFifo;
    for (auto m : m_ctx.physicalDevice().getSurfacePresentModesKHR(*m_surface))
        if (m == vk::PresentModeKHR::eMailbox) mode = m;
    uint32_t count = caps.minImageCount + 1;
    if (caps.maxImageCount > 0) count = std::min(count, caps.maxImageCount);
    vk::SwapchainCreateInfoKHR info(
        {}, *m_surface, count, m_format.format, m_format.colorSpace, size, 1,
        vk::ImageUsageFlagBits::eTransferDst, vk::SharingMode::eExclusive, {},
        caps.currentTransform, vk::CompositeAlphaFlagBitsKHR::eOpaque, mode,
        VK_TRUE, *m_swapchain);
    if (!(caps.supportedCompositeAlpha & vk::CompositeAlphaFlagBitsKHR::eOpaque))
        info.compositeAlpha = vk::CompositeAlphaFlagBitsKHR::eInherit;
    vk::raii::SwapchainKHR next(m_ctx.device(), info);
    m_swapchain = std::move(next);
    m_extent = size;
    m_images = m_swapchain.getImages();
    m_renderDone.clear();
    for (size_t i = 0; i < m_images.size(); ++i)
        m_renderDone.emplace_back(m_ctx.device(), vk::SemaphoreCreateInfo());

    m_framebuffer = nullptr;
    m_compositeView = nullptr;
    m_composite = nullptr;
    m_compositeMemory = nullptr;
    makeImage(m_ctx, size, m_compositeFormat,
              vk::ImageUsageFlagBits::eTransferDst | vk::ImageUsageFlagBits::eTransferSrc |
                  vk::ImageUsageFlagBits::eColorAttachment,
              m_composite, m_compositeMemory);
    m_compositeView = vk::raii::ImageView(
        m_ctx.device(),
        vk::ImageViewCreateInfo({}, *m_composite, vk::ImageViewType::e2D, m_compositeFormat, {},
                                vk::ImageSubresourceRange(vk::ImageAspectFlagBits::eColor, 0, 1, 0, 1)));
    vk::ImageView view = *m_compositeView;
    m_framebuffer = vk::raii::Framebuffer(
        m_ctx.device(), vk::FramebufferCreateInfo({}, *m_renderPass, view, size.width, size.height, 1));
}

// Grows only: a smaller image (a preview) uses the top-left corner, so that a change of the
// preview's size neither waits for the device nor allocates.
void Presenter::prepareSource(uint32_t width, uint32_t height) {
    if (width <= m_sourceWidth && height <= m_sourceHeight) return;
    width = std::max(width, m_sourceWidth);
    height = std::max(height, m_sourceHeight);
    m_ctx.device().waitIdle();
    m_staging = std::make_unique<GpuBuffer>(m_ctx, vk::DeviceSize(width) * height * 4,
                                            vk::BufferUsageFlagBits::eTransferSrc);
    makeImage(m_ctx, vk::Extent2D(width, height), vk::Format::eR8G8B8A8Unorm,
              vk::ImageUsageFlagBits::eTransferDst | vk::ImageUsageFlagBits::eTransferSrc, m_source,
              m_sourceMemory);
    m_sourceWidth = width;
    m_sourceHeight = height;
}

void Presenter::present(const Image& image, ImDrawData* ui, std::vector<uint8_t>* capture) {
    if (glfwWindowShouldClose(m_window)) return;
    vk::Extent2D size = framebufferExtent(m_window);
    if (size != m_extent) recreateSwapchain();

    auto waited = m_ctx.device().waitForFences(*m_frameDone, VK_TRUE, UINT64_MAX);
    if (waited != vk::Result::eSuccess) fail("waiting for the previous frame failed");
    uint32_t index = 0;
    try {
        auto [result, i] = m_swapchain.acquireNextImage(UINT64_MAX, *m_acquired);
        index = i;
        (void)result;  // suboptimal still presents; the size check above recreates
    } catch (const vk::OutOfDateKHRError&) {
        recreateSwapchain();
        return;
    }
    m_ctx.device().resetFences(*m_frameDone);

    prepareSource(image.width, image.height);
    // sRGB-encoded as the PNG preview is, unless the swapchain encodes by itself.
    auto* dst = static_cast<uint8_t*>(m_staging->mapped());
    for (size_t i = 0; i < image.pixels.size(); ++i) {
        const vec4& p = image.pixels[i];
        dst[4 * i + 0] = toByte(p.x, !m_srgbTarget);
        dst[4 * i + 1] = toByte(p.y, !m_srgbTarget);
        dst[4 * i + 2] = toByte(p.z, !m_srgbTarget);
        dst[4 * i + 3] = 255;  // premultiplied over black: opaque
    }

    using A = vk::AccessFlagBits;
    using L = vk::ImageLayout;
    using S = vk::PipelineStageFlagBits;
    vk::Image target = m_images[index];
    const vk::raii::CommandBuffer& cmd = m_cmd;
    cmd.reset();
    cmd.begin(vk::CommandBufferBeginInfo(vk::CommandBufferUsageFlagBits::eOneTimeSubmit));
    barrier(cmd, *m_source, L::eUndefined, L::eTransferDstOptimal, {}, A::eTransferWrite,
            S::eTopOfPipe, S::eTransfer);
    vk::ImageSubresourceLayers layers(vk::ImageAspectFlagBits::eColor, 0, 0, 1);
    vk::BufferImageCopy copy(0, 0, 0, layers, {0, 0, 0}, vk::Extent3D(image.width, image.height, 1));
    cmd.copyBufferToImage(m_staging->buffer(), *m_source, L::eTransferDstOptimal, copy);
    barrier(cmd, *m_source, L::eTransferDstOptimal, L::eTransferSrcOptimal, A::eTransferWrite,
            A::eTransferRead, S::eTransfer, S::eTransfer);
    // The image scaled to the window (nearest keeps a reduced-resolution preview's pixels square
    // and an equal-size copy exact), the panel over it, then to the swapchain image.
    vk::Image composite = *m_composite;
    barrier(cmd, composite, L::eUndefined, L::eTransferDstOptimal, {}, A::eTransferWrite,
            S::eTransfer, S::eTransfer);
    auto whole = [](uint32_t w, uint32_t h) {
        return std::array<vk::Offset3D, 2>{vk::Offset3D(0, 0, 0),
                                           vk::Offset3D(int32_t(w), int32_t(h), 1)};
    };
    cmd.blitImage(*m_source, L::eTransferSrcOptimal, composite, L::eTransferDstOptimal,
                  vk::ImageBlit(layers, whole(image.width, image.height), layers,
                                whole(m_extent.width, m_extent.height)),
                  vk::Filter::eNearest);
    if (ui && m_ui) {
        cmd.beginRenderPass(vk::RenderPassBeginInfo(*m_renderPass, *m_framebuffer,
                                                    vk::Rect2D({0, 0}, m_extent)),
                            vk::SubpassContents::eInline);
        ImGui_ImplVulkan_RenderDrawData(ui, *cmd);
        cmd.endRenderPass();  // leaves the composite in transfer-source layout
    } else {
        barrier(cmd, composite, L::eTransferDstOptimal, L::eTransferSrcOptimal, A::eTransferWrite,
                A::eTransferRead, S::eTransfer, S::eTransfer);
    }
    barrier(cmd, target, L::eUndefined, L::eTransferDstOptimal, {}, A::eTransferWrite, S::eTransfer,
            S::eTransfer);
    cmd.blitImage(composite, L::eTransferSrcOptimal, target, L::eTransferDstOptimal,
                  vk::ImageBlit(layers, whole(m_extent.width, m_extent.height), layers,
                                whole(m_extent.width, m_extent.height)),
                  vk::Filter::eNearest);
    barrier(cmd, target, L::eTransferDstOptimal, L::ePresentSrcKHR, A::eTransferWrite, {},
            S::eTransfer, S::eBottomOfPipe);
    if (capture) {
        const vk::DeviceSize bytes = vk::DeviceSize(m_extent.width) * m_extent.height * 4;
        if (!m_capture || m_capture->size() < bytes)
            m_capture = std::make_unique<GpuBuffer>(m_ctx, bytes, vk::BufferUsageFlagBits::eTransferDst);
        cmd.copyImageToBuffer(composite, L::eTransferSrcOptimal, m_capture->buffer(),
                              vk::BufferImageCopy(0, 0, 0, layers, {0, 0, 0},
                                                  vk::Extent3D(m_extent.width, m_extent.height, 1)));
        vk::BufferMemoryBarrier toHost(A::eTransferWrite, A::eHostRead, VK_QUEUE_FAMILY_IGNORED,
                                       VK_QUEUE_FAMILY_IGNORED, m_capture->buffer(), 0, bytes);
        cmd.pipelineBarrier(S::eTransfer, S::eHost, {}, {}, toHost, {});
    }
    cmd.end();

    vk::PipelineStageFlags waitStage = S::eTransfer;
    vk::CommandBuffer raw = *cmd;
    vk::Semaphore acquired = *m_acquired;
    vk::Semaphore done = *m_renderDone[index];
    m_ctx.queue().submit(vk::SubmitInfo(acquired, waitStage, raw, done), *m_frameDone);
    vk::SwapchainKHR swapchain = *m_swapchain;
    if (capture) {
        auto waited2 = m_ctx.device().waitForFences(*m_frameDone, VK_TRUE, UINT64_MAX);
        if (waited2 != vk::Result::eSuccess) fail("waiting for the captured frame failed");
        const size_t bytes = size_t(m_extent.width) * m_extent.height * 4;
        const auto* src = static_cast<const uint8_t*>(m_capture->mapped());
        capture->assign(src, src + bytes);
        if (m_srgbTarget)  // the composite holds linear values then: encode as the window does
            for (size_t i = 0; i < bytes; ++i)
                if (i % 4 != 3) (*capture)[i] = toByte(float((*capture)[i]) / 255.0f);
    }
    try {
        auto result = m_ctx.queue().presentKHR(vk::PresentInfoKHR(done, swapchain, index));
        if (result == vk::Result::eSuboptimalKHR) recreateSwapchain();
    } catch (const vk::OutOfDateKHRError&) {
        recreateSwapchain();
    }
}

}  // namespace vmls
