// A rank's part of the volume: a sub-grid with ghost layers, or the samples whose supports reach
// its brick, with the octree over them.
#include "distributed/brick_volume.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace vmls {
namespace {

bool overlaps(const Box& a, const Box& b) {
    return a.lo.x <= b.hi.x && b.lo.x <= a.hi.x && a.lo.y <= b.hi.y && b.lo.y <= a.hi.y &&
           a.lo.z <= b.hi.z && b.lo.z <= a.hi.z;
}

bool inside(const dvec3& p, const Box& b) {
    return p.x >= b.lo.x && p.x <= b.hi.x && p.y >= b.lo.y && p.y <= b.hi.y && p.z >= b.lo.z &&
           p.z <= b.hi.z;
}

}  // namespace

RenderInputs BrickVolume::renderInputs(const Prepared& global) const {
    RenderInputs in = global.renderInputs();
    if (irregular) {
        in.volume.points = &points;
        in.volume.octree = &octree;
        in.volume.tets = tets.tets.empty() ? nullptr : &tets;
    } else {
        in.volume.grid = &grid;
    }
    if (hulled) in.volume.hull = hull.get();
    // The box stays the whole data's: the GPU's coordinates are relative to its centre on every
    // rank as in one process (renderOrigin), hull spans included, so the ranks agree on them.
    return in;
}

void brickSampleBox(const RegularGrid& whole, const Brick& b, double margin, double support,
                    bool ghosts, glm::uvec3& lo, glm::uvec3& hi) {
    // Ghost layers: the step past a face, then the support (a grid's window is `support`
    // spacings per axis; 2 for the spline methods) and a layer against rounding.
    lo = b.cellLo;
    hi = b.cellHi;
    if (!ghosts) return;
    for (int a = 0; a < 3; ++a) {
        const uint32_t layers =
            uint32_t(std::ceil(margin / whole.spacing[a] + std::max(support, 2.0))) + 1u;
        lo[a] = lo[a] > layers ? lo[a] - layers : 0u;
        hi[a] = std::min(hi[a] + layers, whole.dims[a] - 1u);
    }
}

BrickVolume gridBrick(RegularGrid part, const Brick& b) {
    BrickVolume v;
    v.grid = std::move(part);
    v.samples = v.grid.values.size();
    const glm::uvec3 own = b.cellHi - b.cellLo + glm::uvec3(1u);
    v.ghosts = v.samples - size_t(own.x) * own.y * own.z;
    v.held = v.grid.box();
    return v;
}

/// The tets whose bounding ellipsoid's ball reaches the brick widened by the margin (every tet a
/// point there or a step beyond may lie in), their vertices (in the mesh's order) and the mesh's
/// vertex gradients at them.
BrickVolume selectBrickTets(const PointSet& all, const TetTexels& texels, const PointSet& balls,
                            const Brick& b, double margin) {
    BrickVolume v;
    v.irregular = true;
    Box reach = b.own;
    reach.lo -= dvec3(margin);
    reach.hi += dvec3(margin);
    const std::vector<glm::uvec4>& tets = texels.tets;
    std::vector<uint32_t> index(all.size(), 0u);
    std::vector<size_t> kept;
    for (size_t t = 0; t < tets.size(); ++t) {
        const dvec3 r(balls.radii[t]);
        if (!overlaps({balls.positions[t] - r, balls.positions[t] + r}, reach)) continue;
        kept.push_back(t);
        for (int k = 0; k < 4; ++k) index[tets[t][k]] = 1u;
    }
    v.points.unit = all.unit;
    for (size_t i = 0; i < all.size(); ++i) {
        if (!index[i]) continue;
        index[i] = uint32_t(v.points.size());
        v.points.positions.push_back(all.positions[i]);
        v.points.values.push_back(all.values[i]);
        v.points.radii.push_back(all.radii[i]);
        v.tets.vertexGradients.push_back(texels.vertexGradients[i]);
        v.ghosts += inside(all.positions[i], b.own) ? 0u : 1u;
    }
    v.tetBalls.unit = balls.unit;
    for (size_t t : kept) {
        const glm::uvec4& tet = tets[t];
        v.tets.tets.emplace_back(index[tet.x], index[tet.y], index[tet.z], index[tet.w]);
        v.tetBalls.positions.push_back(balls.positions[t]);
        v.tetBalls.values.push_back(balls.values[t]);
        v.tetBalls.radii.push_back(balls.radii[t]);
        v.tetBalls.metrics.push_back(balls.metrics[t]);
    }
    v.samples = v.points.size();
    v.held = v.empty() ? b.own : v.points.box();
    return v;
}

