// A compute pipeline with its descriptor set: built from embedded SPIR-V, a binding list and
// specialization constants; buffers and texel views are bound by binding number. And the barrier
// that hands its results to the host.
#pragma once

#include <span>
#include <utility>
#include <vector>

#include "gpu/vulkan_context.h"

namespace vmls {

struct KernelBinding {
    uint32_t binding;
    vk::DescriptorType type;
};

/// Specialization constants as (constant_id, 32-bit value) pairs; a float goes as its bits.
using SpecializationConstants = std::vector<std::pair<uint32_t, uint32_t>>;

class ComputeKernel {
public:
    ComputeKernel(const GpuContext& ctx, std::span<const uint32_t> spirv,
                  const std::vector<KernelBinding>& bindings,
                  const SpecializationConstants& specialization,
                  uint32_t pushConstantBytes = 0);

    /// Bind to a binding of the layout given at construction, of its type; any other is an
    /// internal Error (without the validation layer, a write there would go unnoticed).
    void bindBuffer(uint32_t binding, vk::DescriptorType type, vk::Buffer buffer);
    void bindTexelView(uint32_t binding, vk::BufferView view);
    /// Records bind + dispatch of `groups` workgroups.
    void dispatch(const vk::raii::CommandBuffer& cmd, uint32_t gx, uint32_t gy, uint32_t gz) const;
    /// Records push constants (pushConstantBytes of them, compute stage) before a dispatch.
    void pushConstants(const vk::raii::CommandBuffer& cmd, const void* data) const;

private:
    void checkBinding(uint32_t binding, vk::DescriptorType type) const;
    const GpuContext& m_ctx;
    std::vector<KernelBinding> m_bindings;
    uint32_t m_pushBytes = 0;
    vk::raii::DescriptorSetLayout m_setLayout{nullptr};
    vk::raii::PipelineLayout m_pipelineLayout{nullptr};
    vk::raii::ShaderModule m_module{nullptr};
    vk::raii::Pipeline m_pipeline{nullptr};
    vk::raii::DescriptorPool m_pool{nullptr};
    vk::raii::DescriptorSet m_set{nullptr};
};

/// Records a barrier after the dispatches so far: their shader writes are visible to host reads
/// of mapped memory once the submission has completed.
void barrierToHost(const vk::raii::CommandBuffer& cmd);

}  // namespace vmls
