// Bricks rendered one after the other on one device and composited on the host.
#include "distributed/bricked_render.h"

#include <algorithm>
#include <iostream>
#include <optional>

#include "core/error.h"
#include "distributed/brick_volume.h"
#include "distributed/decomposition.h"
#include "render/scene_renderer.h"
#include "scene/render_scene.h"
#include "shared/raycast_layout.h"

namespace vmls {
namespace {

/// The largest texel array of a grid (its samples per part) or of points with their octree.
size_t largestArray(const RegularGrid* grid, const PointSet* points, const RedundantOctree* octree) {
    if (grid) return (grid->samples().size() + VMLS_VOLUME_PARTS - 1) / VMLS_VOLUME_PARTS;
    return std::max({octree->refs.size(), octree->nodes.size(), points->size()});
}


}  // namespace

size_t largestVolumeArray(const Prepared& p) {
    const RenderInputs in = p.renderInputs();
    return largestArray(in.volume.grid, in.volume.points, in.volume.octree);
}

Rendering renderFitting(const GpuContext& ctx, const Prepared& p, const PreintTables& tables,
                        const CameraBasis& camera, size_t elementLimit, int minBricks) {
    const size_t limit = elementLimit > 0 ? elementLimit : size_t(ctx.limits().maxTexelBufferElements);
    const size_t largest = largestVolumeArray(p);
    if (largest <= limit && minBricks <= 1) {
        SceneRenderer renderer(ctx, p.renderInputs(), tables);
        Rendering r = renderer.render(camera);
        checkGpuRendering(ctx, r);
        return r;
    }
    if (p.irregular && p.irregular->tetLinear)
        fail("the octree of method = \"tet_linear\" has ", largest, " elements, more than one "
             "binding holds (", limit, "); only method = \"mls\" renders in bricks");
    // Bricks enough for the arrays plus their ghosts; more where a brick still does not fit.
    const IrregularVolume* irr = p.irregular.get();
    const double step = double(float(tables.lengths[0]) * float(p.unit()));
    const Box domain = irr ? irr->box : p.grid.box();
    const size_t cap = irr ? irr->points.size() : size_t(p.grid.dims.x - 1) * (p.grid.dims.y - 1) *
                                                      (p.grid.dims.z - 1);
    int bricks = std::max(minBricks, int((largest * 3 / 2 + limit - 1) / limit));
    for (;; bricks *= 2) {
        if (size_t(bricks) > cap)
            fail("the volume's arrays (", largest, " elements) do not fit one binding (", limit,
                 ") even in ", cap, " bricks");
        std::optional<Decomposition> split;
        try {
            split = irr ? Decomposition::ofPoints(irr->points.positions, irr->box, bricks)
                        : Decomposition::ofGrid(p.grid.dims, p.grid.origin, p.grid.spacing, bricks);
        } catch (const Error&) {
            fail("the volume's arrays (", largest, " elements) do not fit one binding (", limit,
                 "): its samples cannot be split into the ", bricks, " bricks that would take");
        }
        const Decomposition& d = *split;
        std::cerr << "vmls: the volume's largest array has " << largest << " elements, more than "
                  << "one binding holds (" << limit << "); rendering it in " << bricks
                  << " bricks\n";
        // Front to back: each brick's image composes behind the ones before it.
        const std::vector<int> order = d.visibilityOrder(camera.eye);
        Rendering out;
        out.image.width = camera.width;
        out.image.height = camera.height;
        out.image.pixels.assign(size_t(camera.width) * camera.height, vec4(0.0f));
        out.evaluations.assign(out.image.pixels.size(), 0u);
        RenderStats& stats = out.stats;
        bool fits = true;
        for (int b : order) {
            const BrickVolume v = makeBrickVolume(p, d.bricks()[size_t(b)], step * (1.0 + 1e-3), true);
            if (v.empty()) continue;
            if (largestArray(v.irregular ? nullptr : &v.grid, &v.points, &v.octree) > limit) {
                fits = false;
                break;
            }
            SceneRenderer renderer(ctx, v.renderInputs(p), tables);
            renderer.setSpanClip(SpanClip{domain, d.bricks()[size_t(b)].own, step, {}});
            const Rendering r = renderer.render(camera);
            checkGpuRendering(ctx, r);
            for (size_t i = 0; i < out.image.pixels.size(); ++i) {
                vec4& acc = out.image.pixels[i];
                acc += (1.0f - acc.a) * r.image.pixels[i];
                out.evaluations[i] += r.evaluations[i];
            }
            stats.renderMs += r.stats.renderMs;
            stats.fallbacks += r.stats.fallbacks;
            stats.candidatesVisited += r.stats.candidatesVisited;
            stats.neighboursUsed += r.stats.neighboursUsed;
            stats.passes += r.stats.passes;
            stats.tiles += r.stats.tiles;
            stats.skipEmpty = r.stats.skipEmpty;
            stats.transparentCells = r.stats.transparentCells;
            stats.stepsPerPass = r.stats.stepsPerPass;
            stats.skippedShare += r.stats.skippedShare / bricks;
        }
        if (!fits) continue;
        stats.width = camera.width;
        stats.height = camera.height;
        stats.device = ctx.deviceName();
        stats.bricks = uint32_t(bricks);
        summarizeEvaluations(out.evaluations, camera.width, stats);
        return out;
    }
}

}  // namespace vmls
