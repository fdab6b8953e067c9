// Pipeline and descriptor creation for one compute entry point, and the barrier to the host.
#include "gpu/compute_kernel.h"

#include "core/error.h"

namespace vmls {

ComputeKernel::ComputeKernel(const GpuContext& ctx, std::span<const uint32_t> spirv,
                             const std::vector<KernelBinding>& bindings,
                             const SpecializationConstants& specialization,
                             uint32_t pushConstantBytes)
    : m_ctx(ctx), m_bindings(bindings), m_pushBytes(pushConstantBytes) {
    std::vector<vk::DescriptorSetLayoutBinding> layoutBindings;
    std::vector<vk::DescriptorPoolSize> poolSizes;
    for (const auto& b : bindings) {
        layoutBindings.emplace_back(b.binding, b.type, 1, vk::ShaderStageFlagBits::eCompute);
        poolSizes.emplace_back(b.type, 1);
    }
    m_setLayout = vk::raii::DescriptorSetLayout(
        ctx.device(), vk::DescriptorSetLayoutCreateInfo({}, layoutBindings));
    vk::DescriptorSetLayout setLayout = *m_setLayout;
    vk::PushConstantRange pushRange(vk::ShaderStageFlagBits::eCompute, 0, m_pushBytes);
    vk::PipelineLayoutCreateInfo layoutInfo({}, setLayout);
    if (m_pushBytes > 0) layoutInfo.setPushConstantRanges(pushRange);
    m_pipelineLayout = vk::raii::PipelineLayout(ctx.device(), layoutInfo);
    m_module = vk::raii::ShaderModule(
        ctx.device(), vk::ShaderModuleCreateInfo({}, spirv.size_bytes(), spirv.data()));

    std::vector<vk::SpecializationMapEntry> entries;
    std::vector<uint32_t> values;
    for (const auto& [id, value] : specialization) {
        entries.emplace_back(id, uint32_t(values.size() * sizeof(uint32_t)), sizeof(uint32_t));
        values.push_back(value);
    }
    vk::SpecializationInfo specInfo(uint32_t(entries.size()), entries.data(),
                                    values.size() * sizeof(uint32_t), values.data());
    vk::PipelineShaderStageCreateInfo stage({}, vk::ShaderStageFlagBits::eCompute, *m_module,
                                            "main", &specInfo);
    m_pipeline = vk::raii::Pipeline(ctx.device(), nullptr,
                                    vk::ComputePipelineCreateInfo({}, stage, *m_pipelineLayout));

    m_pool = vk::raii::DescriptorPool(
        ctx.device(), vk::DescriptorPoolCreateInfo(
                          vk::DescriptorPoolCreateFlagBits::eFreeDescriptorSet, 1, poolSizes));
    vk::raii::DescriptorSets sets(ctx.device(), vk::DescriptorSetAllocateInfo(*m_pool, setLayout));
    m_set = std::move(sets[0]);
}

void ComputeKernel::checkBinding(uint32_t binding, vk::DescriptorType type) const {
    for (const KernelBinding& b : m_bindings)
        if (b.binding == binding) {
            if (b.type != type)
                fail("internal: binding ", binding, " of a kernel is a ", vk::to_string(b.type),
                     ", not a ", vk::to_string(type));
            return;
        }
    fail("internal: binding ", binding, " is not in the kernel's layout");
}

void ComputeKernel::bindBuffer(uint32_t binding, vk::DescriptorType type, vk::Buffer buffer) {
    checkBinding(binding, type);
    vk::DescriptorBufferInfo info(buffer, 0, VK_WHOLE_SIZE);
    vk::WriteDescriptorSet write(*m_set, binding, 0, type, {}, info);
    m_ctx.device().updateDescriptorSets(write, {});
}

void ComputeKernel::bindTexelView(uint32_t binding, vk::BufferView view) {
    checkBinding(binding, vk::DescriptorType::eUniformTexelBuffer);
    vk::WriteDescriptorSet write(*m_set, binding, 0, 1, vk::DescriptorType::eUniformTexelBuffer,
                                 nullptr, nullptr, &view);
    m_ctx.device().updateDescriptorSets(write, {});
}

void ComputeKernel::pushConstants(const vk::raii::CommandBuffer& cmd, const void* data) const {
    cmd.pushConstants<uint8_t>(
        *m_pipelineLayout, vk::ShaderStageFlagBits::eCompute, 0,
        vk::ArrayProxy<const uint8_t>(m_pushBytes, static_cast<const uint8_t*>(data)));
}

void ComputeKernel::dispatch(const vk::raii::CommandBuffer& cmd, uint32_t gx, uint32_t gy,
                             uint32_t gz) const {
    cmd.bindPipeline(vk::PipelineBindPoint::eCompute, *m_pipeline);
    cmd.bindDescriptorSets(vk::PipelineBindPoint::eCompute, *m_pipelineLayout, 0, *m_set, {});
    cmd.dispatch(gx, gy, gz);
}

void barrierToHost(const vk::raii::CommandBuffer& cmd) {
    vk::MemoryBarrier barrier(vk::AccessFlagBits::eShaderWrite, vk::AccessFlagBits::eHostRead);
    cmd.pipelineBarrier(vk::PipelineStageFlagBits::eComputeShader, vk::PipelineStageFlagBits::eHost,
                        {}, barrier, {}, {});
}

}  // namespace vmls
