// Host-visible Vulkan buffers (device-local where the device offers it) with optional texel views.
#pragma once

#include <cstring>
#include <span>
#include <vector>

#include "gpu/vulkan_context.h"

namespace vmls {

class GpuBuffer {
public:
    /// A buffer of `bytes` for `usage`, persistently mapped.
    GpuBuffer(const GpuContext& ctx, vk::DeviceSize bytes, vk::BufferUsageFlags usage);
    GpuBuffer(GpuBuffer&& other) noexcept;
    GpuBuffer& operator=(GpuBuffer&&) = delete;
    ~GpuBuffer();

    template <class T>
    void upload(std::span<const T> data, vk::DeviceSize offset = 0) {
        std::memcpy(static_cast<char*>(m_mapped) + offset, data.data(), data.size_bytes());
    }
    template <class T>
    std::vector<T> download(size_t count) const {
        std::vector<T> out(count);
        std::memcpy(out.data(), m_mapped, count * sizeof(T));
        return out;
    }
    void fill(int byte) { std::memset(m_mapped, byte, size_t(m_size)); }

    vk::Buffer buffer() const { return *m_buffer; }
    vk::DeviceSize size() const { return m_size; }
    void* mapped() const { return m_mapped; }

    /// A texel view of the whole buffer (uniform texel buffer usage needed).
    vk::raii::BufferView makeView(const GpuContext& ctx, vk::Format format) const;

private:
    vk::raii::Buffer m_buffer{nullptr};
    vk::raii::DeviceMemory m_memory{nullptr};
    vk::DeviceSize m_size = 0;
    void* m_mapped = nullptr;
    const GpuContext* m_ctx = nullptr;  // counts the allocation (GpuContext::deviceBytes)
    vk::DeviceSize m_allocated = 0;
};

}  // namespace vmls
