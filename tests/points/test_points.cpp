// Supports, k-nearest neighbours, the redundant octree and MLS over scattered samples on the CPU,
// against brute force and analytic truth.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "common/test_grids.h"
#include "common/test_points.h"
#include "core/error.h"
#include "points/octree.h"
#include "points/point_set.h"
#include "reference/mls_reference.h"

using namespace vmls;
using vmls::testing::jitteredLattice;
using vmls::testing::makePoints;
using vmls::testing::randomPoints;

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
        RedundantOctree tree = RedundantOctree::build(c.points);
        size_t checked = 0, neighbours = 0;
        for (const dvec3& x : randomPoints(c.points.box(), 10000, 8)) {
            std::vector<uint32_t> expected = bruteForceNeighbours(c.points, x);
            std::vector<uint32_t> got;
            for (uint32_t i : tree.leafList(x)) {
                dvec3 d = c.points.positions[i] - x;
                if (glm::dot(d, d) < c.points.radii[i] * c.points.radii[i]) got.push_back(i);
            }
            std::sort(got.begin(), got.end());
            ASSERT_EQ(got, expected) << c.name << " at (" << x.x << ", " << x.y << ", " << x.z << ")";
            ++checked;
            neighbours += expected.size();
        }
        const OctreeStats& s = tree.stats;
        std::printf("%s: %zu queries equal brute force (mean %.1f neighbours); depth %u, %u leaves, "
                    "leaf list mean %.1f max %u, %.1f references per sample, %zu bytes, %.1f ms\n",
                    c.name, checked, double(neighbours) / double(checked), s.depth, s.leaves,
                    s.meanLeafList, s.maxLeafList, s.referencesPerSample, s.bytes, s.buildMs);
        EXPECT_GT(s.depth, 2u);
    }
}

TEST(MlsPoints, OctreeEqualsBruteForceAndLinearFieldsAreReproduced) {
    PointSet p = jitteredLattice(14, 0.35, 9);
    assignSupports(p, 1.3, 16);
    RedundantOctree tree = RedundantOctree::build(p);
    ReconstructionParams params;  // linear, Wendland
    Box inner{dvec3(0.1), dvec3(0.9)};
    double worst = 0.0, worstGrad = 0.0;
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
            worst = std::max(worst, std::abs(a.value - truth));
            worstGrad = std::max(worstGrad, glm::length(a.gradient - dvec3(0.5, -0.25, 0.125)));
        }
    }
    std::printf("MLS on 14^3 jittered points: linear field max error %.3g, gradient %.3g, "
                "%zu fallbacks of 4000\n", worst, worstGrad, fallbacks);
    EXPECT_EQ(fallbacks, 0u);
    EXPECT_LE(worst, 1e-6);  // float samples
    EXPECT_LE(worstGrad, 1e-5);
}