const RedundantOctree& rootOctree(const IrregularVolume& v) {
    return v.tetLinear ? v.tetLinear->octree : v.octree;
}

BrickVolume selectBrickSamples(const Prepared& global, const Brick& b, double margin, bool ghosts) {
    const IrregularVolume* irr = global.irregular.get();
    if (irr && irr->tetLinear) {
        if (!ghosts)
            fail("--no-ghosts is for MLS; method = \"tet_linear\" reads its values in one tet");
        return selectBrickTets(irr->points, irr->tetTexels, irr->tetLinear->balls, b, margin);
    }
    return selectBrickSamples(irr ? nullptr : &global.grid, irr ? &irr->points : nullptr,
                              global.scene.reconstruction.support, b, margin, ghosts);
}

BrickVolume selectBrickSamples(const RegularGrid* grid, const PointSet* points, double support,
                               const Brick& b, double margin, bool ghosts) {
    BrickVolume v;
    if (grid) {
        const RegularGrid& g = *grid;
        glm::uvec3 lo, hi;
        brickSampleBox(g, b, margin, support, ghosts, lo, hi);
        RegularGrid part;
        part.dims = hi - lo + glm::uvec3(1u);
        part.origin = g.origin + dvec3(lo) * g.spacing;
        part.spacing = g.spacing;
        part.values.resize(size_t(part.dims.x) * part.dims.y * part.dims.z);
        const std::span<const float> s = g.samples();
        for (uint32_t k = 0; k < part.dims.z; ++k)
            for (uint32_t j = 0; j < part.dims.y; ++j) {
                const size_t from = g.index(lo.x, lo.y + j, lo.z + k);
                std::copy_n(s.begin() + std::ptrdiff_t(from), part.dims.x,
                            part.values.begin() + std::ptrdiff_t(part.index(0, j, k)));
            }
        part.minValue = g.minValue;
        part.maxValue = g.maxValue;
        return gridBrick(std::move(part), b);
    }
    // The samples whose support (its bounding ball) reaches the brick widened by the margin.
    const PointSet& all = *points;
    Box reach = b.own;
    reach.lo -= dvec3(margin);
    reach.hi += dvec3(margin);
    v.irregular = true;
    v.points.unit = all.unit;
    for (size_t i = 0; i < all.size(); ++i) {
        const dvec3& p = all.positions[i];
        const bool own = inside(p, b.own);
        if (ghosts ? !overlaps({p - dvec3(all.radii[i]), p + dvec3(all.radii[i])}, reach) : !own)
            continue;
        v.points.positions.push_back(p);
        v.points.values.push_back(all.values[i]);
        v.points.radii.push_back(all.radii[i]);
        if (all.ellipsoidal()) v.points.metrics.push_back(all.metrics[i]);
        v.ghosts += own ? 0u : 1u;
    }
    v.samples = v.points.size();
    v.held = v.empty() ? b.own : v.points.box();
    return v;
}

std::unique_ptr<Hull> brickHullPart(const HullSurface& whole, const SpanClip& clip) {
    const Box reach = brickReach(clip);
    // Twice the margin the hull pass keeps crossings in: triangles a float box test might want.
    const dvec3 margin(2.0 * hullPartMargin(clip));
    return Hull::part(whole, {reach.lo - margin, reach.hi + margin});
}

void buildBrickOctree(BrickVolume& v, const dvec3& rootLo, double rootSize, uint32_t subcells) {
    if (!v.irregular || v.empty()) return;
    OctreeParams params;
    params.rootLo = rootLo;
    params.rootSize = rootSize;
    if (!v.tets.tets.empty()) {
        params.leafSamples = 16;  // as TetLinear::build's
        v.octree = RedundantOctree::build(v.tetBalls, params);
        return;
    }
    params.subcells = subcells;
    v.octree = RedundantOctree::build(v.points, params);
}

BrickVolume makeBrickVolume(const Prepared& global, const Brick& b, double margin, bool ghosts) {
    BrickVolume v = selectBrickSamples(global, b, margin, ghosts);
    if (const IrregularVolume* irr = global.irregular.get())
        buildBrickOctree(v, rootOctree(*irr).lo, rootOctree(*irr).size,
                         global.scene.reconstruction.octreeSubcells);
    return v;
}

}  // namespace vmls
