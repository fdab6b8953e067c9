// Supports, k-nearest neighbours, the redundant octree and MLS over scattered samples on the CPU,
// against brute force and analytic truth.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "support/error_measure.h"
#include "support/test_grids.h"
#include "support/test_points.h"
#include "core/error.h"
#include "points/ellipsoid_supports.h"
#include "points/octree.h"
#include "points/point_set.h"
#include "reference/mls_reference.h"

using namespace vmls;
using vmls::testing::jitteredLattice;
using vmls::testing::makePoints;
using vmls::testing::randomPoints;
using vmls::testing::WorstError;

namespace {

std::vector<uint32_t> bruteForceNeighbours(const PointSet& p, const dvec3& x) {
    std::vector<uint32_t> out;
    for (uint32_t i = 0; i < p.size(); ++i) {
        dvec3 d = p.positions[i] - x;
        if (glm::dot(d, d) < p.radii[i] * p.radii[i]) out.push_back(i);
    }
    return out;
}

}  // namespace

TEST(KdTree, NearestMatchBruteForce) {
    PointSet p = makePoints(3000, true, 1);
    KdTree tree(p.positions);
    for (const dvec3& x : randomPoints({dvec3(0.0), dvec3(1.0)}, 300, 2)) {
        std::vector<double> all;
        for (const dvec3& q : p.positions) all.push_back(glm::dot(q - x, q - x));
        std::sort(all.begin(), all.end());
        std::vector<double> got = tree.nearestSquared(x, 12, UINT32_MAX);
        ASSERT_EQ(got.size(), 12u);
        for (int i = 0; i < 12; ++i) EXPECT_EQ(got[i], all[i]);
    }
}

TEST(Supports, KthNeighbourTimesC) {
    PointSet p = jitteredLattice(6, 0.0, 3);  // exact lattice: spacing 0.2
    SupportStats s = assignSupports(p, 1.5, 6);
    EXPECT_NEAR(s.medianNearest, 0.2, 1e-12);
    EXPECT_NEAR(p.unit, 0.2, 1e-12);
    // An interior sample's 6 nearest are its face neighbours at 0.2.
    const size_t interior = 2 + 6 * (2 + 6 * 2);
    EXPECT_NEAR(p.radii[interior], 1.5 * 0.2, 1e-12);
    PointSet dup = p;
    dup.positions[1] = dup.positions[0];
    EXPECT_NO_THROW(assignSupports(dup, 1.5, 6));  // one duplicate: its 6th neighbour is not it
    PointSet few = makePoints(5, false, 4);
    EXPECT_THROW(assignSupports(few, 1.5, 8), Error);
}

