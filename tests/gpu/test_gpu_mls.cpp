// GPU MLS (shaders/lib/mls_grid.glsl through the probe kernel) against analytic truth and the
// double-precision CPU reference.
#include <cmath>
#include <random>

#include "support/error_measure.h"
#include "support/test_grids.h"
#include "gpu_fixture.h"
#include "reference/mls_reference.h"
#include "render/renderer.h"

using namespace vmls;
using vmls::testing::GpuTest;
using vmls::testing::gridOf;
using vmls::testing::Quadratic;
using vmls::testing::randomPoints;
using vmls::testing::relativeError;
using vmls::testing::WorstError;

namespace {

RegularGrid marschnerLobbGrid(uint32_t n = 41) {
    return sampleMarschnerLobb(uvec3(n), dvec3(-1.0), dvec3(2.0 / (n - 1)));
}

dvec3 gradientOf(const shared::ProbeResult& r) {
    return dvec3(r.valueGradient.y, r.valueGradient.z, r.valueGradient.w);
}

bool finite(const shared::ProbeResult& r) {
    return std::isfinite(r.valueGradient.x) && std::isfinite(r.valueGradient.y) &&
           std::isfinite(r.valueGradient.z) && std::isfinite(r.valueGradient.w);
}

std::string describeCase(const ReconstructionParams& p) {
    return std::string(toString(p.basis)) + " basis, " + std::string(toString(p.weight)) + ", " +
           (p.gradient == Gradient::Analytic ? "analytic" : "approximate") + " gradient";
}

// GPU against the CPU reference at the points: worst value and relative gradient error (floor
// 0.1 as in MatchesCpuReferenceOnMarschnerLobb) and the number of differing fallback flags.
struct Agreement {
    WorstError value, gradient;
    size_t fallbackMismatch = 0, fallbacks = 0;
};

Agreement agreement(const GpuContext& ctx, const RegularGrid& g, const ReconstructionParams& params,
                    const std::vector<dvec3>& pts) {
    auto res = probeMls(ctx, g, params, pts);
    Agreement a;
    for (size_t i = 0; i < pts.size(); ++i) {
        FieldSample ref = mlsGrid(g, params, pts[i]);
        a.value.add(std::abs(double(res[i].valueGradient.x) - ref.value));
        a.gradient.add(relativeError(gradientOf(res[i]), ref.gradient, 0.1));
        a.fallbackMismatch += (res[i].flags.x != 0u) != ref.fallback;
        a.fallbacks += ref.fallback;
    }
    return a;
}

}  // namespace

class GpuMls : public GpuTest {};

TEST_F(GpuMls, LinearBasisReproducesLinearField) {
    const dvec3 a(0.5, -0.25, 0.125);
    const double b = 2.0;
    RegularGrid g = gridOf({14, 12, 10}, {-1.0, 0.5, 2.0}, {0.25, 0.25, 0.5},
                           [&](const dvec3& x) { return b + glm::dot(a, x); });
    auto pts = randomPoints(g.box(), 2000, 11);
    for (double support : {1.5, 2.0, 2.4, 3.0, 3.5, 4.0}) {
        auto res = probeMls(ctx(), g, {Basis::Linear, support}, pts);
        WorstError worst, worstGrad;
        for (size_t i = 0; i < pts.size(); ++i) {
            double truth = b + glm::dot(a, pts[i]);
            ASSERT_EQ(res[i].flags.x, 0u) << "unexpected fallback, support " << support;
            worst.add(relativeError(res[i].valueGradient.x, truth));
            worstGrad.add(relativeError(gradientOf(res[i]), a));
        }
        std::printf("support %.1f: GPU linear reproduction max rel error value %.3g, gradient %.3g\n",
                    support, worst.value(), worstGrad.value());
        // Float: the value to 1e-5 relative (2.2e-7 at most on lavapipe). The gradient, the fit's
        // slope, loses about a digit to the value and grows with the support (4.2e-7 at 1.5 to
        // 2.8e-6 at 4.0 on lavapipe): 2e-5 leaves 7x for another device's rounding, and a
        // wrong gradient (the constant fallback's is off by 100%) is far above it.
        EXPECT_LE(worst.value(), 1e-5) << "support " << support;
        EXPECT_LE(worstGrad.value(), 2e-5) << "support " << support;
    }
}

