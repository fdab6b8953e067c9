// The redundant octree and MLS over scattered samples on the GPU (shaders/lib/mls_grid.glsl with
// kNeighbours = 1) against brute force and the double-precision CPU reference.
#include <algorithm>
#include <cmath>

#include "support/error_measure.h"
#include "support/test_grids.h"
#include "support/test_points.h"
#include "gpu_fixture.h"
#include "points/ellipsoid_supports.h"
#include "reference/mls_reference.h"
#include "render/renderer.h"

using namespace vmls;
using vmls::testing::GpuTest;
using vmls::testing::jitteredLattice;
using vmls::testing::makePoints;
using vmls::testing::randomPoints;
using vmls::testing::relativeError;
using vmls::testing::WorstError;

class GpuPointSamples : public GpuTest {};

namespace {

struct QueryCheck {
    size_t exact = 0, ties = 0, wrong = 0;
};

// Compares the GPU's neighbour sets with brute force over p.supportQ: a set is wrong unless it
// equals brute force after removing the samples with |q - 1| < tie (float vs double membership).
QueryCheck checkQueries(const PointSet& p, const std::vector<dvec3>& queries,
                        const std::vector<std::vector<uint32_t>>& gpu, double tie) {
    QueryCheck c;
    for (size_t q = 0; q < queries.size(); ++q) {
        std::vector<uint32_t> got = gpu[q];
        std::sort(got.begin(), got.end());
        std::vector<uint32_t> expected, ambiguous;
        for (uint32_t i = 0; i < p.size(); ++i) {
            const double s = p.supportQ(i, queries[q]);
            if (std::abs(s - 1.0) < tie) ambiguous.push_back(i);
            else if (s < 1.0) expected.push_back(i);
        }
        std::vector<uint32_t> unambiguousGot;
        std::set_difference(got.begin(), got.end(), ambiguous.begin(), ambiguous.end(),
                            std::back_inserter(unambiguousGot));
        if (unambiguousGot != expected) ++c.wrong;
        else if (ambiguous.empty()) ++c.exact;
        else ++c.ties;
    }
    return c;
}

}  // namespace

// Every neighbour set the GPU finds equals brute force, except where a sample's distance is
// within float rounding of its radius (counted separately: float vs double membership).
TEST_F(GpuPointSamples, OctreeQueriesEqualBruteForce) {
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
        std::vector<dvec3> queries = randomPoints(c.points.box(), 10000, 8);
        const QueryCheck r = checkQueries(c.points, queries, probeOctree(ctx(), c.points, tree, queries), 1e-5);
        std::printf("%s: GPU octree query = brute force at %zu of %zu points (%zu more with a "
                    "sample within 1e-5 of its radius), %zu wrong\n",
                    c.name, r.exact, queries.size(), r.ties, r.wrong);
        EXPECT_EQ(r.wrong, 0u) << c.name;
    }
}

TEST_F(GpuPointSamples, MlsMatchesCpuAndReproducesLinearFields) {
    PointSet p = jitteredLattice(16, 0.35, 9);
    assignSupports(p, 1.3, 16);
    RedundantOctree tree = RedundantOctree::build(p);
    Box inner{dvec3(0.1), dvec3(0.9)};
    std::vector<dvec3> queries = randomPoints(inner, 10000, 12);
    for (Basis basis : {Basis::Linear, Basis::Constant, Basis::Quadratic}) {
        for (Gradient gradient : {Gradient::Approximate, Gradient::Analytic}) {
            ReconstructionParams params;
            params.basis = basis;
            params.gradient = gradient;
            auto gpu = probeMlsPoints(ctx(), p, tree, params, queries);
            WorstError worstValue, worstGrad, worstTruth;
            size_t mismatch = 0;
            for (size_t i = 0; i < queries.size(); ++i) {
                FieldSample ref = mlsPoints(p, tree, params, queries[i]);
                dvec3 g(gpu[i].valueGradient.y, gpu[i].valueGradient.z, gpu[i].valueGradient.w);
                worstValue.add(std::abs(gpu[i].valueGradient.x - ref.value));
                worstGrad.add(relativeError(g, ref.gradient, 0.1));
                mismatch += (gpu[i].flags.x != 0u) != ref.fallback;
                if (basis != Basis::Constant) {
                    const dvec3& x = queries[i];
                    double truth = 2.0 + 0.5 * x.x - 0.25 * x.y + 0.125 * x.z;
                    worstTruth.add(std::abs(gpu[i].valueGradient.x - truth));
                }
            }
            std::printf("points, %s basis, %s gradient: GPU vs CPU max |df| %.3g, gradient rel "
                        "%.3g, fallback mismatches %zu; GPU vs linear truth %.3g\n",
                        std::string(toString(basis)).c_str(),
                        std::string(toString(gradient)).c_str(), worstValue.value(),
                        worstGrad.value(), mismatch, worstTruth.value());
            // The quadratic system (moments up to degree 4) loses about a digit more in float.
            const bool quadratic = basis == Basis::Quadratic;
            EXPECT_LE(worstValue.value(), 1e-4);
            EXPECT_LE(worstGrad.value(), quadratic ? 3e-3 : 1e-3);
            EXPECT_EQ(mismatch, 0u);
            if (basis != Basis::Constant)
                EXPECT_LE(worstTruth.value(), quadratic ? 5e-5 : 1e-5);
        }
    }
}

