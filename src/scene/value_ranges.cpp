// Value ranges per macrocell: the samples' values splatted over their supports' boxes, widened by
// the reconstruction's overshoot bound (measured with the CPU reference's Lebesgue function).
#include "scene/value_ranges.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "core/progress.h"
#include "reference/mls_reference.h"
#include "scene/prepared_scene.h"

namespace vmls {
namespace {

// Macrocell edge in length units: small enough to follow the data's empty regions, large enough
// that one leap crosses much space and the support's dilation stays a fraction of the cell.
constexpr double kCellUnits = 4.0;
// The measured largest Lebesgue function is sampled, not a supremum: the bound applied is larger.
constexpr double kSafety = 1.25;
// Against float evaluation on the GPU: every range grows by this share of the data's range.
constexpr double kFloatMargin = 1e-3;

}  // namespace

double gridOvershootBound(const ReconstructionParams& mls, const glm::uvec3& dims) {
    if (mls.basis == Basis::Constant) return 1.0;
    // A grid just large enough to hold the corner region and an interior beyond it (or the
    // volume's own size where it is smaller).
    const int reach = int(std::ceil(mls.support)) + 2;
    RegularGrid g;
    for (int a = 0; a < 3; ++a) g.dims[a] = std::min<uint32_t>(dims[a], uint32_t(2 * reach + 2));
    g.values.assign(size_t(g.dims.x) * g.dims.y * g.dims.z, 0.0f);
    const int perSpacing = 4;
    double worst = 1.0;
    glm::ivec3 n;
    for (int a = 0; a < 3; ++a) n[a] = std::min(reach, int(g.dims[a]) - 1) * perSpacing;
    for (int k = 0; k <= n.z; ++k)
        for (int j = 0; j <= n.y; ++j)
            for (int i = 0; i <= n.x; ++i) {
                double lebesgue = 1.0;
                mlsGrid(g, mls, dvec3(i, j, k) / double(perSpacing), &lebesgue);
                worst = std::max(worst, lebesgue);
            }
    return kSafety * worst;
}

ValueRangeBuilder gridRangeBuilder(const RegularGrid& whole) {
    const Box box = whole.box();
    return ValueRangeBuilder(box, macrocellDims(box, kCellUnits * whole.unit()));
}

void addGridSamples(ValueRangeBuilder& builder, const RegularGrid& grid,
                    const ReconstructionParams& mls) {
    // A sample reaches the points within its support (MLS: h spacings per axis; the kernels: the
    // 4 x 4 x 4 window, 2 spacings).
    const double reach = mls.method == Method::Mls ? mls.support : 2.0;
    const dvec3 half = reach * grid.spacing;
    const std::span<const float> samples = grid.samples();
    for (uint32_t k = 0; k < grid.dims.z; ++k)
        for (uint32_t j = 0; j < grid.dims.y; ++j)
            for (uint32_t i = 0; i < grid.dims.x; ++i) {
                const dvec3 x = grid.origin + dvec3(i, j, k) * grid.spacing;
                builder.add(x - half, x + half, samples[grid.index(i, j, k)]);
            }
}

std::shared_ptr<const ValueRangeGrid> finishGridRanges(ValueRangeBuilder& builder,
                                                       const RegularGrid& whole,
                                                       const ReconstructionParams& mls) {
    double overshoot = 1.0;
    if (mls.method == Method::Mls) overshoot = gridOvershootBound(mls, whole.dims);
    // The B-spline's linear extension folds weights of -1/6 per axis into the face samples.
    if (mls.method == Method::Bspline) overshoot = std::pow(5.0 / 3.0, 3.0);
    const double margin = kFloatMargin * (whole.maxValue - whole.minValue);
    return std::make_shared<ValueRangeGrid>(builder.finish(overshoot, margin));
}

std::shared_ptr<const ValueRangeGrid> gridValueRanges(const RegularGrid& grid,
                                                      const ReconstructionParams& mls) {
    ValueRangeBuilder builder = gridRangeBuilder(grid);
    addGridSamples(builder, grid, mls);
    return finishGridRanges(builder, grid, mls);
}

std::shared_ptr<const ValueRangeGrid> pointValueRanges(const IrregularVolume& v,
                                                       const ReconstructionParams& mls) {
    const PointSet& points = v.points;
    ValueRangeBuilder builder(v.box, macrocellDims(v.box, kCellUnits * points.unit));
    double overshoot = 1.0;
    if (v.tetLinear) {
        // Barycentric interpolation: a convex combination of the tet's vertices (but for the
        // rounding of points just outside, which kFloatMargin covers).
        const TetMesh& mesh = *v.tetLinear->mesh;
        for (const Tet& t : mesh.tets) {
            dvec3 lo(mesh.points[t[0]]), hi(lo);
            double fLo = mesh.values[t[0]], fHi = fLo;
            for (int c = 1; c < 4; ++c) {
                lo = glm::min(lo, mesh.points[t[size_t(c)]]);
                hi = glm::max(hi, mesh.points[t[size_t(c)]]);
                fLo = std::min(fLo, mesh.values[t[size_t(c)]]);
                fHi = std::max(fHi, mesh.values[t[size_t(c)]]);
            }
            builder.add(lo, hi, float(fLo));
            builder.add(lo, hi, float(fHi));
        }
    } else {
        for (size_t i = 0; i < points.size(); ++i) {
            dvec3 half;
            if (points.ellipsoidal()) {
                // The ellipsoid d^T M d < 1 reaches sqrt((M^-1)_aa) along axis a.
                const glm::dmat3 inv = glm::inverse(points.metrics[i]);
                for (int a = 0; a < 3; ++a) half[a] = std::sqrt(std::max(inv[a][a], 0.0));
            } else {
                half = dvec3(points.radii[i]);
            }
            builder.add(points.positions[i] - half, points.positions[i] + half, points.values[i]);
        }
        // The overshoot, measured: the Lebesgue function at random points where rays evaluate
        // (inside random tets of a mesh; in the box for scattered points), about four per
        // macrocell, at most 40,000. A point no support reaches reconstructs to 0, which its
        // macrocell's range then holds.
        const glm::uvec3 dims = builder.dims();
        const size_t cells = size_t(dims.x) * dims.y * dims.z;
        const size_t probes = std::min<size_t>(4 * cells, 40000);
        std::mt19937_64 rng(20261217);
        std::uniform_real_distribution<double> u(0.0, 1.0);
        const TetMesh& mesh = v.mesh;
        auto probe = [&]() {
            if (mesh.tets.empty())
                return v.box.lo + dvec3(u(rng), u(rng), u(rng)) * (v.box.hi - v.box.lo);
            const Tet& t = mesh.tets[std::min(size_t(u(rng) * double(mesh.tets.size())),
                                              mesh.tets.size() - 1)];
            dvec4 l(u(rng), u(rng), u(rng), u(rng));
            l /= l.x + l.y + l.z + l.w;
            return l.x * mesh.points[t[0]] + l.y * mesh.points[t[1]] + l.z * mesh.points[t[2]] +
                   l.w * mesh.points[t[3]];
        };
        double worst = 1.0;
        Progress progress("value ranges", double(probes));
        for (size_t s = 0; s < probes; ++s) {
            const dvec3 p = probe();
            double lebesgue = 1.0;
            mlsPoints(points, v.octree, mls, p, &lebesgue);
            if (lebesgue == 0.0) builder.addZero(builder.cellOf(p));
            worst = std::max(worst, lebesgue);
            if (s % 1024 == 0) progress.update(double(s));
        }
        progress.finish();
        overshoot = mls.basis == Basis::Constant ? 1.0 : kSafety * worst;
    }
    double lo = *std::min_element(points.values.begin(), points.values.end());
    double hi = *std::max_element(points.values.begin(), points.values.end());
    return std::make_shared<ValueRangeGrid>(builder.finish(overshoot, kFloatMargin * (hi - lo)));
}

std::shared_ptr<const ValueRangeGrid> buildValueRanges(const Prepared& p) {
    const ReconstructionParams& mls = p.scene.reconstruction;
    if (!p.scene.integration.skipEmpty || mls.method == Method::Analytic) return nullptr;
    if (p.irregular) return pointValueRanges(*p.irregular, mls);
    return gridValueRanges(p.grid, mls);
}

}  // namespace vmls