// The leaf holding x lists every sample whose support holds x (no false negatives); with the
// filter by distance the set equals brute force exactly. Three point sets of different density.
TEST(RedundantOctree, LeafListsHoldExactlyTheBruteForceNeighbours) {
    struct Case {
        const char* name;
        PointSet points;
    };
    std::vector<Case> cases;
    cases.push_back({"uniform 20000", makePoints(20000, false, 5)});
    cases.push_back({"clustered 20000", makePoints(20000, true, 6)});
    cases.push_back({"lattice 24^3", jitteredLattice(24, 0.3, 7)});
    for (Case& c : cases) {
        assignSupports(c.points, 1.2, 12);
        const std::vector<dvec3> queries = randomPoints(c.points.box(), 10000, 8);
        std::vector<std::vector<uint32_t>> expected;
        for (const dvec3& x : queries) expected.push_back(bruteForceNeighbours(c.points, x));
        // Whole leaf lists (1 sub-cell) and the sub-cell masks.
        for (uint32_t subcells : {1u, 2u, 4u}) {
            OctreeParams params;
            params.subcells = subcells;
            RedundantOctree tree = RedundantOctree::build(c.points, params);
            size_t neighbours = 0, candidates = 0;
            for (size_t q = 0; q < queries.size(); ++q) {
                const dvec3& x = queries[q];
                std::vector<uint32_t> got;
                tree.forEachCandidate(x, [&](uint32_t i) {
                    dvec3 d = c.points.positions[i] - x;
                    if (glm::dot(d, d) < c.points.radii[i] * c.points.radii[i]) got.push_back(i);
                    ++candidates;
                });
                std::sort(got.begin(), got.end());
                ASSERT_EQ(got, expected[q]) << c.name << ", " << subcells << "^3 sub-cells, at ("
                                            << x.x << ", " << x.y << ", " << x.z << ")";
                neighbours += expected[q].size();
            }
            const OctreeStats& s = tree.stats;
            const double n = double(queries.size());
            std::printf("%s, %u^3 sub-cells: %zu queries equal brute force (mean %.1f neighbours "
                        "of %.1f candidates; built mean %.1f); depth %u, %u leaves, leaf list "
                        "mean %.1f max %u, %.1f references per sample, %zu bytes, %.1f ms\n",
                        c.name, subcells, queries.size(), double(neighbours) / n,
                        double(candidates) / n, s.meanSubcellList, s.depth, s.leaves,
                        s.meanLeafList, s.maxLeafList, s.referencesPerSample, s.bytes, s.buildMs);
            EXPECT_GT(s.depth, 2u);
            if (subcells > 1) EXPECT_LT(double(candidates), 0.8 * s.meanLeafList * n) << c.name;
        }
    }
    OctreeParams bad;
    bad.subcells = 0;
    EXPECT_THROW(RedundantOctree::build(cases[0].points, bad), Error);
    // Past the references' budget the masks shrink: 4^3 sub-cells need more than the lists
    // plus 2^3 masks, so a budget between gives 2 per axis.
    OctreeParams one, two;
    one.subcells = 1;
    two.subcells = 2;
    const RedundantOctree whole = RedundantOctree::build(cases[0].points, one);
    const RedundantOctree halves = RedundantOctree::build(cases[0].points, two);
    OctreeParams tight;
    tight.maxReferences = halves.refs.size();
    EXPECT_EQ(RedundantOctree::build(cases[0].points, tight).subcells, 2u);
    tight.maxReferences = whole.refs.size();
    const RedundantOctree fallback = RedundantOctree::build(cases[0].points, tight);
    EXPECT_EQ(fallback.subcells, 1u);
    EXPECT_EQ(fallback.refs, whole.refs);
}

TEST(MlsPoints, OctreeEqualsBruteForceAndLinearFieldsAreReproduced) {
    PointSet p = jitteredLattice(14, 0.35, 9);
    assignSupports(p, 1.3, 16);
    RedundantOctree tree = RedundantOctree::build(p);
    ReconstructionParams params;  // linear, Wendland
    Box inner{dvec3(0.1), dvec3(0.9)};
    WorstError worst, worstGrad;
    size_t fallbacks = 0;
    for (Gradient gradient : {Gradient::Approximate, Gradient::Analytic}) {
        params.gradient = gradient;
        for (const dvec3& x : randomPoints(inner, 2000, 10)) {
            FieldSample a = mlsPoints(p, tree, params, x);
            FieldSample b = mlsPointsBruteForce(p, params, x);
            ASSERT_EQ(a.value, b.value);
            ASSERT_EQ(a.gradient, b.gradient);
            fallbacks += a.fallback;
            if (a.fallback) continue;
            double truth = 2.0 + 0.5 * x.x - 0.25 * x.y + 0.125 * x.z;
            worst.add(std::abs(a.value - truth));
            worstGrad.add(glm::length(a.gradient - dvec3(0.5, -0.25, 0.125)));
        }
    }
    std::printf("MLS on 14^3 jittered points: linear field max error %.3g, gradient %.3g, "
                "%zu fallbacks of 4000\n", worst.value(), worstGrad.value(), fallbacks);
    EXPECT_EQ(fallbacks, 0u);
    EXPECT_LE(worst.value(), 1e-6);  // float samples
    EXPECT_LE(worstGrad.value(), 1e-5);
}

// --- Ellipsoidal supports (Sec. 3.1.2, Eq. 7) ---

