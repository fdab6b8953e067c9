// Buffer allocation: one allocation per buffer, persistently mapped, coherent.
#include "gpu/gpu_buffer.h"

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
}

GpuBuffer::~GpuBuffer() {
    if (m_mapped && *m_memory) m_memory.unmapMemory();
}

vk::raii::BufferView GpuBuffer::makeView(const GpuContext& ctx, vk::Format format) const {
    return vk::raii::BufferView(ctx.device(),
                                vk::BufferViewCreateInfo({}, *m_buffer, format, 0, VK_WHOLE_SIZE));
}

}  // namespace vmls