TEST_F(GpuMls, MatchesCpuReferenceOnMarschnerLobb) {
    RegularGrid g = marschnerLobbGrid();
    auto pts = randomPoints(g.box(), 10000, 5);
    for (Basis basis : {Basis::Linear, Basis::Constant}) {
        ReconstructionParams params{basis, 2.4};
        auto res = probeMls(ctx(), g, params, pts);
        WorstError worstValue, worstGrad;
        size_t fallbackMismatch = 0;
        for (size_t i = 0; i < pts.size(); ++i) {
            FieldSample ref = mlsGrid(g, params, pts[i]);
            double v = res[i].valueGradient.x;
            worstValue.add(std::abs(v - ref.value));
            // Relative to the gradient magnitude, with a floor of 1% of the field's typical
            // gradient (~10 per world unit here) where the gradient itself vanishes.
            worstGrad.add(relativeError(gradientOf(res[i]), ref.gradient, 0.1));
            fallbackMismatch += (res[i].flags.x != 0u) != ref.fallback;
        }
        EXPECT_LE(worstValue.value(), 1e-4);
        EXPECT_LE(worstGrad.value(), 1e-3);
        EXPECT_EQ(fallbackMismatch, 0u);
        std::printf("%s basis, 10000 points: max |f_gpu - f_cpu| = %.3g, max gradient rel error = %.3g\n",
                    basis == Basis::Linear ? "linear" : "constant", worstValue.value(),
                    worstGrad.value());
    }
}

TEST_F(GpuMls, AnalyticAndApproximateGradientsMatchCpu) {
    RegularGrid g = marschnerLobbGrid();
    auto pts = randomPoints(g.box(), 10000, 23);
    for (Gradient gradient : {Gradient::Approximate, Gradient::Analytic}) {
        ReconstructionParams params{Basis::Linear, 2.4, gradient};
        auto res = probeMls(ctx(), g, params, pts);
        WorstError worstValue, worstGrad;
        for (size_t i = 0; i < pts.size(); ++i) {
            FieldSample ref = mlsGrid(g, params, pts[i]);
            worstValue.add(std::abs(res[i].valueGradient.x - ref.value));
            worstGrad.add(relativeError(gradientOf(res[i]), ref.gradient, 0.1));
        }
        std::printf("%s gradient, 10000 points: GPU vs CPU max gradient rel error %.3g\n",
                    gradient == Gradient::Analytic ? "analytic" : "approximate",
                    worstGrad.value());
        EXPECT_LE(worstValue.value(), 1e-4);
        EXPECT_LE(worstGrad.value(), 1e-3);
    }
    // On a linear field both gradients are exact on the GPU too.
    RegularGrid lin;
    lin.dims = {12, 11, 10};
    lin.origin = {-1.0, 0.5, 2.0};
    lin.spacing = {0.25, 0.125, 0.5};
    const dvec3 a(0.5, -0.25, 0.125);
    for (uint32_t k = 0; k < lin.dims.z; ++k)
        for (uint32_t j = 0; j < lin.dims.y; ++j)
            for (uint32_t i = 0; i < lin.dims.x; ++i)
                lin.values.push_back(float(2.0 + glm::dot(a, lin.position(i, j, k))));
    auto lp = randomPoints(lin.box(), 1000, 29);
    for (Gradient gradient : {Gradient::Approximate, Gradient::Analytic}) {
        auto res = probeMls(ctx(), lin, {Basis::Linear, 2.4, gradient}, lp);
        WorstError worst;
        for (const auto& r : res) worst.add(relativeError(gradientOf(r), a));
        EXPECT_LE(worst.value(), 1e-4)
            << (gradient == Gradient::Analytic ? "analytic" : "approximate");
    }
}

