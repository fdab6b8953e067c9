// Buffer allocation: one allocation per buffer, persistently mapped, coherent.
#include "gpu/gpu_buffer.h"

#include <utility>

#include "core/error.h"

namespace vmls {

GpuBuffer::GpuBuffer(const GpuContext& ctx, vk::DeviceSize bytes, vk::BufferUsageFlags usage)
    : m_size(bytes) {
    if (bytes == 0) m_size = 16;
    m_buffer = vk::raii::Buffer(ctx.device(), vk::BufferCreateInfo({}, m_size, usage));
    auto req = m_buffer.getMemoryRequirements();
    using M = vk::MemoryPropertyFlagBits;
    uint32_t type = ctx.memoryType(req.memoryTypeBits, M::eHostVisible | M::eHostCoherent,
                                   M::eDeviceLocal);
    m_memory = vk::raii::DeviceMemory(ctx.device(), vk::MemoryAllocateInfo(req.size, type));
    m_buffer.bindMemory(*m_memory, 0);
    m_mapped = m_memory.mapMemory(0, m_size);
    m_ctx = &ctx;
    m_allocated = req.size;
    ctx.countDeviceBytes(int64_t(m_allocated));
}

GpuBuffer::GpuBuffer(GpuBuffer&& other) noexcept
    : m_buffer(std::move(other.m_buffer)),
      m_memory(std::move(other.m_memory)),
      m_size(other.m_size),
      m_mapped(std::exchange(other.m_mapped, nullptr)),
      m_ctx(std::exchange(other.m_ctx, nullptr)),
      m_allocated(std::exchange(other.m_allocated, 0)) {}

GpuBuffer::~GpuBuffer() {
    if (m_mapped && *m_memory) m_memory.unmapMemory();
    if (m_ctx) m_ctx->countDeviceBytes(-int64_t(m_allocated));
}

vk::raii::BufferView GpuBuffer::makeView(const GpuContext& ctx, vk::Format format) const {
    return vk::raii::BufferView(ctx.device(),
                                vk::BufferViewCreateInfo({}, *m_buffer, format, 0, VK_WHOLE_SIZE));
}

}  // namespace vmls
