// CPU reference MLS and standard integrator against analytic truth.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "support/error_measure.h"
#include "support/test_settings.h"
#include "support/test_grids.h"
#include "preint/preint_table.h"
#include "reference/mls_reference.h"
#include "reference/standard_integrator.h"

using namespace vmls;
using vmls::testing::Quadratic;
using vmls::testing::marschnerLobbGrid;
using vmls::testing::relativeError;
using vmls::testing::standardSettings;
using vmls::testing::WorstError;

namespace {

RegularGrid linearGrid(uvec3 dims, dvec3 origin, dvec3 spacing, dvec4 coef) {
    return vmls::testing::gridOf(dims, origin, spacing,
                                 [&](dvec3 p) { return coef.w + glm::dot(dvec3(coef), p); });
}

// A grid sampling field(x); every sample must be exact in float so that reproduction tests can
// ask for double-precision agreement.
template <typename F>
RegularGrid fieldGrid(uvec3 dims, dvec3 origin, dvec3 spacing, F&& field) {
    return vmls::testing::gridOf(dims, origin, spacing, [&](dvec3 p) {
        double v = field(p);
        EXPECT_EQ(double(float(v)), v) << "sample not exact in float";
        return v;
    });
}

RegularGrid quadraticGrid(const Quadratic& q) {
    return fieldGrid({10, 9, 8}, {-1.0, 0.5, -0.5}, {0.25, 0.25, 0.5}, q);
}

// Samples uniformly random in [0, 1): non-smooth data.
RegularGrid randomGrid(uvec3 dims, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    return fieldGrid(dims, dvec3(0.0), dvec3(0.5), [&](const dvec3&) { return double(u(rng)); });
}

const char* name(Basis b) { return toString(b).data(); }
const char* name(Weight w) { return toString(w).data(); }

}  // namespace