TEST_F(GpuMls, FallbackMatchesCpuAndIsFinite) {
    RegularGrid g = marschnerLobbGrid(9);
    std::vector<dvec3> pts;
    for (uint32_t i = 0; i < 9; ++i) pts.push_back(g.position(i, (i * 3) % 9, (i * 5) % 9));
    auto more = randomPoints(g.box(), 500, 9);
    pts.insert(pts.end(), more.begin(), more.end());
    ReconstructionParams params{Basis::Linear, 1.0};
    auto res = probeMls(ctx(), g, params, pts);
    size_t fallbacks = 0;
    for (size_t i = 0; i < pts.size(); ++i) {
        FieldSample ref = mlsGrid(g, params, pts[i]);
        ASSERT_TRUE(std::isfinite(res[i].valueGradient.x));
        EXPECT_NEAR(res[i].valueGradient.x, ref.value, 1e-4);
        fallbacks += res[i].flags.x;
        if (i < 9) EXPECT_EQ(res[i].flags.x, 1u) << "grid node with support 1 must fall back";
    }
    EXPECT_GE(fallbacks, 9u);
}

TEST_F(GpuMls, QuadraticBasisReproducesQuadraticField) {
    const Quadratic field;
    RegularGrid g = gridOf({10, 9, 8}, {-1.0, 0.5, -0.5}, {0.25, 0.25, 0.5}, field);
    auto pts = randomPoints(g.box(), 2000, 43);
    for (Weight weight : {Weight::Wendland, Weight::Interpolating})
        for (Gradient gradient : {Gradient::Approximate, Gradient::Analytic})
            for (double support : {2.4, 3.0, 3.5, 4.0}) {
                ReconstructionParams params{Basis::Quadratic, support, gradient, Method::Mls,
                                            weight};
                auto res = probeMls(ctx(), g, params, pts);
                WorstError worst, worstGrad;
                for (size_t i = 0; i < pts.size(); ++i) {
                    ASSERT_EQ(res[i].flags.x, 0u) << "unexpected fallback, support " << support;
                    worst.add(relativeError(res[i].valueGradient.x, field(pts[i]), 1.0));
                    worstGrad.add(relativeError(gradientOf(res[i]), field.gradient(pts[i]), 1.0));
                }
                // Float: values to 1e-5 relative as the linear test; the gradient, a difference
                // quotient of the fit's float sums in effect, to 1e-3.
                EXPECT_LE(worst.value(), 1e-5) << describeCase(params) << ", support " << support;
                EXPECT_LE(worstGrad.value(), 1e-3)
                    << describeCase(params) << ", support " << support;
                std::printf("support %.1f, %s: GPU quadratic reproduction max rel error value "
                            "%.3g, gradient %.3g\n",
                            support, describeCase(params).c_str(), worst.value(),
                            worstGrad.value());
            }
}

TEST_F(GpuMls, QuadraticAndInterpolatingMatchCpuOnMarschnerLobb) {
    RegularGrid g = marschnerLobbGrid();
    auto pts = randomPoints(g.box(), 10000, 47);
    const ReconstructionParams cases[] = {
        {Basis::Quadratic, 2.4, Gradient::Approximate},
        {Basis::Quadratic, 2.4, Gradient::Analytic},
        {Basis::Quadratic, 3.0, Gradient::Analytic},
        {Basis::Constant, 2.4, Gradient::Analytic, Method::Mls, Weight::Interpolating},
        {Basis::Linear, 2.4, Gradient::Approximate, Method::Mls, Weight::Interpolating},
        {Basis::Linear, 2.4, Gradient::Analytic, Method::Mls, Weight::Interpolating},
        {Basis::Quadratic, 2.4, Gradient::Approximate, Method::Mls, Weight::Interpolating},
        {Basis::Quadratic, 2.4, Gradient::Analytic, Method::Mls, Weight::Interpolating},
    };
    for (const ReconstructionParams& params : cases) {
        Agreement a = agreement(ctx(), g, params, pts);
        std::printf("%s, support %.1f, 10000 points: max |f_gpu - f_cpu| = %.3g, max gradient rel "
                    "error = %.3g, %zu CPU fallbacks, %zu flag mismatches\n",
                    describeCase(params).c_str(), params.support, a.value.value(),
                    a.gradient.value(), a.fallbacks, a.fallbackMismatch);
        EXPECT_LE(a.value.value(), 1e-4) << describeCase(params);
        EXPECT_LE(a.gradient.value(), 1e-3) << describeCase(params);
        EXPECT_EQ(a.fallbackMismatch, 0u) << describeCase(params);
    }
}

