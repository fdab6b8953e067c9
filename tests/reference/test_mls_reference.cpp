// CPU reference MLS and standard integrator against analytic truth.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "preint/preint_table.h"
#include "reference/mls_reference.h"
#include "reference/standard_integrator.h"

using namespace vmls;

namespace {

RegularGrid linearGrid(uvec3 dims, dvec3 origin, dvec3 spacing, dvec4 coef) {
    RegularGrid g;
    g.dims = dims;
    g.origin = origin;
    g.spacing = spacing;
    g.values.resize(size_t(dims.x) * dims.y * dims.z);
    for (uint32_t k = 0; k < dims.z; ++k)
        for (uint32_t j = 0; j < dims.y; ++j)
            for (uint32_t i = 0; i < dims.x; ++i) {
                dvec3 p = g.position(i, j, k);
                g.values[g.index(i, j, k)] = float(coef.w + glm::dot(dvec3(coef), p));
            }
    g.minValue = *std::min_element(g.values.begin(), g.values.end());
    g.maxValue = *std::max_element(g.values.begin(), g.values.end());
    return g;
}

}  // namespace

TEST(MlsReference, LinearBasisReproducesLinearFieldExactly) {
    // Coefficients exactly representable so that the float samples hold the exact field.
    dvec4 coef(0.5, -0.25, 0.125, 2.0);
    RegularGrid g = linearGrid({14, 12, 10}, {-1.0, 0.5, 2.0}, {0.25, 0.25, 0.5}, coef);
    std::mt19937 rng(7);
    Box box = g.box();
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (double support : {1.5, 2.0, 2.4, 3.0, 3.5, 4.0}) {
        double worst = 0.0, worstGrad = 0.0;
        for (int n = 0; n < 500; ++n) {
            dvec3 x = box.lo + dvec3(u(rng), u(rng), u(rng)) * (box.hi - box.lo);
            FieldSample m = mlsGrid(g, {Basis::Linear, support}, x);
            double truth = coef.w + glm::dot(dvec3(coef), x);
            ASSERT_FALSE(m.fallback) << "support " << support << " at " << x.x << "," << x.y << "," << x.z;
            worst = std::max(worst, std::abs(m.value - truth) / std::abs(truth));
            worstGrad = std::max(worstGrad, glm::length(m.gradient - dvec3(coef)) / glm::length(dvec3(coef)));
        }
        EXPECT_LE(worst, 1e-9) << "support " << support;
        EXPECT_LE(worstGrad, 1e-9) << "support " << support;
    }
}

TEST(MlsReference, ConstantBasisReproducesConstants) {
    RegularGrid g = linearGrid({8, 8, 8}, dvec3(0.0), dvec3(1.0), {0.0, 0.0, 0.0, 3.0});
    FieldSample m = mlsGrid(g, {Basis::Constant, 2.0}, {3.3, 4.1, 2.7});
    EXPECT_NEAR(m.value, 3.0, 1e-12);
    EXPECT_NEAR(glm::length(m.gradient), 0.0, 1e-12);
    EXPECT_FALSE(m.fallback);
}

TEST(MlsReference, UndeterminedNeighbourhoodFallsBackNeverNaN) {
    // Support 1 at a grid node: only the node itself has weight > 0, so the linear basis is
    // undetermined; the result must be the constant fit (the node value), flagged.
    RegularGrid g = linearGrid({6, 6, 6}, dvec3(0.0), dvec3(1.0), {1.0, 2.0, 3.0, 0.0});
    FieldSample m = mlsGrid(g, {Basis::Linear, 1.0}, {2.0, 3.0, 1.0});
    EXPECT_TRUE(m.fallback);
    EXPECT_NEAR(m.value, 2.0 + 6.0 + 3.0, 1e-12);
    EXPECT_TRUE(std::isfinite(m.gradient.x));
    // Slightly off the node along x only: neighbours are collinear, still undetermined.
    FieldSample c = mlsGrid(g, {Basis::Linear, 1.0}, {2.5, 3.0, 1.0});
    EXPECT_TRUE(c.fallback);
    EXPECT_TRUE(std::isfinite(c.value));
}

