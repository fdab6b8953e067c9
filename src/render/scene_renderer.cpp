// The hull pass's intervals turned into the ray caster's spans, and the render of both.
#include "render/scene_renderer.h"

#include <algorithm>
#include <iostream>

#include "core/error.h"

namespace vmls {

SceneRenderer::SceneRenderer(const GpuContext& ctx, const RenderInputs& in,
                             const PreintTables& tables) {
    const RenderVolume& v = in.volume;
    const ValueRangeGrid* ranges = in.settings.integration.skipEmpty ? v.ranges : nullptr;
    if (v.grid) {
        m_renderer = std::make_unique<Renderer>(ctx, *v.grid, in.reconstruction, tables, in.settings);
        m_renderer->setValueRanges(ranges);
        return;
    }
    if (!v.points || !v.octree) fail("internal: a scene renderer needs a grid or points with an octree");
    m_renderer = std::make_unique<Renderer>(ctx, *v.points, *v.octree, v.box, in.reconstruction,
                                            tables, in.settings, v.tets);
    m_renderer->setValueRanges(ranges);
    if (v.hull) m_hull = std::make_unique<HullGpu>(ctx, *v.hull, renderOrigin(v.box, in.reconstruction));
}

SceneRenderer::~SceneRenderer() = default;

void SceneRenderer::prepareKernels() {
    m_renderer->prepareKernel(m_hull != nullptr);  // rays get spans exactly when there is a hull
    if (m_hull) m_hull->prepareKernel(true);
}

Rendering SceneRenderer::render(const CameraBasis& camera) {
    m_hullMs = 0.0;
    if (m_hull) {
        // The spans inside the hull of every pixel's ray, from the GPU hull pass.
        HullGpuResult hull = m_hull->intervals(camera);
        m_hullMs = hull.gpuMs;
        std::vector<shared::RaySpans> spans(hull.rays.size());
        size_t clipped = 0;
        for (size_t i = 0; i < hull.rays.size(); ++i) {
            const shared::HullRayIntervals& h = hull.rays[i];
            shared::RaySpans& r = spans[i];
            r = {};
            const uint32_t n = std::min<uint32_t>(h.info.x, VMLS_HULL_MAX_INTERVALS);
            clipped += n > VMLS_MAX_SPANS || h.info.y != 0u;
            r.info.x = std::min<uint32_t>(n, VMLS_MAX_SPANS);
            for (uint32_t k = 0; k < r.info.x; ++k) {
                vec4& pair = r.spans[shared::raySpanPair(k)];
                pair = shared::raySpanIntoPair(pair, k, h.intervals[k]);
            }
        }
        if (clipped > 0)
            std::cerr << "vmls: warning: " << clipped << " rays cross the hull more than "
                      << VMLS_MAX_SPANS << " times or overflowed the hull pass; their far spans "
                      << "are left out\n";
        m_renderer->setSpans(std::move(spans));
    }
    Rendering out = m_renderer->render(camera);
    out.stats.renderMs += m_hullMs;
    return out;
}

}  // namespace vmls