TEST_F(GpuMls, QuadraticFallsBackToLinearLikeCpu) {
    // Support 1.2 around cell centres reaches only the cell's 8 corners: quadratic undetermined,
    // linear determined, so the GPU must flag a fallback and still reproduce a linear field.
    const dvec3 a(0.5, -0.25, 0.125);
    RegularGrid g = gridOf({8, 8, 8}, {-1.0, 0.5, 2.0}, {0.25, 0.25, 0.5},
                              [&](const dvec3& x) { return 2.0 + glm::dot(a, x); });
    std::mt19937 rng(53);
    std::uniform_real_distribution<double> u(-0.1, 0.1);
    std::uniform_int_distribution<int> cell(0, 6);
    std::vector<dvec3> pts;
    for (int n = 0; n < 500; ++n)
        pts.push_back(g.origin + (dvec3(cell(rng), cell(rng), cell(rng)) + 0.5 +
                                  dvec3(u(rng), u(rng), u(rng))) * g.spacing);
    for (Weight weight : {Weight::Wendland, Weight::Interpolating})
        for (Gradient gradient : {Gradient::Approximate, Gradient::Analytic}) {
            ReconstructionParams params{Basis::Quadratic, 1.2, gradient, Method::Mls, weight};
            auto res = probeMls(ctx(), g, params, pts);
            WorstError worst, worstGrad;
            size_t fallbacks = 0;
            for (size_t i = 0; i < pts.size(); ++i) {
                fallbacks += res[i].flags.x;
                worst.add(relativeError(res[i].valueGradient.x, 2.0 + glm::dot(a, pts[i])));
                worstGrad.add(relativeError(gradientOf(res[i]), a));
            }
            std::printf("quadratic, support 1.2, %s: %zu/%zu GPU fallbacks, linear field max rel "
                        "error value %.3g, gradient %.3g\n", describeCase(params).c_str(),
                        fallbacks, pts.size(), worst.value(), worstGrad.value());
            EXPECT_EQ(fallbacks, pts.size());
            EXPECT_LE(worst.value(), 1e-5);
            EXPECT_LE(worstGrad.value(), 1e-3);  // the constant fallback would be off by 100%
        }
}

TEST_F(GpuMls, InterpolatingWeightOnAndNearSamplesIsFiniteAndMatchesCpu) {
    RegularGrid g = marschnerLobbGrid(17);
    std::vector<dvec3> onNodes, nearNodes;
    std::mt19937 rng(59);
    std::normal_distribution<double> nd;
    // Every node of the grid, boundary ones included, and a point 1e-6 spacings off each.
    for (uint32_t k = 0; k < g.dims.z; ++k)
        for (uint32_t j = 0; j < g.dims.y; ++j)
            for (uint32_t i = 0; i < g.dims.x; ++i) {
                dvec3 x = g.position(i, j, k);
                onNodes.push_back(x);
                dvec3 dir = glm::normalize(dvec3(nd(rng), nd(rng), nd(rng)));
                nearNodes.push_back(glm::clamp(x + 1e-6 * dir * g.spacing, g.box().lo, g.box().hi));
            }
    for (Basis basis : {Basis::Constant, Basis::Linear, Basis::Quadratic})
        for (Gradient gradient : {Gradient::Approximate, Gradient::Analytic}) {
            ReconstructionParams params{basis, 2.4, gradient, Method::Mls, Weight::Interpolating};
            for (const auto* pts : {&onNodes, &nearNodes}) {
                auto res = probeMls(ctx(), g, params, *pts);
                size_t nonFinite = 0;
                for (const auto& r : res) nonFinite += !finite(r);
                EXPECT_EQ(nonFinite, 0u) << describeCase(params);
                // On (or within the on-sample threshold of) a node: the node's value, and the
                // gradient of the reconstruction from the other samples, on both.
                Agreement a = agreement(ctx(), g, params, *pts);
                std::printf("%s, %s: %zu non-finite; max |f_gpu - f_cpu| = %.3g, gradient rel "
                            "error %.3g\n", describeCase(params).c_str(),
                            pts == &onNodes ? "on nodes" : "1e-6 off nodes", nonFinite,
                            a.value.value(), a.gradient.value());
                EXPECT_LE(a.value.value(), 1e-4) << describeCase(params);
                EXPECT_LE(a.gradient.value(), 1e-3) << describeCase(params);
                EXPECT_EQ(a.fallbackMismatch, 0u) << describeCase(params);
            }
        }
}
