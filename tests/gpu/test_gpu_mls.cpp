// GPU MLS (shaders/lib/mls_grid.glsl through the probe kernel) against analytic truth and the
// double-precision CPU reference.
#include <cmath>
#include <random>

#include "gpu_fixture.h"
#include "reference/mls_reference.h"
#include "render/renderer.h"

using namespace vmls;
using vmls::testing::GpuTest;

namespace {

RegularGrid marschnerLobbGrid(uint32_t n = 41) {
    VolumeDesc desc;
    desc.dims = uvec3(n);
    desc.origin = dvec3(-1.0);
    desc.spacing = dvec3(2.0 / (n - 1));
    return loadRegularGrid(desc, "marschner_lobb.toml");
}

std::vector<dvec3> randomPoints(const Box& box, size_t n, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<dvec3> pts;
    for (size_t i = 0; i < n; ++i) pts.push_back(box.lo + dvec3(u(rng), u(rng), u(rng)) * (box.hi - box.lo));
    return pts;
}

}  // namespace

class GpuMls : public GpuTest {};

TEST_F(GpuMls, LinearBasisReproducesLinearField) {
    RegularGrid g;
    g.dims = {14, 12, 10};
    g.origin = {-1.0, 0.5, 2.0};
    g.spacing = {0.25, 0.25, 0.5};
    const dvec3 a(0.5, -0.25, 0.125);
    const double b = 2.0;
    for (uint32_t k = 0; k < g.dims.z; ++k)
        for (uint32_t j = 0; j < g.dims.y; ++j)
            for (uint32_t i = 0; i < g.dims.x; ++i)
                g.values.push_back(float(b + glm::dot(a, g.position(i, j, k))));
    auto pts = randomPoints(g.box(), 2000, 11);
    for (double support : {1.5, 2.0, 2.4, 3.0, 3.5, 4.0}) {
        auto res = probeMls(ctx(), g, {Basis::Linear, support}, pts);
        double worst = 0.0, worstGrad = 0.0;
        for (size_t i = 0; i < pts.size(); ++i) {
            double truth = b + glm::dot(a, pts[i]);
            ASSERT_EQ(res[i].flags.x, 0u) << "unexpected fallback, support " << support;
            worst = std::max(worst, std::abs(res[i].valueGradient.x - truth) / std::abs(truth));
            dvec3 grad(res[i].valueGradient.y, res[i].valueGradient.z, res[i].valueGradient.w);
            worstGrad = std::max(worstGrad, glm::length(grad - a) / glm::length(a));
        }
        EXPECT_LE(worst, 1e-5) << "support " << support;
        std::printf("support %.1f: GPU linear reproduction max rel error value %.3g, gradient %.3g\n",
                    support, worst, worstGrad);
    }
}

TEST_F(GpuMls, MatchesCpuReferenceOnMarschnerLobb) {
    RegularGrid g = marschnerLobbGrid();
    auto pts = randomPoints(g.box(), 10000, 5);
    for (Basis basis : {Basis::Linear, Basis::Constant}) {
        ReconstructionParams params{basis, 2.4};
        auto res = probeMls(ctx(), g, params, pts);
        double worstValue = 0.0, worstGrad = 0.0;
        size_t fallbackMismatch = 0;
        for (size_t i = 0; i < pts.size(); ++i) {
            FieldSample ref = mlsGrid(g, params, pts[i]);
            double v = res[i].valueGradient.x;
            dvec3 grad(res[i].valueGradient.y, res[i].valueGradient.z, res[i].valueGradient.w);
            worstValue = std::max(worstValue, std::abs(v - ref.value));
            // Relative to the gradient magnitude, with a floor of 1% of the field's typical
            // gradient (~10 per world unit here) where the gradient itself vanishes.
            double rel = glm::length(grad - ref.gradient) / std::max(glm::length(ref.gradient), 0.1);
            worstGrad = std::max(worstGrad, rel);
            fallbackMismatch += (res[i].flags.x != 0u) != ref.fallback;
        }
        EXPECT_LE(worstValue, 1e-4);
        EXPECT_LE(worstGrad, 1e-3);
        EXPECT_EQ(fallbackMismatch, 0u);
        std::printf("%s basis, 10000 points: max |f_gpu - f_cpu| = %.3g, max gradient rel error = %.3g\n",
                    basis == Basis::Linear ? "linear" : "constant", worstValue, worstGrad);
    }
}

TEST_F(GpuMls, AnalyticAndApproximateGradientsMatchCpu) {
    RegularGrid g = marschnerLobbGrid();
    auto pts = randomPoints(g.box(), 10000, 23);
    for (Gradient gradient : {Gradient::Approximate, Gradient::Analytic}) {
        ReconstructionParams params{Basis::Linear, 2.4, gradient};
        auto res = probeMls(ctx(), g, params, pts);
        double worstValue = 0.0, worstGrad = 0.0;
        for (size_t i = 0; i < pts.size(); ++i) {
            FieldSample ref = mlsGrid(g, params, pts[i]);
            dvec3 grad(res[i].valueGradient.y, res[i].valueGradient.z, res[i].valueGradient.w);
            worstValue = std::max(worstValue, std::abs(res[i].valueGradient.x - ref.value));
            worstGrad = std::max(worstGrad, glm::length(grad - ref.gradient) /
                                                std::max(glm::length(ref.gradient), 0.1));
        }
        std::printf("%s gradient, 10000 points: GPU vs CPU max gradient rel error %.3g\n",
                    gradient == Gradient::Analytic ? "analytic" : "approximate", worstGrad);
        EXPECT_LE(worstValue, 1e-4);
        EXPECT_LE(worstGrad, 1e-3);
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
        double worst = 0.0;
        for (const auto& r : res)
            worst = std::max(worst, glm::length(dvec3(r.valueGradient.y, r.valueGradient.z,
                                                      r.valueGradient.w) - a) / glm::length(a));
        EXPECT_LE(worst, 1e-4) << (gradient == Gradient::Analytic ? "analytic" : "approximate");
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
