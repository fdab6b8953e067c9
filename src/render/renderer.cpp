// Uploads, pass loop with a live-ray counter, timestamps, read-back into an Image and RenderStats.
#include "render/renderer.h"

#include <cmath>

#include "core/error.h"
#include "core/progress.h"
#include "shader_registry.h"

namespace vmls {
namespace {

constexpr uint32_t kWorkgroup = 8;  // 8 x 8 rays: neighbouring rays share a subgroup of 8

vk::BufferUsageFlags texelUsage() { return vk::BufferUsageFlagBits::eUniformTexelBuffer; }

std::vector<KernelBinding> raycastBindings() {
    using T = vk::DescriptorType;
    return {{VMLS_BINDING_VOLUME, T::eUniformTexelBuffer},
            {VMLS_BINDING_TABLES, T::eUniformTexelBuffer},
            {VMLS_BINDING_PARAMS, T::eUniformBuffer},
            {VMLS_BINDING_RAYS, T::eStorageBuffer},
            {VMLS_BINDING_COUNTERS, T::eStorageBuffer}};
}

void barrierToHost(const vk::raii::CommandBuffer& cmd) {
    vk::MemoryBarrier barrier(vk::AccessFlagBits::eShaderWrite, vk::AccessFlagBits::eHostRead);
    cmd.pipelineBarrier(vk::PipelineStageFlagBits::eComputeShader, vk::PipelineStageFlagBits::eHost,
                        {}, barrier, {}, {});
}

}  // namespace

GpuGrid::GpuGrid(const GpuContext& ctx, const RegularGrid& grid)
    : m_buffer(ctx, grid.values.size() * sizeof(float), texelUsage()) {
    if (grid.values.size() > ctx.limits().maxTexelBufferElements)
        fail("the volume has ", grid.values.size(), " samples, more than the device's ",
             ctx.limits().maxTexelBufferElements, " texel-buffer elements");
    m_buffer.upload(std::span<const float>(grid.values));
    m_view = m_buffer.makeView(ctx, vk::Format::eR32Sfloat);
}

uint32_t loopTripsPerEvaluation(double support) {
    uint32_t w = uint32_t(std::floor(2.0 * support)) + 1;  // window width per axis
    return w + w * w + w * w * w + uint32_t(kClipLevels) + 4;
}

shared::RenderParams makeRenderParams(const RegularGrid& grid, const MlsGridParams& mls,
                                      const PreintTables* tables, const StandardSettings& settings,
                                      const CameraBasis& camera) {
    shared::RenderParams p{};
    Box box = grid.box();
    p.eye = vec4(vec3(camera.eye), float(grid.unit()));
    p.forward = vec4(vec3(camera.forward), float(camera.tanHalfFov));
    p.right = vec4(vec3(camera.right), float(camera.aspect));
    p.up = vec4(vec3(camera.up), 0.0f);
    p.boxLo = vec4(vec3(box.lo), 0.0f);
    p.boxHi = vec4(vec3(box.hi), 0.0f);
    p.gridOrigin = vec4(vec3(grid.origin), float(mls.support));
    p.gridInvSpacing = vec4(vec3(1.0 / grid.spacing), 0.0f);
    p.gridDims = glm::uvec4(grid.dims, 0u);
    if (tables) {
        p.tableRange = vec4(float(tables->range.x), float(tables->range.y), float(settings.step),
                            float(settings.opacityCutoff));
        p.tableInfo = glm::uvec4(tables->size, tables->levels(), 1u, 0u);
    }
    p.image = glm::uvec4(camera.width, camera.height, 0u, 0u);
    return p;
}

Renderer::Renderer(const GpuContext& ctx, const RegularGrid& grid, const MlsGridParams& mls,
                   const PreintTables& tables, const StandardSettings& settings)
    : m_ctx(ctx),
      m_grid(grid),
      m_mls(mls),
      m_tables(tables),
      m_settings(settings),
      m_gpuGrid(ctx, grid),
      m_tableBuffer(ctx, tables.texels.size() * sizeof(vec4), texelUsage()) {
    if (std::abs(tables.lengths.at(0) - settings.step) > 1e-12 * settings.step)
        fail("internal: preintegration tables were built for step ", tables.lengths[0],
             ", the renderer was given ", settings.step);
    if (tables.texels.size() > ctx.limits().maxTexelBufferElements)
        fail("the preintegration tables need ", tables.texels.size(),
             " texels, more than the device's ", ctx.limits().maxTexelBufferElements);
    m_tableBuffer.upload(std::span<const vec4>(tables.texels));
    m_tableView = m_tableBuffer.makeView(ctx, vk::Format::eR32G32B32A32Sfloat);
}

Image Renderer::render(const CameraBasis& camera, RenderStats& stats) {
    using T = vk::DescriptorType;
    const size_t rayCount = size_t(camera.width) * camera.height;
    shared::RenderParams params = makeRenderParams(m_grid, m_mls, &m_tables, m_settings, camera);
    uint32_t perEval = loopTripsPerEvaluation(m_mls.support);
    uint32_t budget = std::max(1u, m_tripBudget / perEval - 1u);
    params.tableInfo.z = budget;

    GpuBuffer paramBuffer(m_ctx, sizeof(params), vk::BufferUsageFlagBits::eUniformBuffer);
    paramBuffer.upload(std::span<const shared::RenderParams>(&params, 1));
    GpuBuffer rays(m_ctx, rayCount * sizeof(shared::RayState), vk::BufferUsageFlagBits::eStorageBuffer);
    rays.fill(0);
    GpuBuffer counters(m_ctx, sizeof(shared::PassCounters), vk::BufferUsageFlagBits::eStorageBuffer);

    ComputeKernel kernel(m_ctx, shaderSpirv(ShaderId::RaycastStandard), raycastBindings(),
                         {{VMLS_SC_WORKGROUP_X, kWorkgroup},
                          {VMLS_SC_WORKGROUP_Y, kWorkgroup},
                          {VMLS_SC_BASIS, uint32_t(m_mls.basis)}},
                         sizeof(shared::BandPush));
    kernel.bindTexelView(VMLS_BINDING_VOLUME, m_gpuGrid.view());
    kernel.bindTexelView(VMLS_BINDING_TABLES, *m_tableView);
    kernel.bindBuffer(VMLS_BINDING_PARAMS, T::eUniformBuffer, paramBuffer.buffer());
    kernel.bindBuffer(VMLS_BINDING_RAYS, T::eStorageBuffer, rays.buffer());
    kernel.bindBuffer(VMLS_BINDING_COUNTERS, T::eStorageBuffer, counters.buffer());

    bool timestamps = m_ctx.timestampPeriodNs() > 0.0;
    vk::raii::QueryPool queries{nullptr};
    if (timestamps)
        queries = vk::raii::QueryPool(m_ctx.device(),
                                      vk::QueryPoolCreateInfo({}, vk::QueryType::eTimestamp, 2));
    // Bands of about 64k rays per submission: progress, and no submission runs for long.
    const uint32_t bandRows =
        std::max(kWorkgroup, (65536u / std::max(camera.width, 1u)) / kWorkgroup * kWorkgroup);

    // Every ray needs at most (diagonal / step + 2) evaluations; the pass limit allows for that.
    Box box = m_grid.box();
    double stepWorld = m_settings.step * m_grid.unit();
    double maxEvaluations = glm::length(box.hi - box.lo) / stepWorld + 3.0;
    uint32_t maxPasses = uint32_t(std::ceil(maxEvaluations / budget)) + 2;

    stats = {};
    stats.width = camera.width;
    stats.height = camera.height;
    stats.rays = rayCount;
    stats.evaluationsPerPass = budget;
    stats.device = m_ctx.deviceName();
    uint32_t gx = (camera.width + kWorkgroup - 1) / kWorkgroup;
    Progress progress("render", double(rayCount));
    double hostStart = nowMs();
    uint32_t live = uint32_t(rayCount);
    auto* c = static_cast<shared::PassCounters*>(counters.mapped());
    for (uint32_t pass = 0; pass < maxPasses && live > 0; ++pass) {
        c->rays = glm::uvec4(0u);
        uint32_t liveBefore = live;
        for (uint32_t row = 0; row < camera.height; row += bandRows) {
            shared::BandPush push{glm::uvec4(row, std::min(bandRows, camera.height - row), 0u, 0u)};
            m_ctx.submitAndWait([&](const vk::raii::CommandBuffer& cmd) {
                if (timestamps) {
                    cmd.resetQueryPool(*queries, 0, 2);
                    cmd.writeTimestamp(vk::PipelineStageFlagBits::eTopOfPipe, *queries, 0);
                }
                kernel.pushConstants(cmd, &push);
                kernel.dispatch(cmd, gx, (push.rows.y + kWorkgroup - 1) / kWorkgroup, 1);
                if (timestamps)
                    cmd.writeTimestamp(vk::PipelineStageFlagBits::eBottomOfPipe, *queries, 1);
                barrierToHost(cmd);
            });
            if (timestamps) {
                auto [result, ticks] = queries.getResults<uint64_t>(
                    0, 2, 2 * sizeof(uint64_t), sizeof(uint64_t),
                    vk::QueryResultFlagBits::e64 | vk::QueryResultFlagBits::eWait);
                if (result == vk::Result::eSuccess)
                    stats.renderMs += double(ticks[1] - ticks[0]) * m_ctx.timestampPeriodNs() * 1e-6;
            }
            // Progress within a pass: the share of the rays live at its start already visited.
            double bandShare = double(std::min(row + bandRows, camera.height)) / camera.height;
            progress.update(double(rayCount - liveBefore) + bandShare * double(liveBefore));
        }
        live = c->rays.x;
        stats.passes = pass + 1;
        progress.update(double(rayCount - live));
    }
    progress.finish();
    if (!timestamps) stats.renderMs = nowMs() - hostStart;

    Image image;
    image.width = camera.width;
    image.height = camera.height;
    image.pixels.resize(rayCount);
    auto states = rays.download<shared::RayState>(rayCount);
    for (size_t p = 0; p < rayCount; ++p) {
        const auto& s = states[p];
        image.pixels[p] = s.color;
        stats.mlsEvaluations += s.info.z;
        stats.fallbacks += s.info.w;
        if (s.info.x != VMLS_RAY_DONE) stats.unfinishedRays++;
    }
    return image;
}

std::vector<shared::ProbeResult> probeMls(const GpuContext& ctx, const RegularGrid& grid,
                                          const MlsGridParams& mls,
                                          const std::vector<dvec3>& points) {
    using T = vk::DescriptorType;
    GpuGrid gpuGrid(ctx, grid);
    shared::RenderParams params = makeRenderParams(grid, mls, nullptr, {}, CameraBasis{});
    params.image.z = uint32_t(points.size());
    GpuBuffer paramBuffer(ctx, sizeof(params), vk::BufferUsageFlagBits::eUniformBuffer);
    paramBuffer.upload(std::span<const shared::RenderParams>(&params, 1));
    std::vector<vec4> in;
    for (const auto& p : points) in.emplace_back(vec3(p), 0.0f);
    GpuBuffer inBuffer(ctx, in.size() * sizeof(vec4), vk::BufferUsageFlagBits::eStorageBuffer);
    inBuffer.upload(std::span<const vec4>(in));
    GpuBuffer outBuffer(ctx, points.size() * sizeof(shared::ProbeResult),
                        vk::BufferUsageFlagBits::eStorageBuffer);
    constexpr uint32_t kGroup = 64;
    ComputeKernel kernel(ctx, shaderSpirv(ShaderId::MlsProbe),
                         {{VMLS_BINDING_VOLUME, T::eUniformTexelBuffer},
                          {VMLS_BINDING_PARAMS, T::eUniformBuffer},
                          {VMLS_BINDING_PROBE_IN, T::eStorageBuffer},
                          {VMLS_BINDING_PROBE_OUT, T::eStorageBuffer}},
                         {{VMLS_SC_WORKGROUP_X, kGroup},
                          {VMLS_SC_WORKGROUP_Y, 1u},
                          {VMLS_SC_BASIS, uint32_t(mls.basis)}});
    kernel.bindTexelView(VMLS_BINDING_VOLUME, gpuGrid.view());
    kernel.bindBuffer(VMLS_BINDING_PARAMS, T::eUniformBuffer, paramBuffer.buffer());
    kernel.bindBuffer(VMLS_BINDING_PROBE_IN, T::eStorageBuffer, inBuffer.buffer());
    kernel.bindBuffer(VMLS_BINDING_PROBE_OUT, T::eStorageBuffer, outBuffer.buffer());
    ctx.submitAndWait([&](const vk::raii::CommandBuffer& cmd) {
        kernel.dispatch(cmd, (uint32_t(points.size()) + kGroup - 1) / kGroup, 1, 1);
        barrierToHost(cmd);
    });
    return outBuffer.download<shared::ProbeResult>(points.size());
}

}  // namespace vmls