TEST(StandardIntegrator, ConstantSlabGivesExpMinusTauL) {
    // A constant volume: every interval, clipped or not, must give transmittance exp(-tau * L).
    const double tau = 0.35;
    RegularGrid g = linearGrid({9, 7, 6}, {0.0, 0.0, 0.0}, {0.5, 0.5, 0.5}, {0.0, 0.0, 0.0, 0.5});
    TransferFunction tf({{0.0, dvec3(1.0, 0.5, 0.25), tau}, {1.0, dvec3(1.0, 0.5, 0.25), tau}},
                        {0.0, 1.0});
    StandardSettings settings{0.7, 1.0};
    PreintTables tables = buildPreintTables(tf, 16, standardLengths(settings.step), 0.01);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Box box = g.box();
    double worst = 0.0;
    int hits = 0;
    for (int n = 0; n < 300; ++n) {
        dvec3 eye(-3.0 + u(rng), -2.5 + u(rng), 5.0 + u(rng));
        dvec3 target = box.lo + (0.5 + 0.5 * dvec3(u(rng), u(rng), u(rng))) * (box.hi - box.lo);
        dvec3 dir = glm::normalize(target - eye);
        double t0, t1;
        if (!intersectBox(box, eye, dir, t0, t1)) continue;
        ++hits;
        RayResult r = integrateStandard(g, {Basis::Linear, 2.0}, tables, settings, Lighting{}, eye, dir);
        double expected = std::exp(-tau * (t1 - t0) / g.unit());
        worst = std::max(worst, std::abs((1.0 - r.color.w) - expected));
        EXPECT_NEAR(r.color.x, (1.0 - expected) * 1.0, 1e-5);
        EXPECT_NEAR(r.color.z, (1.0 - expected) * 0.25, 1e-5);
    }
    EXPECT_GT(hits, 200);
    EXPECT_LE(worst, 1e-5);
    std::printf("constant slab, CPU reference: max |T - exp(-tau l)| = %.3g over %d rays\n", worst, hits);
}

TEST(StandardIntegrator, EvaluationsAreDistinctIntervalEnds) {
    RegularGrid g = linearGrid({11, 11, 11}, dvec3(0.0), dvec3(1.0), {0.05, 0.0, 0.0, 0.0});
    TransferFunction tf({{0.0, dvec3(1.0), 0.0}, {1.0, dvec3(1.0), 0.01}}, {0.0, 1.0});
    StandardSettings settings{0.5, 0.99};
    PreintTables tables = buildPreintTables(tf, 16, standardLengths(settings.step), 0.01);
    // Axis-aligned ray from x = -2.25 through the box [0, 10]: it enters at t = 2.25 and leaves
    // at t = 12.25; samples sit at t = k * 0.5, so inside are t = 2.5 ... 12.0 (20 samples), and
    // the entry and exit points end the clipped first and last intervals.
    dvec3 eye(-2.25, 5.0, 5.0);
    RayResult r = integrateStandard(g, {Basis::Linear, 2.0}, tables, settings, Lighting{}, eye, {1.0, 0.0, 0.0});
    EXPECT_EQ(r.evaluations, 1u + 20u + 1u);
}

TEST(MlsReference, AnalyticGradientMatchesCentralDifferences) {
    VolumeDesc desc;
    RegularGrid g = loadRegularGrid(desc, "ml.toml");
    std::mt19937 rng(17);
    std::uniform_real_distribution<double> u(-0.85, 0.85);
    for (Basis basis : {Basis::Linear, Basis::Constant}) {
        ReconstructionParams params{basis, 2.4, Gradient::Analytic};
        double worst = 0.0, worstApprox = 0.0;
        for (int n = 0; n < 400; ++n) {
            dvec3 x(u(rng), u(rng), u(rng));
            const double h = 1e-5;  // world units; f is C^3, so central differences are O(h^2)
            dvec3 fd;
            for (int a = 0; a < 3; ++a) {
                dvec3 e(0.0);
                e[a] = h;
                fd[a] = (mlsGrid(g, params, x + e).value - mlsGrid(g, params, x - e).value) / (2 * h);
            }
            FieldSample m = mlsGrid(g, params, x);
            double scale = std::max(glm::length(fd), 0.1);
            worst = std::max(worst, glm::length(m.gradient - fd) / scale);
            FieldSample approx = mlsGrid(g, {basis, 2.4, Gradient::Approximate}, x);
            worstApprox = std::max(worstApprox, glm::length(approx.gradient - fd) / scale);
        }
        std::printf("%s basis: analytic gradient vs central differences max rel error %.3g "
                    "(approximate gradient: %.3g)\n", basis == Basis::Linear ? "linear" : "constant",
                    worst, worstApprox);
        EXPECT_LE(worst, 1e-4);
        if (basis == Basis::Linear) EXPECT_GT(worstApprox, 1e-2);  // Eq. 10 really is approximate
    }
}

TEST(MlsReference, ApproximateGradientIsExactOnLinearFields) {
    dvec4 coef(0.5, -0.25, 0.125, 2.0);
    // Spacings and coefficients exactly representable, so the float samples hold the exact field.
    RegularGrid g = linearGrid({12, 11, 10}, {-1.0, 0.5, 2.0}, {0.25, 0.125, 0.5}, coef);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    Box box = g.box();
    for (Gradient gradient : {Gradient::Approximate, Gradient::Analytic})
        for (int n = 0; n < 300; ++n) {
            dvec3 x = box.lo + dvec3(u(rng), u(rng), u(rng)) * (box.hi - box.lo);
            FieldSample m = mlsGrid(g, {Basis::Linear, 2.4, gradient}, x);
            EXPECT_LE(glm::length(m.gradient - dvec3(coef)), 1e-9 * glm::length(dvec3(coef)));
        }
}
