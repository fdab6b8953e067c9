// The hull pass's intervals turned into the ray caster's spans, and the render of both.
#include "render/scene_renderer.h"

#include <algorithm>
#include <cmath>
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

double sampleAtOrBeyond(double t, double step) {
    const float s = float(step);
    double k = std::ceil(t / double(s));
    if (double(float(k - 1.0) * s) >= t) k -= 1.0;  // rounding of t / s
    while (double(float(k) * s) < t) k += 1.0;
    return double(float(k) * s);
}

namespace {

/// The ray's parameter range inside `box` (tIn >= 0), or tIn >= tOut.
dvec2 boxRange(const Box& box, const dvec3& eye, const dvec3& dir) {
    const dvec3 inv = 1.0 / dir;
    const dvec3 t0 = (box.lo - eye) * inv, t1 = (box.hi - eye) * inv;
    const dvec3 lo = glm::min(t0, t1), hi = glm::max(t0, t1);
    return {std::max({lo.x, lo.y, lo.z, 0.0}), std::min({hi.x, hi.y, hi.z})};
}

constexpr double kFar = 1e30;

}  // namespace

Box brickReach(const SpanClip& clip) {
    Box reach = clip.own;
    for (int a = 0; a < 3; ++a) {
        if (reach.lo[a] <= clip.domain.lo[a]) reach.lo[a] = -kFar;
        if (reach.hi[a] >= clip.domain.hi[a]) reach.hi[a] = kFar;
    }
    return reach;
}

double hullPartMargin(const SpanClip& clip) {
    return clip.step * (1.0 + 1e-3) + 1e-6 * glm::length(clip.domain.hi - clip.domain.lo);
}

HullGpuResult hullPartHits(HullGpu& hull, const CameraBasis& camera, const SpanClip& clip) {
    const Box reach = brickReach(clip);
    const dvec3 margin(hullPartMargin(clip));
    return hull.hits(camera, {reach.lo - margin, reach.hi + margin});
}

std::vector<int32_t> stretchCrossings(const HullGpuResult& hits, const CameraBasis& camera,
                                      const SpanClip& clip) {
    const Box reach = brickReach(clip);
    std::vector<int32_t> own(size_t(camera.width) * camera.height, 0);
    for (size_t i = 0; i < own.size(); ++i) {
        const dvec3 dir = camera.rayDirection(uint32_t(i % camera.width), uint32_t(i / camera.width));
        const dvec2 r = boxRange(reach, camera.eye, dir);
        const shared::HullRayIntervals& h = hits.rays[i];
        for (uint32_t k = 0; k < h.info.x; ++k) {
            const double t = double(h.intervals[k].x);
            if (t >= r.x && t < r.y) own[i] += h.intervals[k].y > 0.5f ? -1 : 1;
        }
    }
    return own;
}

std::vector<dvec2> clipSpans(const std::vector<dvec2>& spans, const SpanClip& clip,
                             const dvec3& eye, const dvec3& dir) {
    std::vector<dvec2> out;
    // Only faces inside the domain cut: a brick's faces on the domain's boundary reach out to
    // infinity, so that spans found by the hull in float (whose ends on the boundary differ from
    // the box's in the last digits) are not cut there.
    const dvec2 own = boxRange(brickReach(clip), eye, dir);
    if (!(own.x < own.y)) return out;
    for (const dvec2& s : spans) {
        // A face inside the span cuts it at the next sample; the span's own ends stay. A span
        // starting beyond the brick is the next brick's.
        if (s.x >= own.y) continue;
        const double a = own.x > s.x ? std::min(sampleAtOrBeyond(own.x, clip.step), s.y) : s.x;
        const double b = own.y < s.y ? std::min(sampleAtOrBeyond(own.y, clip.step), s.y) : s.y;
        if (a < b) out.push_back({a, b});
    }
    return out;
}

Rendering SceneRenderer::render(const CameraBasis& camera) {
    m_hullMs = 0.0;
    if (m_hull || m_clip) {
        // The spans of every pixel's ray: inside the hull (the GPU hull pass), or the domain box
        // of a brick; cut to the brick where there is one.
        HullGpuResult hull;
        const size_t pixels = size_t(camera.width) * camera.height;
        const bool part = m_clip && m_clip->depthAtEntry;
        std::vector<int32_t> depth;  // a hull part's: the depth at each ray's stretch start
        if (part) {
            if (m_hull) {
                hull = hullPartHits(*m_hull, camera, *m_clip);
                m_hullMs = hull.gpuMs;
            }
            depth = m_clip->depthAtEntry(m_hull ? stretchCrossings(hull, camera, *m_clip)
                                                : std::vector<int32_t>(pixels, 0));
            if (depth.size() != pixels) fail("internal: ", depth.size(), " entry depths for ", pixels, " rays");
        } else if (m_hull) {
            hull = m_hull->intervals(camera);
            m_hullMs = hull.gpuMs;
        }
        const Box reach = part ? brickReach(*m_clip) : Box{};
        std::vector<shared::RaySpans> spans(pixels);
        std::vector<dvec2> ray;
        size_t clipped = 0;
        for (size_t i = 0; i < spans.size(); ++i) {
            const dvec3 dir = m_clip ? camera.rayDirection(uint32_t(i % camera.width),
                                                           uint32_t(i / camera.width))
                                     : dvec3(0.0);
            ray.clear();
            if (part) {
                // Paired from the depth at the stretch's start: a span open there began in
                // front of the brick (so the face cuts it at a sample, as the whole hull's).
                const dvec2 r = boxRange(reach, camera.eye, dir);
                if (r.x < r.y) {
                    int d = depth[i];
                    double open = r.x - 1.0;
                    const uint32_t n = m_hull ? hull.rays[i].info.x : 0u;
                    clipped += m_hull && hull.rays[i].info.y != 0u;
                    for (uint32_t k = 0; k < n; ++k) {
                        const vec2 h = hull.rays[i].intervals[k];
                        if (double(h.x) < r.x) continue;
                        if (h.y > 0.5f) {
                            if (++d == 1) open = double(h.x);
                        } else if (d-- == 1) {
                            ray.push_back({open, double(h.x)});
                        }
                    }
                    // Open past the last crossing: the margin's crossings are known, so a span
                    // still open ends beyond the sample where the brick's last interval ends.
                    if (d >= 1 && r.y < kFar) ray.push_back({open, r.y + 2.0 * m_clip->step});
                }
            } else if (m_hull) {
                const shared::HullRayIntervals& h = hull.rays[i];
                const uint32_t n = std::min<uint32_t>(h.info.x, VMLS_HULL_MAX_INTERVALS);
                clipped += n > VMLS_MAX_SPANS || h.info.y != 0u;
                for (uint32_t k = 0; k < std::min<uint32_t>(n, VMLS_MAX_SPANS); ++k)
                    ray.push_back(dvec2(h.intervals[k]));
            } else {
                const dvec2 r = boxRange(m_clip->domain, camera.eye, dir);
                if (r.x < r.y) ray.push_back(r);
            }
            if (m_clip) ray = clipSpans(ray, *m_clip, camera.eye, dir);
            shared::RaySpans& r = spans[i];
            r = {};
            r.info.x = uint32_t(std::min<size_t>(ray.size(), VMLS_MAX_SPANS));
            for (uint32_t k = 0; k < r.info.x; ++k) {
                vec4& pair = r.spans[shared::raySpanPair(k)];
                pair = shared::raySpanIntoPair(pair, k, vec2(ray[k]));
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
    out.stats.hullMs += m_hullMs;
    return out;
}

}  // namespace vmls
