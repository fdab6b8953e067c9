// Anisotropy (issue 9): isotropic balls against ellipsoidal supports (Sec. 3.1.2, Eq. 7) on a
// stretched curvilinear grid as its aspect ratio grows. With the same neighbour count a ball
// reaches only across the thin cells, so its neighbourhood flattens to a plane or a line and the
// linear fit falls back; an ellipsoid stretches with the cells. The cost is in the octree.
#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/progress.h"
#include "points/ellipsoid_supports.h"
#include "points/octree.h"
#include "support/error_measure.h"
#include "support/stretched_grid.h"
#include "reference/mls_reference.h"
#include "studies/study.h"

namespace vmls {
namespace {

/// One support shape of the sweep: balls, or ellipsoids with an anisotropy limit.
struct Shape {
    std::string name;
    bool ellipsoids = false;
    double limit = 0.0;  // longest / shortest semi-axis at most (ellipsoids)
};

/// What one shape did on one grid.
struct ShapeResult {
    double rms = 0.0, maxError = 0.0, fallbackShare = 0.0, meanNeighbours = 0.0;
    size_t nonFinite = 0;
    OctreeStats octree;
    SupportStats supports;
    double supportMs = 0.0;
};

/// Assigns `shape` supports (c, k) to the grid's samples and evaluates linear MLS at `queries`
/// against `field`.
ShapeResult measure(const StretchedGrid& grid, const Shape& shape, double c, uint32_t k,
                    const std::vector<dvec3>& queries,
                    const std::function<double(const dvec3&)>& field) {
    ShapeResult r;
    PointSet points = grid.points;
    const double start = nowMs();
    r.supports = shape.ellipsoids
                     ? assignEllipsoids(points, grid.rings, EllipsoidParams{c, k, shape.limit})
                     : assignSupports(points, c, k);
    r.supportMs = nowMs() - start;
    const RedundantOctree tree = RedundantOctree::build(points);
    r.octree = tree.stats;
    ReconstructionParams params;  // linear basis, Wendland weight, approximate gradient
    double sum2 = 0.0;
    testing::WorstError maxError;
    size_t fallbacks = 0, neighbours = 0;
    for (const dvec3& x : queries) {
        const FieldSample s = mlsPoints(points, tree, params, x);
        if (!std::isfinite(s.value) || !std::isfinite(s.gradient.x) ||
            !std::isfinite(s.gradient.y) || !std::isfinite(s.gradient.z)) {
            ++r.nonFinite;
            continue;
        }
        const double e = s.value - field(x);
        sum2 += e * e;
        maxError.add(std::abs(e));
        fallbacks += s.fallback;
        tree.forEachCandidate(x, [&](uint32_t i) { neighbours += points.supportQ(i, x) < 1.0; });
    }
    const double n = double(queries.size());
    r.maxError = maxError.value();
    r.rms = std::sqrt(sum2 / n);
    r.fallbackShare = double(fallbacks) / n;
    r.meanNeighbours = double(neighbours) / n;
    return r;
}

/// A share in [0, 1] as "12.3%".
std::string percent(double share) { return fmt(100.0 * share) + "%"; }

}  // namespace

StudyResult studyAnisotropy(const StudyContext& c) {
    const StudyParams& p = c.params;
    p.checkKnown({"aspects", "dims", "points", "margin", "support", "neighbours",
                  "anisotropy_limits", "frequency", "seed"});
    const std::vector<double> aspects = p.numbers("aspects", {1, 2, 5, 10, 20, 50, 100});
    const std::vector<double> dimsIn = p.numbers("dims", {24, 16, 16});
    const size_t count = size_t(p.number("points", 4000));
    const double margin = p.number("margin", 2.0);
    const double support = p.number("support", 1.2);
    const double neighboursIn = p.number("neighbours", 12);
    const std::vector<double> limits = p.numbers("anisotropy_limits", {100, 10});
    const double frequency = p.number("frequency", 0.5);
    const uint32_t seed = uint32_t(p.number("seed", 9));
    if (dimsIn.size() != 3 || *std::min_element(dimsIn.begin(), dimsIn.end()) < 2.0 * margin + 2.0)
        fail(p.file.string(), ": dims must be 3 sample counts, each >= 2 margin + 2 = ",
             2.0 * margin + 2.0);
    if (count == 0) fail(p.file.string(), ": points must be > 0");
    if (!(neighboursIn >= 1.0)) fail(p.file.string(), ": neighbours must be >= 1");
    for (double a : aspects)
        if (!(a >= 1.0)) fail(p.file.string(), ": aspects must be >= 1, not ", a);
    for (double l : limits)
        if (!(l >= 1.0)) fail(p.file.string(), ": anisotropy_limits must be >= 1, not ", l);
    const uvec3 dims{uint32_t(dimsIn[0]), uint32_t(dimsIn[1]), uint32_t(dimsIn[2])};
    const uint32_t k = uint32_t(neighboursIn);

    std::vector<Shape> shapes = {{"balls", false, 0.0}};
    for (double l : limits) shapes.push_back({"ellipsoids (limit " + fmt(l) + ")", true, l});

    StudyResult out;
    Progress progress("anisotropy", double(aspects.size() * shapes.size()));
    size_t done = 0;
    // Per aspect and shape, for the findings.
    std::vector<std::vector<ShapeResult>> results(aspects.size());
    for (size_t ai = 0; ai < aspects.size(); ++ai) {
        const double aspect = aspects[ai];
        // Varies about equally per cell along each index axis: the cells are 1 x h x h with
        // h = 1 / aspect, so y and z are scaled by the aspect.
        auto field = [=](const dvec3& x) {
            return std::sin(frequency * x.x) + std::sin(frequency * aspect * x.y) +
                   std::cos(frequency * aspect * x.z);
        };
        const StretchedGrid grid = stretchedGrid(dims, aspect, field);
        const std::vector<dvec3> queries = grid.interiorPoints(count, margin, seed);
        for (const Shape& shape : shapes) {
            const ShapeResult r = measure(grid, shape, support, k, queries, field);
            results[ai].push_back(r);
            StudyTable::Row& row = out.table.add();
            row.labels = {{"shape", shape.name}};
            row.values = {{"aspect", aspect},
                          {"points", double(queries.size())},
                          {"samples", double(grid.points.size())},
                          {"rms_error", r.rms},
                          {"max_error", r.maxError},
                          {"error_ratio_to_balls", r.rms / results[ai][0].rms},
                          {"fallback_share", r.fallbackShare},
                          {"non_finite", double(r.nonFinite)},
                          {"mean_neighbours", r.meanNeighbours},
                          {"octree_bytes", double(r.octree.bytes)},
                          {"mean_leaf_list", r.octree.meanLeafList},
                          {"max_leaf_list", double(r.octree.maxLeafList)},
                          {"octree_depth", double(r.octree.depth)},
                          {"references_per_sample", r.octree.referencesPerSample},
                          {"mean_semi_axis_ratio", r.supports.meanAspect},
                          {"clamped_share",
                           double(r.supports.aspectClamped) / double(grid.points.size())},
                          {"support_ms", r.supportMs},
                          {"octree_ms", r.octree.buildMs}};
            progress.update(double(++done));
        }
    }
    progress.finish();

    out.charts = {
        {"anisotropy_rms.png", "RMS error vs aspect ratio (k = " + std::to_string(k) + ", c = " +
                                   fmt(support) + ", linear MLS)",
         "aspect", "rms_error", "shape", "", "", true, true},
        {"anisotropy_fallbacks.png", "Share of evaluations that fell back to a smaller basis",
         "aspect", "fallback_share", "shape", "", "", true, false},
        {"anisotropy_octree_bytes.png", "Redundant octree size vs aspect ratio", "aspect",
         "octree_bytes", "shape", "", "", true, true},
        {"anisotropy_leaf_list.png", "Mean octree leaf list length vs aspect ratio", "aspect",
         "mean_leaf_list", "shape", "", "", true, true},
    };

    // Findings: where balls fail, what ellipsoids cost, what the limit does.
    size_t failAt = aspects.size();
    for (size_t ai = 0; ai < aspects.size() && failAt == aspects.size(); ++ai)
        if (results[ai][0].fallbackShare > 0.01) failAt = ai;
    const size_t last = aspects.size() - 1;
    const std::string grid = std::to_string(dims.x) + "x" + std::to_string(dims.y) + "x" +
                             std::to_string(dims.z);
    out.findings.push_back(
        "Stretched curvilinear " + grid + " grid (cells 1 x h x h, h = 1/aspect), field sin(" +
        fmt(frequency) + " x) + sin(" + fmt(frequency) + " aspect y) + cos(" + fmt(frequency) +
        " aspect z), " + std::to_string(count) + " interior points, linear MLS with k = " +
        std::to_string(k) + ", c = " + fmt(support) + ". At aspect " + fmt(aspects[0]) +
        " balls and ellipsoids agree: RMS " + fmt(results[0][0].rms) + " vs " +
        fmt(results[0][1].rms) + ".");
    if (failAt < aspects.size()) {
        const ShapeResult& b = results[failAt][0];
        const ShapeResult& e = results[failAt][1];
        out.findings.push_back(
            "Balls fail from aspect " + fmt(aspects[failAt]) + " on: " +
            percent(b.fallbackShare) + " of the evaluations fall back (" +
            (failAt > 0 ? percent(results[failAt - 1][0].fallbackShare) + " at aspect " +
                              fmt(aspects[failAt - 1]) + ", where their RMS error is already " +
                              fmt(results[failAt - 1][0].rms / results[failAt - 1][1].rms) +
                              " x the ellipsoids'"
                        : std::string("first aspect")) +
            "), RMS error " + fmt(b.rms) + " against " + fmt(e.rms) + " with " +
            shapes[1].name + " (ratio " + fmt(b.rms / e.rms) + "); an evaluation sees " +
            fmt(b.meanNeighbours) + " samples in balls, " + fmt(e.meanNeighbours) +
            " in ellipsoids.");
    } else {
        out.findings.push_back("Balls never fell back on more than 1% of the evaluations up to "
                               "aspect " + fmt(aspects[last]) + ".");
    }
    {
        const ShapeResult& b = results[last][0];
        const ShapeResult& e = results[last][1];
        out.findings.push_back(
            "At aspect " + fmt(aspects[last]) + ": balls RMS " + fmt(b.rms) + " (" +
            percent(b.fallbackShare) + " fallbacks), " + shapes[1].name + " RMS " + fmt(e.rms) +
            " (" + percent(e.fallbackShare) + " fallbacks), " + fmt(b.rms / e.rms) +
            " x smaller. Ellipsoids cost " + fmt(double(e.octree.bytes) / double(b.octree.bytes)) +
            " x the octree bytes of balls (" + fmt(double(e.octree.bytes) / 1024.0) + " KiB vs " +
            fmt(double(b.octree.bytes) / 1024.0) + " KiB) and a mean leaf list of " +
            fmt(e.octree.meanLeafList) + " vs " + fmt(b.octree.meanLeafList) +
            " references (the candidates each evaluation tests).");
        double lo = 1e300, hi = 0.0, rmsLo = 1e300, rmsHi = 0.0, leafLo = 1e300, leafHi = 0.0;
        for (const auto& r : results) {
            const double ratio = double(r[1].octree.bytes) / double(r[0].octree.bytes);
            lo = std::min(lo, ratio);
            hi = std::max(hi, ratio);
            rmsLo = std::min(rmsLo, r[1].rms);
            rmsHi = std::max(rmsHi, r[1].rms);
            leafLo = std::min(leafLo, r[1].octree.meanLeafList / r[0].octree.meanLeafList);
            leafHi = std::max(leafHi, r[1].octree.meanLeafList / r[0].octree.meanLeafList);
        }
        out.findings.push_back(
            shapes[1].name + " are insensitive to the aspect: RMS " + fmt(rmsLo) + " to " +
            fmt(rmsHi) + " over the sweep (the grid is an affine stretch of the aspect-1 grid and "
            "the ellipsoids stretch with it). Their octree is " + fmt(lo) + " to " + fmt(hi) +
            " x the ball octree's bytes and its mean leaf list " + fmt(leafLo) + " to " +
            fmt(leafHi) + " x as long.");
    }
    for (size_t s = 2; s < shapes.size(); ++s) {
        // A limit: the last aspect where it is within 5% of the unlimited ellipsoids' error, and
        // what it costs at the largest aspect.
        size_t same = aspects.size();
        for (size_t ai = 0; ai < aspects.size(); ++ai) {
            if (results[ai][s].rms > 1.05 * results[ai][1].rms) break;
            same = ai;
        }
        const ShapeResult& l = results[last][s];
        const ShapeResult& e = results[last][1];
        std::string line = shapes[s].name + ": ";
        line += same == aspects.size() ? std::string("worse than the unlimited ellipsoids at every aspect")
                                       : "within 5% of the unlimited ellipsoids up to aspect " +
                                             fmt(aspects[same]);
        line += "; at aspect " + fmt(aspects[last]) + " " +
                percent(double(l.supports.aspectClamped) / (double(dims.x) * dims.y * dims.z)) +
                " of the ellipsoids are clamped, an evaluation sees " + fmt(l.meanNeighbours) +
                " samples (unlimited: " + fmt(e.meanNeighbours) + ") and the RMS error is " + fmt(l.rms) + ", " +
                fmt(l.rms / e.rms) + " x the unlimited ellipsoids' and " +
                fmt(l.rms / results[last][0].rms) + " x the balls', with " +
                percent(l.fallbackShare) + " fallbacks and " +
                fmt(double(l.octree.bytes) / 1024.0) + " KiB of octree.";
        out.findings.push_back(line);
    }
    return out;
}

}  // namespace vmls
