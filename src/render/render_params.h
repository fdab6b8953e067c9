// The RenderParams buffer of a dispatch, where shaders/lib/bindings.glsl reads it: a uniform
// buffer at VMLS_BINDING_PARAMS and the same buffer again, for the camera, as a storage buffer at
// VMLS_BINDING_VIEW (why: RenderParams in shaders/shared/raycast_layout.h).
#pragma once

#include <span>

#include "gpu/compute_kernel.h"
#include "gpu/gpu_buffer.h"
#include "shared/raycast_layout.h"

namespace vmls {

/// A buffer holding `params`, usable at both bindings.
inline GpuBuffer paramsBuffer(const GpuContext& ctx, const shared::RenderParams& params) {
    GpuBuffer buffer(ctx, sizeof(params),
                     vk::BufferUsageFlagBits::eUniformBuffer |
                         vk::BufferUsageFlagBits::eStorageBuffer);
    buffer.upload(std::span<const shared::RenderParams>(&params, 1));
    return buffer;
}

/// Binds `buffer` (paramsBuffer) at both bindings of `kernel`.
inline void bindParams(ComputeKernel& kernel, const GpuBuffer& buffer) {
    kernel.bindBuffer(VMLS_BINDING_PARAMS, vk::DescriptorType::eUniformBuffer, buffer.buffer());
    kernel.bindBuffer(VMLS_BINDING_VIEW, vk::DescriptorType::eStorageBuffer, buffer.buffer());
}

}  // namespace vmls