namespace {

double linearField(const dvec3& x) { return 1.0 + 2.0 * x.x - 3.0 * x.y + 0.5 * x.z; }

}  // namespace

// Ellipsoidal supports (Eq. 7) on a 20:1 curvilinear grid: the GPU's neighbour sets equal brute
// force (up to float ties at q = 1).
TEST_F(GpuPointSamples, EllipsoidOctreeQueriesEqualBruteForce) {
    auto g = vmls::testing::stretchedGrid(uvec3(16, 20, 18), 20.0, linearField);
    assignEllipsoids(g.points, g.rings, {});
    RedundantOctree tree = RedundantOctree::build(g.points);
    std::vector<dvec3> queries = randomPoints(g.points.box(), 10000, 31);
    const QueryCheck r = checkQueries(g.points, queries, probeOctree(ctx(), g.points, tree, queries), 1e-4);
    std::printf("ellipsoids, 20:1 grid: GPU octree query = brute force at %zu of %zu points (%zu "
                "more with q within 1e-4 of 1), %zu wrong\n", r.exact, queries.size(), r.ties, r.wrong);
    EXPECT_EQ(r.wrong, 0u);
}

// GPU MLS with ellipsoids matches the CPU reference for every basis and gradient, and linear MLS
// reproduces a linear field on 20:1 and 50:1 curvilinear grids in float.
TEST_F(GpuPointSamples, EllipsoidMlsMatchesCpuAndReproducesLinearFields) {
    for (double aspect : {20.0, 50.0}) {
        auto g = vmls::testing::stretchedGrid(uvec3(16), aspect, linearField);
        assignEllipsoids(g.points, g.rings, {});
        RedundantOctree tree = RedundantOctree::build(g.points);
        std::vector<dvec3> queries = g.interiorPoints(5000, 2.0, 32);
        for (Basis basis : {Basis::Linear, Basis::Constant, Basis::Quadratic}) {
            for (Gradient gradient : {Gradient::Approximate, Gradient::Analytic}) {
                ReconstructionParams params;
                params.basis = basis;
                params.gradient = gradient;
                auto gpu = probeMlsPoints(ctx(), g.points, tree, params, queries);
                WorstError worstValue, worstGrad, worstTruth;
                size_t mismatch = 0;
                for (size_t i = 0; i < queries.size(); ++i) {
                    FieldSample ref = mlsPoints(g.points, tree, params, queries[i]);
                    dvec3 gr(gpu[i].valueGradient.y, gpu[i].valueGradient.z, gpu[i].valueGradient.w);
                    worstValue.add(std::abs(gpu[i].valueGradient.x - ref.value));
                    worstGrad.add(relativeError(gr, ref.gradient, 0.1));
                    mismatch += (gpu[i].flags.x != 0u) != ref.fallback;
                    if (basis != Basis::Constant)
                        worstTruth.add(std::abs(gpu[i].valueGradient.x - linearField(queries[i])));
                }
                std::printf("ellipsoids %.0f:1, %s basis, %s gradient: GPU vs CPU max |df| %.3g, "
                            "gradient rel %.3g, fallback mismatches %zu; GPU vs linear truth "
                            "%.3g\n", aspect, std::string(toString(basis)).c_str(),
                            std::string(toString(gradient)).c_str(), worstValue.value(),
                            worstGrad.value(), mismatch, worstTruth.value());
                // Values span about 35. The quadratic basis sees only ~3 samples along the long
                // axis of an ellipsoid, so its 10 x 10 system is poorly conditioned and float
                // keeps about 4 digits (1e-4 of the range); its analytic gradient (through
                // z = A^-1 e0) is not checked here.
                const bool quadratic = basis == Basis::Quadratic;
                EXPECT_LE(worstValue.value(), quadratic ? 5e-3 : 5e-5);
                if (!quadratic || gradient == Gradient::Approximate)
                    EXPECT_LE(worstGrad.value(), quadratic ? 1e-2 : 3e-4);
                EXPECT_EQ(mismatch, 0u);
                if (basis != Basis::Constant)
                    EXPECT_LE(worstTruth.value(), quadratic ? 5e-3 : 5e-5);
            }
        }
    }
}