TEST(Ellipsoids, SymmetricEigenDecomposes) {
    std::mt19937 rng(21);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int trial = 0; trial < 200; ++trial) {
        glm::dmat3 b;
        for (int c = 0; c < 3; ++c)
            for (int r = 0; r < 3; ++r) b[c][r] = u(rng);
        // Symmetric with eigenvalues spread over 8 orders of magnitude at times.
        glm::dmat3 a = glm::transpose(b) * glm::dmat3(1e-8 + trial % 3, 0, 0, 0, 1, 0, 0, 0, 3) * b;
        dvec3 values;
        glm::dmat3 vectors;
        symmetricEigen(a, values, vectors);
        EXPECT_LE(values.x, values.y);
        EXPECT_LE(values.y, values.z);
        for (int e = 0; e < 3; ++e) {
            dvec3 r = a * vectors[e] - values[e] * vectors[e];
            EXPECT_LE(glm::length(r), 1e-12 * (1.0 + std::abs(values.z))) << "trial " << trial;
            EXPECT_NEAR(glm::length(vectors[e]), 1.0, 1e-12);
        }
    }
}

namespace {

double linearField(const dvec3& x) { return 1.0 + 2.0 * x.x - 3.0 * x.y + 0.5 * x.z; }
const dvec3 kLinearGradient(2.0, -3.0, 0.5);

}  // namespace

// On a 20:1 stretched grid an interior sample's ellipsoid has its long axis along the long
// cells, its axes in the ratio of the spacings, and holds about k neighbours in its own metric.
TEST(Ellipsoids, FollowTheStretchedCells) {
    auto g = vmls::testing::stretchedGrid(uvec3(14), 20.0, linearField);
    EllipsoidParams params;  // c 1.2, k 12
    SupportStats s = assignEllipsoids(g.points, g.rings, params);
    const uint32_t centre = 7 + 14 * (7 + 14 * 7);
    dvec3 values;
    glm::dmat3 axes;
    symmetricEigen(g.points.metrics[centre], values, axes);
    const double ratio = std::sqrt(values.z / values.x);  // longest over shortest semi-axis
    size_t inside = 0;
    for (uint32_t j = 0; j < g.points.size(); ++j)
        inside += j != centre && g.points.supportQ(j == centre ? 0 : centre, g.points.positions[j]) < 1.0;
    std::printf("20:1 grid: semi-axis ratio %.1f at the centre (mean aspect %.1f, max %.1f, %zu "
                "clamped), long axis (%.3f, %.3f, %.3f), %zu samples in its support, unit %.4f\n",
                ratio, s.meanAspect, s.maxAspect, s.aspectClamped, axes[0].x, axes[0].y,
                axes[0].z, inside, g.points.unit);
    EXPECT_NEAR(ratio, 20.0, 4.0);
    EXPECT_GT(std::abs(axes[0].x), 0.95);  // smallest eigenvalue of M = the long axis, along x
    EXPECT_GE(inside, 12u);
    EXPECT_LE(inside, 40u);
}

TEST(Ellipsoids, OctreeLeafListsHoldExactlyTheBruteForceNeighbours) {
    auto g = vmls::testing::stretchedGrid(uvec3(16, 20, 18), 20.0, linearField);
    assignEllipsoids(g.points, g.rings, {});
    RedundantOctree tree = RedundantOctree::build(g.points);
    Box box = g.points.box();
    size_t neighbours = 0, queries = 0;
    for (const dvec3& x : randomPoints(box, 10000, 22)) {
        std::vector<uint32_t> expected, got;
        for (uint32_t i = 0; i < g.points.size(); ++i)
            if (g.points.supportQ(i, x) < 1.0) expected.push_back(i);
        tree.forEachCandidate(x, [&](uint32_t i) {
            if (g.points.supportQ(i, x) < 1.0) got.push_back(i);
        });
        std::sort(got.begin(), got.end());
        ASSERT_EQ(got, expected) << "at (" << x.x << ", " << x.y << ", " << x.z << ")";
        neighbours += expected.size();
        ++queries;
    }
    const OctreeStats& s = tree.stats;
    std::printf("ellipsoids 16x20x18: %zu queries equal brute force (mean %.1f neighbours); depth "
                "%u, leaf list mean %.1f max %u, %.1f references per sample, %zu bytes\n",
                queries, double(neighbours) / double(queries), s.depth, s.meanLeafList,
                s.maxLeafList, s.referencesPerSample, s.bytes);
}

