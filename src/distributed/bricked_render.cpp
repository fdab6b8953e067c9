// Bricks rendered one after the other on one device, each continuing the rays of the ones in
// front.
#include "distributed/bricked_render.h"

#include <algorithm>
#include <iostream>
#include <optional>

#include "core/error.h"
#include "distributed/decomposition.h"
#include "distributed/mpi_session.h"
#include "render/scene_renderer.h"
#include "scene/render_scene.h"
#include "shared/raycast_layout.h"

namespace vmls {
namespace {

/// The largest texel array of a grid (its samples per part) or of points with their octree.
size_t largestArray(const RegularGrid* grid, const PointSet* points, const RedundantOctree* octree,
                    const TetTexels* tets) {
    if (grid) return (grid->samples().size() + VMLS_VOLUME_PARTS - 1) / VMLS_VOLUME_PARTS;
    return std::max({octree->refs.size(), octree->nodes.size(), points->size(),
                     tets ? tets->tets.size() : size_t(0)});
}

bool inside(const dvec3& p, const Box& b) {
    return p.x >= b.lo.x && p.x <= b.hi.x && p.y >= b.lo.y && p.y <= b.hi.y && p.z >= b.lo.z &&
           p.z <= b.hi.z;
}

}  // namespace

size_t largestVolumeArray(const Prepared& p) {
    const RenderInputs in = p.renderInputs();
    return largestArray(in.volume.grid, in.volume.points, in.volume.octree, in.volume.tets);
}

BrickChain::BrickChain(const GpuContext& ctx, const Prepared& whole, const PreintTables& tables,
                       Region region, size_t elementLimit, int minBricks)
    : m_ctx(ctx), m_whole(whole), m_tables(tables), m_region(std::move(region)) {
    m_step = double(float(tables.lengths[0]) * float(whole.unit()));
    const size_t limit = elementLimit > 0 ? elementLimit : size_t(ctx.limits().maxTexelBufferElements);
    const RenderVolume& v = m_region.inputs.volume;
    const size_t largest = largestArray(v.grid, v.points, v.octree, v.tets);
    if (largest <= limit && minBricks <= 1) return;
    if (v.tets && !(m_region.tets && m_region.tetBalls && m_region.points))
        fail("internal: a tet_linear region to split without its tets");
    // Sub-bricks enough for the arrays plus their ghosts; more where one still does not fit.
    const Brick& own = m_region.own;
    const RegularGrid* grid = m_region.grid;
    const PointSet* points = m_region.points;
    std::vector<dvec3> owned;
    if (points)
        for (const dvec3& p : points->positions)
            if (inside(p, own.own)) owned.push_back(p);
    const glm::uvec3 cells = own.cellHi - own.cellLo;
    const size_t cap = points ? owned.size() : size_t(cells.x) * cells.y * cells.z;
    const IrregularVolume* irr = whole.irregular.get();
    for (int bricks = std::max(minBricks, int((largest * 3 / 2 + limit - 1) / limit));;
         bricks *= 2) {
        if (size_t(bricks) > cap)
            fail("the volume's arrays (", largest, " elements) do not fit one binding (", limit,
                 ") even in ", cap, " bricks");
        std::optional<Decomposition> split;
        try {
            split = points ? Decomposition::ofPoints(owned, own.own, bricks)
                           : Decomposition::ofGrid(cells + glm::uvec3(1u),
                                                   grid->origin + dvec3(own.cellLo) * grid->spacing,
                                                   grid->spacing, bricks);
        } catch (const Error&) {
            fail("the volume's arrays (", largest, " elements) do not fit one binding (", limit,
                 "): its samples cannot be split into the ", bricks, " bricks that would take");
        }
        m_parts.clear();
        bool fits = true;
        for (Brick b : split->bricks()) {
            b.cellLo += own.cellLo;  // a grid's cells in its indices
            b.cellHi += own.cellLo;
            const double margin = m_step * (1.0 + 1e-3);
            BrickVolume sub =
                m_region.tets
                    ? selectBrickTets(*points, *m_region.tets, *m_region.tetBalls, b, margin)
                    : selectBrickSamples(grid, points, whole.scene.reconstruction.support, b,
                                         margin, true);
            if (irr)
                buildBrickOctree(sub, rootOctree(*irr).lo, rootOctree(*irr).size,
                                 whole.scene.reconstruction.octreeSubcells);
            if (!sub.empty() &&
                largestArray(sub.irregular ? nullptr : &sub.grid, &sub.points, &sub.octree,
                             &sub.tets) > limit) {
                fits = false;
                break;
            }
            m_parts.emplace_back(b, std::move(sub));
        }
        if (!fits) continue;
        std::cerr << "vmls: " << MpiSession::current().prefix() << "the volume's largest array has " << largest << " elements, more than "
                  << "one binding holds (" << limit << "); rendering it in " << bricks
                  << " bricks\n";
        m_split = std::make_unique<Decomposition>(std::move(*split));
        return;
    }
}

BrickChain::~BrickChain() = default;

Rendering BrickChain::render(const CameraBasis& camera, const std::vector<vec4>& starts,
                             const std::vector<uint8_t>& finished, const DepthExchange& exchange) {
    const Box domain = m_region.inputs.volume.box;  // the whole data's
    if (m_parts.empty()) {
        if (!m_single) {
            m_single = std::make_unique<SceneRenderer>(m_ctx, m_region.inputs, m_tables);
            m_volumeBytes = m_single->renderer().volumeBytes();
        }
        if (m_region.clip) {
            SpanClip clip{domain, m_region.own.own, m_step, {}};
            if (m_region.hullPart) clip.depthAtEntry = exchange;
            m_single->setSpanClip(clip);
        }
        m_single->renderer().setRayStarts(starts, finished);
        Rendering r = m_single->render(camera);
        checkGpuRendering(m_ctx, r);
        r.stats.bricks = 1;
        return r;
    }
    const size_t pixels = size_t(camera.width) * camera.height;
    const std::vector<int> order = m_split->visibilityOrder(camera.eye);
    auto clipOf = [&](size_t j) { return SpanClip{domain, m_parts[j].first.own, m_step, {}}; };
    // A hull part: the depth at each sub-brick's entry, from the region's (exchanged) and the
    // crossings of the sub-bricks in front.
    std::vector<std::vector<int32_t>> depth(m_parts.size());
    if (m_region.hullPart) {
        const Hull* part = m_region.inputs.volume.hull;
        std::unique_ptr<HullGpu> hull;
        if (part)
            hull = std::make_unique<HullGpu>(m_ctx, *part,
                                             renderOrigin(domain, m_region.inputs.reconstruction));
        std::vector<std::vector<int32_t>> crossings(m_parts.size());
        std::vector<int32_t> total(pixels, 0);
        for (size_t j = 0; j < m_parts.size(); ++j) {
            const SpanClip clip = clipOf(j);
            crossings[j] = hull ? stretchCrossings(hullPartHits(*hull, camera, clip), camera, clip)
                                : std::vector<int32_t>(pixels, 0);
            for (size_t i = 0; i < pixels; ++i) total[i] += crossings[j][i];
        }
        std::vector<int32_t> running = exchange ? exchange(total) : total;
        for (int j : order) {
            depth[size_t(j)] = running;
            for (size_t i = 0; i < pixels; ++i) running[i] -= crossings[size_t(j)][i];
        }
    }
    std::vector<vec4> acc = starts.empty() ? std::vector<vec4>(pixels, vec4(0.0f)) : starts;
    std::vector<uint8_t> done(pixels, 0u);
    const float cutoff = float(m_whole.scene.integration.opacityCutoff);
    Rendering out;
    out.evaluations.assign(pixels, 0u);
    RenderStats& stats = out.stats;
    for (int jb : order) {
        const size_t j = size_t(jb);
        const BrickVolume& sub = m_parts[j].second;
        if (sub.empty()) continue;
        RenderInputs in = m_region.inputs;
        in.volume.grid = sub.irregular ? nullptr : &sub.grid;
        in.volume.points = sub.irregular ? &sub.points : nullptr;
        in.volume.octree = sub.irregular ? &sub.octree : nullptr;
        in.volume.tets = sub.tets.tets.empty() ? nullptr : &sub.tets;
        SceneRenderer renderer(m_ctx, in, m_tables);
        SpanClip clip = clipOf(j);
        if (m_region.hullPart) clip.depthAtEntry = [&](const std::vector<int32_t>&) { return depth[j]; };
        renderer.setSpanClip(clip);
        // Rays opaque in front (or finished by the caller) keep their colour.
        for (size_t i = 0; i < pixels; ++i)
            done[i] = uint8_t((!finished.empty() && finished[i]) || acc[i].a >= cutoff);
        renderer.renderer().setRayStarts(acc, done);
        const Rendering r = renderer.render(camera);
        checkGpuRendering(m_ctx, r);
        m_volumeBytes = std::max(m_volumeBytes, renderer.renderer().volumeBytes());
        acc = r.image.pixels;
        for (size_t i = 0; i < pixels; ++i) out.evaluations[i] += r.evaluations[i];
        addWork(stats, r.stats);
        stats.skipEmpty = r.stats.skipEmpty;
        stats.transparentCells = r.stats.transparentCells;
        stats.stepsPerPass = r.stats.stepsPerPass;
    }
    out.image.width = camera.width;
    out.image.height = camera.height;
    out.image.pixels = std::move(acc);
    stats.width = camera.width;
    stats.height = camera.height;
    stats.device = m_ctx.deviceName();
    stats.bricks = uint32_t(m_parts.size());
    summarizeEvaluations(out.evaluations, camera.width, stats);
    return out;
}

Rendering renderFitting(const GpuContext& ctx, const Prepared& p, const PreintTables& tables,
                        const CameraBasis& camera, size_t elementLimit, int minBricks) {
    BrickChain::Region region;
    region.inputs = p.renderInputs();
    const IrregularVolume* irr = p.irregular.get();
    region.grid = irr ? nullptr : &p.grid;
    region.points = irr ? &irr->points : nullptr;
    if (irr && irr->tetLinear) {
        region.tets = &irr->tetTexels;
        region.tetBalls = &irr->tetLinear->balls;
    }
    region.own.own = irr ? irr->box : p.grid.box();
    region.own.cellHi = glm::max(p.grid.dims, glm::uvec3(1u)) - glm::uvec3(1u);
    BrickChain chain(ctx, p, tables, region, elementLimit, minBricks);
    return chain.render(camera);
}

}  // namespace vmls