TEST(MlsReference, LinearBasisReproducesLinearFieldExactly) {
    // Coefficients exactly representable so that the float samples hold the exact field.
    dvec4 coef(0.5, -0.25, 0.125, 2.0);
    RegularGrid g = linearGrid({14, 12, 10}, {-1.0, 0.5, 2.0}, {0.25, 0.25, 0.5}, coef);
    std::mt19937 rng(7);
    Box box = g.box();
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (double support : {1.5, 2.0, 2.4, 3.0, 3.5, 4.0}) {
        WorstError worst, worstGrad;
        for (int n = 0; n < 500; ++n) {
            dvec3 x = box.lo + dvec3(u(rng), u(rng), u(rng)) * (box.hi - box.lo);
            FieldSample m = mlsGrid(g, {Basis::Linear, support}, x);
            double truth = coef.w + glm::dot(dvec3(coef), x);
            ASSERT_FALSE(m.fallback) << "support " << support << " at " << x.x << "," << x.y << "," << x.z;
            worst.add(relativeError(m.value, truth));
            worstGrad.add(relativeError(m.gradient, dvec3(coef)));
        }
        EXPECT_LE(worst.value(), 1e-9) << "support " << support;
        EXPECT_LE(worstGrad.value(), 1e-9) << "support " << support;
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
    IntegratorSettings settings = standardSettings(0.7, 1.0);
    PreintTables tables = buildPreintTables(tf, 16, standardLengths(settings.integration.step), 0.01);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Box box = g.box();
    WorstError worst;
    int hits = 0;
    for (int n = 0; n < 300; ++n) {
        dvec3 eye(-3.0 + u(rng), -2.5 + u(rng), 5.0 + u(rng));
        dvec3 target = box.lo + (0.5 + 0.5 * dvec3(u(rng), u(rng), u(rng))) * (box.hi - box.lo);
        dvec3 dir = glm::normalize(target - eye);
        double t0, t1;
        if (!intersectBox(box, eye, dir, t0, t1)) continue;
        ++hits;
        RayResult r = integrateStandard(gridField(g, {Basis::Linear, 2.0}), tables, settings, eye, dir);
        double expected = std::exp(-tau * (t1 - t0) / g.unit());
        worst.add(std::abs((1.0 - r.color.w) - expected));
        EXPECT_NEAR(r.color.x, (1.0 - expected) * 1.0, 1e-5);
        EXPECT_NEAR(r.color.z, (1.0 - expected) * 0.25, 1e-5);
    }
    EXPECT_GT(hits, 200);
    EXPECT_LE(worst.value(), 1e-5);
    std::printf("constant slab, CPU reference: max |T - exp(-tau l)| = %.3g over %d rays\n",
                worst.value(), hits);
}

TEST(StandardIntegrator, EvaluationsAreDistinctIntervalEnds) {
    RegularGrid g = linearGrid({11, 11, 11}, dvec3(0.0), dvec3(1.0), {0.05, 0.0, 0.0, 0.0});
    TransferFunction tf({{0.0, dvec3(1.0), 0.0}, {1.0, dvec3(1.0), 0.01}}, {0.0, 1.0});
    IntegratorSettings settings = standardSettings(0.5, 0.99);
    PreintTables tables = buildPreintTables(tf, 16, standardLengths(settings.integration.step), 0.01);
    // Axis-aligned ray from x = -2.25 through the box [0, 10]: it enters at t = 2.25 and leaves
    // at t = 12.25; samples sit at t = k * 0.5, so inside are t = 2.5 ... 12.0 (20 samples), and
    // the entry and exit points end the clipped first and last intervals.
    dvec3 eye(-2.25, 5.0, 5.0);
    RayResult r = integrateStandard(gridField(g, {Basis::Linear, 2.0}), tables, settings, eye,
                                    {1.0, 0.0, 0.0});
    EXPECT_EQ(r.evaluations, 1u + 20u + 1u);
}

TEST(MlsReference, AnalyticGradientMatchesCentralDifferences) {
    RegularGrid g = marschnerLobbGrid();
    std::mt19937 rng(17);
    std::uniform_real_distribution<double> u(-0.85, 0.85);
    for (Basis basis : {Basis::Linear, Basis::Constant}) {
        ReconstructionParams params{basis, 2.4, Gradient::Analytic};
        WorstError worst, worstApprox;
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
            worst.add(glm::length(m.gradient - fd) / scale);
            FieldSample approx = mlsGrid(g, {basis, 2.4, Gradient::Approximate}, x);
            worstApprox.add(glm::length(approx.gradient - fd) / scale);
        }
        std::printf("%s basis: analytic gradient vs central differences max rel error %.3g "
                    "(approximate gradient: %.3g)\n", basis == Basis::Linear ? "linear" : "constant",
                    worst.value(), worstApprox.value());
        EXPECT_LE(worst.value(), 1e-4);
        if (basis == Basis::Linear)
            EXPECT_GT(worstApprox.value(), 1e-2);  // Eq. 10 really is approximate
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

TEST(MlsReference, QuadraticBasisReproducesQuadraticFieldExactly) {
    const Quadratic field;
    RegularGrid g = quadraticGrid(field);
    std::mt19937 rng(41);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    Box box = g.box();
    for (Weight weight : {Weight::Wendland, Weight::Interpolating})
        for (double support : {2.4, 3.0, 3.5, 4.0}) {
            WorstError worst, worstApprox, worstAnalytic;
            for (int n = 0; n < 300; ++n) {
                dvec3 x = box.lo + dvec3(u(rng), u(rng), u(rng)) * (box.hi - box.lo);
                double truth = field(x);
                dvec3 grad = field.gradient(x);
                double gradScale = std::max(glm::length(grad), 1.0);
                for (Gradient gradient : {Gradient::Approximate, Gradient::Analytic}) {
                    FieldSample m =
                        mlsGrid(g, {Basis::Quadratic, support, gradient, Method::Mls, weight}, x);
                    ASSERT_FALSE(m.fallback) << "support " << support << " at " << x.x << ","
                                             << x.y << "," << x.z;
                    worst.add(relativeError(m.value, truth, 1.0));
                    double e = glm::length(m.gradient - grad) / gradScale;
                    (gradient == Gradient::Analytic ? worstAnalytic : worstApprox).add(e);
                }
            }
            std::printf("quadratic basis, %s, support %.1f: quadratic field max rel error value "
                        "%.3g, approximate gradient %.3g, analytic gradient %.3g\n",
                        name(weight), support, worst.value(), worstApprox.value(),
                        worstAnalytic.value());
            EXPECT_LE(worst.value(), 1e-9) << "support " << support;
            EXPECT_LE(worstApprox.value(), 1e-9) << "support " << support;
            EXPECT_LE(worstAnalytic.value(), 1e-9) << "support " << support;
        }
    // Negative control: the linear basis does not reproduce it.
    FieldSample lin = mlsGrid(g, {Basis::Linear, 2.4}, {0.1, 1.3, 0.6});
    EXPECT_GT(std::abs(lin.value - field({0.1, 1.3, 0.6})), 1e-3);
}

TEST(MlsReference, QuadraticFallsBackToLinearNotConstant) {
    // Support 1.2 around a cell centre reaches only the 8 corners of the cell: the quadratic
    // basis (10 terms) is undetermined, the linear one is not. The fallback must be linear: it
    // reproduces a linear field exactly, value and gradient, which the constant one cannot.
    dvec4 coef(0.5, -0.25, 0.125, 2.0);
    RegularGrid g = linearGrid({8, 8, 8}, {-1.0, 0.5, 2.0}, {0.25, 0.25, 0.5}, coef);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-0.1, 0.1);
    std::uniform_int_distribution<int> cell(0, 6);
    for (double support : {1.0, 1.1, 1.2})
        for (Weight weight : {Weight::Wendland, Weight::Interpolating})
            for (Gradient gradient : {Gradient::Approximate, Gradient::Analytic}) {
                WorstError worst, worstGrad;
                int fallbacks = 0;
                for (int n = 0; n < 200; ++n) {
                    dvec3 gc = dvec3(cell(rng), cell(rng), cell(rng)) + 0.5 +
                               dvec3(u(rng), u(rng), u(rng));
                    dvec3 x = g.origin + gc * g.spacing;
                    FieldSample m =
                        mlsGrid(g, {Basis::Quadratic, support, gradient, Method::Mls, weight}, x);
                    double truth = coef.w + glm::dot(dvec3(coef), x);
                    fallbacks += m.fallback;
                    worst.add(relativeError(m.value, truth));
                    worstGrad.add(relativeError(m.gradient, dvec3(coef)));
                }
                EXPECT_EQ(fallbacks, 200) << "support " << support;
                EXPECT_LE(worst.value(), 1e-9) << "support " << support << " " << name(weight);
                EXPECT_LE(worstGrad.value(), 1e-9) << "support " << support << " " << name(weight);
                if (support == 1.2)
                    std::printf("quadratic, support 1.2, %s, %s gradient: %d/200 fallbacks, "
                                "linear field max rel error value %.3g, gradient %.3g\n",
                                name(weight),
                                gradient == Gradient::Analytic ? "analytic" : "approximate",
                                fallbacks, worst.value(), worstGrad.value());
            }
    // Where even the linear basis is undetermined (a node, support 1: the node alone) the
    // fallback is the constant basis.
    FieldSample node = mlsGrid(g, {Basis::Quadratic, 1.0}, g.position(3, 4, 5));
    EXPECT_TRUE(node.fallback);
    EXPECT_NEAR(node.value, double(g.values[g.index(3, 4, 5)]), 1e-12);
}

TEST(MlsReference, InterpolatingWeightIsExactOnSamples) {
    RegularGrid g = randomGrid({9, 8, 7}, 13);
    for (Basis basis : {Basis::Constant, Basis::Linear, Basis::Quadratic})
        for (Gradient gradient : {Gradient::Approximate, Gradient::Analytic})
            for (double support : {1.5, 2.4, 3.5}) {
                size_t exact = 0, nodes = 0;
                WorstError wendlandWorst;
                for (uint32_t k = 0; k < g.dims.z; ++k)
                    for (uint32_t j = 0; j < g.dims.y; ++j)
                        for (uint32_t i = 0; i < g.dims.x; ++i) {
                            dvec3 x = g.position(i, j, k);
                            double f = double(g.values[g.index(i, j, k)]);
                            FieldSample m = mlsGrid(g, {basis, support, gradient, Method::Mls,
                                                        Weight::Interpolating}, x);
                            ++nodes;
                            exact += m.value == f;
                            ASSERT_TRUE(std::isfinite(m.gradient.x) &&
                                        std::isfinite(m.gradient.y) && std::isfinite(m.gradient.z));
                            FieldSample w = mlsGrid(g, {basis, support, gradient}, x);
                            wendlandWorst.add(std::abs(w.value - f));
                        }
                EXPECT_EQ(exact, nodes) << name(basis) << " support " << support;
                // Negative control: the Wendland weight approximates.
                EXPECT_GT(wendlandWorst.value(), 1e-2) << name(basis) << " support " << support;
                if (gradient == Gradient::Analytic && support == 2.4)
                    std::printf("%s basis, interpolating, support 2.4: %zu/%zu nodes exact "
                                "(wendland: max |f - f_i| = %.3g)\n",
                                name(basis), exact, nodes, wendlandWorst.value());
            }
}

TEST(MlsReference, InterpolatingWeightReproducesPolynomials) {
    dvec4 coef(0.5, -0.25, 0.125, 2.0);
    RegularGrid lin = linearGrid({14, 12, 10}, {-1.0, 0.5, 2.0}, {0.25, 0.25, 0.5}, coef);
    std::mt19937 rng(19);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    Box box = lin.box();
    for (double support : {1.5, 2.4, 3.0, 4.0}) {
        WorstError worst, worstGrad;
        for (int n = 0; n < 400; ++n) {
            dvec3 x = box.lo + dvec3(u(rng), u(rng), u(rng)) * (box.hi - box.lo);
            // Every other point on a node: the fit from the other samples is exact there too.
            if (n % 2) x = lin.position(uint32_t(n % 14), uint32_t(n % 12), uint32_t(n % 10));
            for (Gradient gradient : {Gradient::Approximate, Gradient::Analytic}) {
                FieldSample m = mlsGrid(lin, {Basis::Linear, support, gradient, Method::Mls,
                                              Weight::Interpolating}, x);
                double truth = coef.w + glm::dot(dvec3(coef), x);
                ASSERT_FALSE(m.fallback);
                worst.add(relativeError(m.value, truth));
                worstGrad.add(relativeError(m.gradient, dvec3(coef)));
            }
        }
        std::printf("linear basis, interpolating, support %.1f: linear field max rel error value "
                    "%.3g, gradient %.3g\n", support, worst.value(), worstGrad.value());
        EXPECT_LE(worst.value(), 1e-9);
        EXPECT_LE(worstGrad.value(), 1e-9);
    }
}

TEST(MlsReference, InterpolatingValueConvergesToSampleAndStaysFinite) {
    RegularGrid g = randomGrid({9, 9, 9}, 31);
    std::mt19937 rng(37);
    std::normal_distribution<double> nd;
    // Offsets in grid spacings. Near a sample f - f_i = O(1 / ln(r)^2) + O(r): slow, and not
    // monotonic along one ray, but the worst over many converges.
    const double offsets[] = {1e-1, 1e-3, 1e-5, 1e-7};
    for (Basis basis : {Basis::Constant, Basis::Linear, Basis::Quadratic})
        for (Gradient gradient : {Gradient::Approximate, Gradient::Analytic}) {
            ReconstructionParams params{basis, 2.4, gradient, Method::Mls, Weight::Interpolating};
            WorstError worst[4], largestGrad;
            for (int n = 0; n < 50; ++n) {
                uvec3 node(2 + n % 5, 2 + (n * 3) % 5, 2 + (n * 7) % 5);
                double f = double(g.values[g.index(node.x, node.y, node.z)]);
                dvec3 dir = glm::normalize(dvec3(nd(rng), nd(rng), nd(rng)));
                for (int e = 0; e < 4; ++e) {
                    dvec3 x = g.position(node.x, node.y, node.z) + offsets[e] * dir * g.spacing;
                    FieldSample m = mlsGrid(g, params, x);
                    ASSERT_TRUE(std::isfinite(m.value));
                    ASSERT_TRUE(std::isfinite(m.gradient.x) && std::isfinite(m.gradient.y) &&
                                std::isfinite(m.gradient.z)) << "offset " << offsets[e];
                    largestGrad.add(glm::length(m.gradient));
                    worst[e].add(std::abs(m.value - f));
                }
            }
            std::printf("%s basis, %s gradient, interpolating: max |f - f_i| at 1e-1, 1e-3, 1e-5, "
                        "1e-7 spacings %.3g, %.3g, %.3g, %.3g; largest |grad| %.3g\n", name(basis),
                        gradient == Gradient::Analytic ? "analytic" : "approximate",
                        worst[0].value(), worst[1].value(), worst[2].value(), worst[3].value(),
                        largestGrad.value());
            EXPECT_LT(worst[1].value(), worst[0].value());
            EXPECT_LT(worst[2].value(), 0.5 * worst[1].value());
            EXPECT_LT(worst[2].value(), 0.02);  // of samples in [0, 1)
            EXPECT_EQ(worst[3].value(), 0.0);  // within the on-sample threshold: the sample itself
        }
}

TEST(MlsReference, AnalyticGradientMatchesCentralDifferencesAllBasesAndWeights) {
    RegularGrid g = marschnerLobbGrid();
    for (Weight weight : {Weight::Wendland, Weight::Interpolating})
        for (Basis basis : {Basis::Constant, Basis::Linear, Basis::Quadratic}) {
            std::mt19937 rng(23);
            std::uniform_real_distribution<double> u(-0.85, 0.85);
            ReconstructionParams params{basis, 2.4, Gradient::Analytic, Method::Mls, weight};
            WorstError worst;
            for (int n = 0; n < 300; ++n) {
                dvec3 x(u(rng), u(rng), u(rng));
                const double h = 1e-5;  // world units
                dvec3 fd;
                for (int a = 0; a < 3; ++a) {
                    dvec3 e(0.0);
                    e[a] = h;
                    fd[a] = (mlsGrid(g, params, x + e).value - mlsGrid(g, params, x - e).value) /
                            (2 * h);
                }
                FieldSample m = mlsGrid(g, params, x);
                worst.add(relativeError(m.gradient, fd, 0.1));
            }
            std::printf("%s basis, %s weight: analytic gradient vs central differences max rel "
                        "error %.3g\n", name(basis), name(weight), worst.value());
            EXPECT_LE(worst.value(), 1e-4) << name(basis) << " " << name(weight);
        }
}
