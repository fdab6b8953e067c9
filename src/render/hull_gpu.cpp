// Uploads, tiles, dispatches and read-back of the hull kernel.
#include "render/hull_gpu.h"

#include <algorithm>
#include <optional>

#include "core/error.h"
#include "core/progress.h"
#include "gpu/gpu_timer.h"
#include "render/render_params.h"
#include "hull/hull_bins.h"
#include "shader_registry.h"
#include "shared/raycast_layout.h"

namespace vmls {
namespace {

constexpr uint32_t kWorkgroup = 8;       // camera: 8 x 8 neighbouring rays
constexpr uint32_t kRayWorkgroup = 64;  // explicit rays: 64 x 1

size_t checkedTexels(const GpuContext& ctx, size_t texels, const char* what) {
    if (texels > ctx.limits().maxTexelBufferElements)
        fail("the hull needs ", texels, " ", what, " texels, more than the device's ",
             ctx.limits().maxTexelBufferElements, " texel-buffer elements");
    return texels;
}

}  // namespace

HullGpu::HullGpu(const GpuContext& ctx, const Hull& hull, const dvec3& origin)
    : m_ctx(ctx),
      m_nodes(ctx,
              checkedTexels(ctx, size_t(hull.stats().nodes) * VMLS_HULL_NODE_TEXELS, "node") *
                  sizeof(glm::uvec4),
              vk::BufferUsageFlagBits::eUniformTexelBuffer),
      m_triangles(ctx,
                  checkedTexels(ctx, hull.triangleOrder().size() * VMLS_HULL_TRIANGLE_TEXELS,
                                "triangle") *
                      sizeof(vec4),
                  vk::BufferUsageFlagBits::eUniformTexelBuffer),
      m_noBins(ctx, 2 * sizeof(uint32_t), vk::BufferUsageFlagBits::eUniformTexelBuffer) {
    m_origin = origin;
    HullGpuData data = hull.gpuData(origin);
    m_nodes.upload(std::span<const glm::uvec4>(data.nodes));
    m_triangles.upload(std::span<const vec4>(data.triangles));
    const uint32_t walk[2] = {0u, VMLS_HULL_BIN_WALK};
    m_noBins.upload(std::span<const uint32_t>(walk, 2));
    m_nodeView = m_nodes.makeView(ctx, vk::Format::eR32G32B32A32Uint);
    m_triangleView = m_triangles.makeView(ctx, vk::Format::eR32G32B32A32Sfloat);
    m_noBinsView = m_noBins.makeView(ctx, vk::Format::eR32Uint);
    m_bytes = data.bytes();
    m_leafTriangles = std::move(data.triangles);
}

ComputeKernel& HullGpu::prepareKernel(bool camera) {
    using T = vk::DescriptorType;
    const uint32_t wx = camera ? kWorkgroup : kRayWorkgroup, wy = camera ? kWorkgroup : 1u;
    // The pipeline of each dispatch shape is compiled once (per frame it cost lavapipe more than a
    // small frame's hull pass).
    std::unique_ptr<ComputeKernel>& cached = m_kernels[camera ? 1 : 0];
    if (!cached)
        cached.reset(new ComputeKernel(m_ctx, shaderSpirv(ShaderId::HullIntervals),
                                       {{VMLS_BINDING_PARAMS, T::eUniformBuffer},
                                        {VMLS_BINDING_VIEW, T::eStorageBuffer},
                                        {VMLS_BINDING_HULL_NODES, T::eUniformTexelBuffer},
                                        {VMLS_BINDING_HULL_TRIANGLES, T::eUniformTexelBuffer},
                                        {VMLS_BINDING_HULL_BINS, T::eUniformTexelBuffer},
                                        {VMLS_BINDING_HULL_RAYS, T::eStorageBuffer},
                                        {VMLS_BINDING_HULL_OUT, T::eStorageBuffer}},
                                       {{VMLS_SC_WORKGROUP_X, wx}, {VMLS_SC_WORKGROUP_Y, wy}},
                                       sizeof(shared::HullPush)));
    return *cached;
}

HullGpuResult HullGpu::intervals(const CameraBasis& camera, bool echo) {
    return run(VMLS_HULL_MODE_CAMERA, &camera, nullptr, echo);
}

HullGpuResult HullGpu::intervals(const std::vector<shared::HullRay>& rays) {
    return run(VMLS_HULL_MODE_RAYS, nullptr, &rays, false);
}

HullGpuResult HullGpu::hits(const CameraBasis& camera, const Box& clip) {
    // Far faces stay far in float (1e30 is finite), relative to the origin.
    const dvec3 lo = glm::max(clip.lo - m_origin, dvec3(-1e30));
    const dvec3 hi = glm::min(clip.hi - m_origin, dvec3(1e30));
    const Box relative{lo, hi};
    return run(VMLS_HULL_MODE_CAMERA, &camera, nullptr, false, &relative);
}

HullGpuResult HullGpu::run(uint32_t mode, const CameraBasis* camera,
                           const std::vector<shared::HullRay>* rays, bool echo, const Box* clip) {
    using T = vk::DescriptorType;
    if (m_tripBudget > 65000 || m_tripBudget < 1)
        fail("internal: hull trip budget ", m_tripBudget, " outside 1..65000 (lavapipe stops an "
             "invocation after 65,535 loop trips)");
    const bool cam = mode == VMLS_HULL_MODE_CAMERA;
    const uint32_t width = cam ? camera->width : 0;
    const size_t total = cam ? size_t(camera->width) * camera->height : rays->size();
    // Camera tiles are bands of whole rows, no more than the image has (the buffers are made per
    // pass: a small image's would otherwise take a full tile's 18 MiB), and whole screen tiles
    // of the lists where they can be, so that a workgroup's rays read one list.
    uint32_t tileRows =
        cam ? std::min(camera->height, std::max(1u, m_tileRays / std::max(width, 1u))) : 0;
    if (tileRows > VMLS_HULL_BIN_TILE && tileRows < camera->height)
        tileRows -= tileRows % VMLS_HULL_BIN_TILE;
    const size_t tileRays = cam ? size_t(tileRows) * width : std::min<size_t>(m_tileRays, total);
    if (tileRays * sizeof(shared::HullRayIntervals) > m_ctx.limits().maxStorageBufferRange)
        fail("a hull tile of ", tileRays, " rays needs more than one storage buffer holds");

    shared::RenderParams params{};
    CameraBasis relative;
    if (cam) {
        relative = *camera;
        relative.eye = camera->eye - m_origin;
        params.eye = vec4(vec3(relative.eye), 1.0f);
        params.forward = vec4(vec3(camera->forward), float(camera->tanHalfFov));
        params.right = vec4(vec3(camera->right), float(camera->aspect));
        params.up = vec4(vec3(camera->up), 0.0f);
        params.image = glm::uvec4(camera->width, camera->height, 0u, 0u);
    }
    // The tile lists of this view, and the rectangle of pixels whose rays may cross the surface
    // (all of them where the lists are off, or the GPU's rays are echoed).
    const bool lists = cam && m_tileLists;
    HullTileBins bins;
    double binMs = 0.0;
    uint32_t rx0 = 0, ry0 = 0, rx1 = width, ry1 = cam ? camera->height : 0;
    if (lists) {
        const uint32_t reserve = VMLS_HULL_TRIP_RESERVE;
        const uint32_t cap =
            std::min(m_tileListCap, m_tripBudget > reserve ? m_tripBudget - reserve : 0u);
        const double start = nowMs();
        bins = binHullTriangles(m_leafTriangles, relative, cap);
        binMs = nowMs() - start;
        checkedTexels(m_ctx, bins.texels.size(), "tile-list");
        if (!echo) rx0 = bins.x0, ry0 = bins.y0, rx1 = bins.x1, ry1 = bins.y1;
    }
    std::optional<GpuBuffer> binBuffer;
    vk::raii::BufferView binView{nullptr};
    if (lists) {
        binBuffer.emplace(m_ctx, bins.texels.size() * sizeof(uint32_t),
                          vk::BufferUsageFlagBits::eUniformTexelBuffer);
        binBuffer->upload(std::span<const uint32_t>(bins.texels));
        binView = binBuffer->makeView(m_ctx, vk::Format::eR32Uint);
    }
    const GpuBuffer paramBuffer = paramsBuffer(m_ctx, params);
    GpuBuffer rayBuffer(m_ctx, std::max<size_t>(tileRays, 1) * sizeof(shared::HullRay),
                        vk::BufferUsageFlagBits::eStorageBuffer);
    GpuBuffer outBuffer(m_ctx, std::max<size_t>(tileRays, 1) * sizeof(shared::HullRayIntervals),
                        vk::BufferUsageFlagBits::eStorageBuffer);
    ComputeKernel& kernel = prepareKernel(cam);
    bindParams(kernel, paramBuffer);
    kernel.bindTexelView(VMLS_BINDING_HULL_NODES, *m_nodeView);
    kernel.bindTexelView(VMLS_BINDING_HULL_TRIANGLES, *m_triangleView);
    kernel.bindTexelView(VMLS_BINDING_HULL_BINS, lists ? *binView : *m_noBinsView);
    kernel.bindBuffer(VMLS_BINDING_HULL_RAYS, T::eStorageBuffer, rayBuffer.buffer());
    kernel.bindBuffer(VMLS_BINDING_HULL_OUT, T::eStorageBuffer, outBuffer.buffer());

    HullGpuResult out;
    out.rays.resize(total);  // zero: no intervals, where nothing is dispatched
    if (echo) out.echoed.resize(total);
    if (cam) {
        out.listed = bins.listed;
        out.binMs = binMs;
        out.walkedTiles = lists ? bins.walked : (width + VMLS_HULL_BIN_TILE - 1) / VMLS_HULL_BIN_TILE *
                                                    ((camera->height + VMLS_HULL_BIN_TILE - 1) / VMLS_HULL_BIN_TILE);
    }
    GpuTimer timer(m_ctx);
    for (size_t first = 0; first < total; first += tileRays) {
        const size_t count = std::min(tileRays, total - first);
        shared::HullPush push{};
        push.mode = glm::uvec4(mode, m_tripBudget,
                               clip ? VMLS_HULL_OUTPUT_HITS : VMLS_HULL_OUTPUT_INTERVALS, 0u);
        if (clip) {
            push.clipLo = vec4(vec3(clip->lo), 0.0f);
            push.clipHi = vec4(vec3(clip->hi), 0.0f);
        }
        uint32_t gx, gy;
        // Camera: the rows and columns of this tile of rays that the rectangle holds.
        uint32_t row0 = 0, row1 = 0;
        if (cam) {
            const uint32_t band0 = uint32_t(first / width), band1 = band0 + uint32_t(count / width);
            row0 = std::max(band0, ry0), row1 = std::min(band1, ry1);
            if (row0 >= row1 || rx0 >= rx1) continue;  // no ray here can cross the surface
            push.rays = glm::uvec4(row0, row1 - row0, width, echo ? 1u : 0u);
            push.rect = glm::uvec4(rx0, rx1 - rx0, lists ? 1u : 0u, band0);
            gx = (rx1 - rx0 + kWorkgroup - 1) / kWorkgroup;
            gy = (row1 - row0 + kWorkgroup - 1) / kWorkgroup;
            out.dispatched += size_t(rx1 - rx0) * (row1 - row0);
        } else {
            rayBuffer.upload(std::span<const shared::HullRay>(rays->data() + first, count));
            push.rays = glm::uvec4(uint32_t(first), uint32_t(count), 0u, 0u);
            gx = uint32_t((count + kRayWorkgroup - 1) / kRayWorkgroup);
            gy = 1;
        }
        m_ctx.submitAndWait([&](const vk::raii::CommandBuffer& cmd) {
            timer.begin(cmd);
            kernel.pushConstants(cmd, &push);
            kernel.dispatch(cmd, gx, gy, 1);
            timer.end(cmd);
            barrierToHost(cmd);
        });
        timer.collect();
        const auto* res = static_cast<const shared::HullRayIntervals*>(outBuffer.mapped());
        const auto* echoed = static_cast<const shared::HullRay*>(rayBuffer.mapped());
        if (cam) {
            // The dispatched part of each row; the rest stays without intervals.
            for (uint32_t row = row0; row < row1; ++row) {
                const size_t local = size_t(row - first / width) * width + rx0;
                const size_t global = size_t(row) * width + rx0;
                std::copy(res + local, res + local + (rx1 - rx0), out.rays.begin() + ptrdiff_t(global));
                if (echo)
                    std::copy(echoed + local, echoed + local + (rx1 - rx0),
                              out.echoed.begin() + ptrdiff_t(global));
            }
        } else {
            std::copy(res, res + count, out.rays.begin() + ptrdiff_t(first));
        }
        out.tiles++;
    }
    out.gpuMs = timer.elapsedMs();
    for (const auto& r : out.rays) {
        if (r.info.y & VMLS_HULL_FLAG_TRUNCATED) out.truncated++;
        if (r.info.y & (VMLS_HULL_FLAG_HIT_OVERFLOW | VMLS_HULL_FLAG_INTERVAL_OVERFLOW))
            out.overflowed++;
        out.maxTrips = std::max(out.maxTrips, r.info.z);
    }
    return out;
}

}  // namespace vmls