// Linear MLS reproduces a linear field exactly with ellipsoidal supports on a 20:1 and a 50:1
// curvilinear grid (double precision; the samples are floats of the field).
TEST(Ellipsoids, LinearMlsReproducesLinearFieldsOnStretchedCurvilinearGrids) {
    for (double aspect : {20.0, 50.0}) {
        auto g = vmls::testing::stretchedGrid(uvec3(16), aspect, linearField);
        assignEllipsoids(g.points, g.rings, {});
        RedundantOctree tree = RedundantOctree::build(g.points);
        for (Gradient gradient : {Gradient::Approximate, Gradient::Analytic}) {
            ReconstructionParams params;
            params.gradient = gradient;
            WorstError worst, worstGrad;
            size_t fallbacks = 0;
            for (const dvec3& x : g.interiorPoints(2000, 2.0, 23)) {
                FieldSample a = mlsPoints(g.points, tree, params, x);
                FieldSample b = mlsPointsBruteForce(g.points, params, x);
                ASSERT_EQ(a.value, b.value);
                fallbacks += a.fallback;
                worst.add(std::abs(a.value - linearField(x)));
                worstGrad.add(glm::length(a.gradient - kLinearGradient));
            }
            std::printf("ellipsoids, %.0f:1 grid, %s gradient: linear field max error %.3g, "
                        "gradient %.3g, %zu fallbacks of 2000\n",
                        aspect, std::string(toString(gradient)).c_str(), worst.value(),
                        worstGrad.value(), fallbacks);
            EXPECT_EQ(fallbacks, 0u);
            EXPECT_LE(worst.value(), 2e-6);  // float samples of values up to ~30
            EXPECT_LE(worstGrad.value(), 2e-3);
        }
    }
}

// A smooth field that varies about equally per cell along every index axis: ellipsoids that
// follow the cells beat balls of the same neighbour count, which reach only along the thin axes.
TEST(Ellipsoids, AnisotropicWeightsBeatBallsOfTheSameNeighbourCount) {
    const double aspect = 20.0;
    auto smooth = [&](const dvec3& x) {
        return std::sin(0.5 * x.x) + std::sin(0.5 * aspect * x.y) + std::cos(0.5 * aspect * x.z);
    };
    auto g = vmls::testing::stretchedGrid(uvec3(24, 16, 16), aspect, smooth);
    PointSet balls = g.points;
    assignSupports(balls, 1.2, 12);
    assignEllipsoids(g.points, g.rings, {});
    RedundantOctree ballTree = RedundantOctree::build(balls);
    RedundantOctree ellipsoidTree = RedundantOctree::build(g.points);
    ReconstructionParams params;
    std::vector<dvec3> queries = g.interiorPoints(4000, 2.0, 24);
    double ballSq = 0.0, ellipsoidSq = 0.0;
    size_t ballFallbacks = 0, ellipsoidFallbacks = 0;
    for (const dvec3& x : queries) {
        FieldSample b = mlsPoints(balls, ballTree, params, x);
        FieldSample e = mlsPoints(g.points, ellipsoidTree, params, x);
        ballSq += (b.value - smooth(x)) * (b.value - smooth(x));
        ellipsoidSq += (e.value - smooth(x)) * (e.value - smooth(x));
        ballFallbacks += b.fallback;
        ellipsoidFallbacks += e.fallback;
    }
    const double ballRms = std::sqrt(ballSq / double(queries.size()));
    const double ellipsoidRms = std::sqrt(ellipsoidSq / double(queries.size()));
    std::printf("%.0f:1 grid, k = 12, c = 1.2: RMS error balls %.4g (%zu fallbacks), ellipsoids "
                "%.4g (%zu fallbacks), ratio %.3f; octree bytes balls %zu, ellipsoids %zu\n",
                aspect, ballRms, ballFallbacks, ellipsoidRms, ellipsoidFallbacks,
                ellipsoidRms / ballRms, ballTree.stats.bytes, ellipsoidTree.stats.bytes);
    EXPECT_EQ(ellipsoidFallbacks, 0u);
    EXPECT_LT(ellipsoidRms, 0.25 * ballRms);
}
