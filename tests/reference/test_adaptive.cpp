// The adaptive scheme's CPU reference against what the paper says it must do (Sec. 4.2, 4.3),
// with either subdivision (the paper's bisection, the predicted one).
#include <gtest/gtest.h>

#include <cmath>

#include "support/test_settings.h"
#include "reference/integrator.h"
#include "core/error.h"
#include "reference/reference_renderer.h"

using namespace vmls;
using namespace vmls::testing;

namespace {

RegularGrid gridFrom(uvec3 dims, const std::function<double(const dvec3&)>& f) {
    RegularGrid g;
    g.dims = dims;
    g.origin = dvec3(0.0);
    g.spacing = dvec3(1.0);
    for (uint32_t k = 0; k < dims.z; ++k)
        for (uint32_t j = 0; j < dims.y; ++j)
            for (uint32_t i = 0; i < dims.x; ++i) g.values.push_back(float(f(g.position(i, j, k))));
    g.minValue = *std::min_element(g.values.begin(), g.values.end());
    g.maxValue = *std::max_element(g.values.begin(), g.values.end());
    return g;
}

std::string subdivisionName(const ::testing::TestParamInfo<Subdivision>& info) {
    return std::string(toString(info.param));
}

PreintTables tablesFor(const TransferFunction& tf, const IntegratorSettings& s, uint32_t n = 256) {
    return buildPreintTables(tf, n, tableLengths(s.integration), tableLengths(s.integration).back() / 4);
}

}  // namespace

class AdaptiveReference : public ::testing::TestWithParam<Subdivision> {
protected:
    IntegratorSettings adaptive(double lMin, double lMax, double eps, bool extrema = true) const {
        IntegratorSettings s = adaptiveSettings(lMin, lMax, eps, 0.99, extrema);
        s.integration.subdivision = GetParam();
        return s;
    }
};

INSTANTIATE_TEST_SUITE_P(Subdivisions, AdaptiveReference,
                         ::testing::Values(Subdivision::Bisection, Subdivision::Predicted),
                         subdivisionName);

TEST(AdaptiveLengths, OnlyTheLevelsTheSubdivisionCanUse) {
    auto l = adaptiveLengths(2.6, 0.16);  // the paper's Marschner-Lobb parameters
    ASSERT_EQ(l.size(), 5u);              // 2.6, 1.3, 0.65, 0.325, 0.1625 (>= 0.16)
    EXPECT_DOUBLE_EQ(l.back(), 0.1625);
    EXPECT_EQ(adaptiveLengths(4.0, 0.25).size(), 5u);  // exact ratio 16
    EXPECT_EQ(adaptiveLengths(1.0, 1.0).size(), 1u);
    EXPECT_EQ(adaptiveLengths(4096.0, 1.0).size(), 13u);
    EXPECT_THROW(adaptiveLengths(1.0, 2.0), Error);
}

TEST_P(AdaptiveReference, ConstantTransferFunctionOverLinearFieldNeverSubdivides) {
    // Sec. 4.2: "automatically optimal for constant transfer functions and linear scalar fields".
    RegularGrid g = gridFrom({21, 9, 9}, [](const dvec3& p) { return 0.2 + 0.03 * p.x + 0.01 * p.y; });
    TransferFunction tf({{0.0, dvec3(0.8, 0.6, 0.4), 0.05}, {1.0, dvec3(0.8, 0.6, 0.4), 0.05}}, {0.0, 1.0});
    IntegratorSettings s = adaptive(0.16, 2.6, 0.03);
    s.integration.opacityCutoff = 1.0;
    PreintTables tables = tablesFor(tf, s, 64);
    const ReconstructionParams mls{Basis::Linear, 2.4};
    int rays = 0;
    for (double y = 1.0; y <= 7.0; y += 0.37)
        for (double z = 1.0; z <= 7.0; z += 0.41) {
            dvec3 eye(-3.7, y, z);
            dvec3 dir = glm::normalize(dvec3(1.0, 0.05 * (y - 4.0), -0.03 * (z - 4.0)));
            double t0, t1;
            ASSERT_TRUE(intersectBox(g.box(), eye, dir, t0, t1));
            double length = (t1 - t0) / g.unit();
            uint64_t intervals = uint64_t(std::ceil(length / 2.6 - 1e-4));
            RayResult r = integrateRay(g, mls, tables, s, eye, dir);
            EXPECT_EQ(r.evaluations, intervals + 1) << "y " << y << " z " << z;
            ++rays;
        }
    EXPECT_GT(rays, 200);
}

// A narrow bump between two l_max ends: equal values at both ends, derivative signs differ.
struct BumpCase {
    RegularGrid grid;
    TransferFunction tf{{{0.0, dvec3(0.0), 0.0}, {0.40, dvec3(0.0), 0.0}, {0.45, dvec3(1.0), 8.0},
                         {0.50, dvec3(0.0), 0.0}, {1.0, dvec3(0.0), 0.0}},
                        {0.0, 1.0}};
    dvec3 eye{-8.0, 6.0, 6.0};  // l_max intervals from the entry at x = 0: ends at 0, 16, 32
    dvec3 dir{1.0, 0.0, 0.0};
    BumpCase() {
        grid = gridFrom({33, 13, 13}, [](const dvec3& p) {
            return 0.1 + 0.9 * std::exp(-(p.x - 8.0) * (p.x - 8.0) / (2.0 * 1.6 * 1.6));
        });
    }
};

TEST_P(AdaptiveReference, ExtremumBetweenIntervalEndsIsFoundThroughEq18) {
    BumpCase b;
    const ReconstructionParams mls{Basis::Linear, 2.4};
    IntegratorSettings on = adaptive(0.25, 16.0, 0.03, true);
    IntegratorSettings off = adaptive(0.25, 16.0, 0.03, false);
    PreintTables tables = tablesFor(b.tf, on);
    RayResult found = integrateRay(b.grid, mls, tables, on, b.eye, b.dir);
    RayResult missed = integrateRay(b.grid, mls, tables, off, b.eye, b.dir);
    // The ends of the first interval see (almost) the same value: the bump hides between them.
    FieldSample e0 = mlsGrid(b.grid, mls, {0.0, 6.0, 6.0});
    FieldSample e1 = mlsGrid(b.grid, mls, {16.0, 6.0, 6.0});
    EXPECT_NEAR(e0.value, e1.value, 1e-4);
    EXPECT_LT(e0.gradient.x * e1.gradient.x, 0.0);
    std::printf("bump: alpha %.4f with the extrema test (%llu evaluations), %.4f without (%llu)\n",
                found.color.w, (unsigned long long)found.evaluations, missed.color.w,
                (unsigned long long)missed.evaluations);
    EXPECT_GT(found.color.w, 0.5);   // the isosurface (crossed twice) appears
    EXPECT_LT(missed.color.w, 1e-3); // and is missed entirely without Eq. 18
}

TEST_P(AdaptiveReference, ConvergesToStandardAtFinestStepAsEpsilonVanishes) {
    RegularGrid g = marschnerLobbGrid();
    TransferFunction tf({{0.0, dvec3(0.1, 0.2, 0.9), 0.0}, {0.45, dvec3(0.2, 0.5, 1.0), 0.05},
                         {0.5, dvec3(1.0, 0.8, 0.3), 2.0}, {0.55, dvec3(0.2, 0.5, 1.0), 0.05},
                         {1.0, dvec3(0.9, 0.2, 0.1), 0.3}},
                        {0.0, 1.0});
    CameraParams cam;
    cam.eye = dvec3(2.6, -3.9, 2.2);
    cam.target = dvec3(0.0);
    cam.width = cam.height = 24;
    CameraBasis camera = makeCameraBasis(cam);
    const ReconstructionParams mls{Basis::Linear, 2.4};
    IntegratorSettings standard = standardSettings(adaptiveLengths(2.6, 0.16).back(), 0.99);
    Rendering reference =
        renderReference(g, mls, tablesFor(tf, standard), standard, camera);
    double previous = 1e9;
    for (double eps : {0.3, 0.03, 0.003, 1e-6}) {
        IntegratorSettings s = adaptive(0.16, 2.6, eps);
        Rendering r = renderReference(g, mls, tablesFor(tf, s), s, camera);
        double sum = 0.0;
        for (size_t i = 0; i < r.image.pixels.size(); ++i) {
            vec4 d = r.image.pixels[i] - reference.image.pixels[i];
            sum += double(d.x * d.x + d.y * d.y + d.z * d.z);
        }
        double rmse = std::sqrt(sum / double(3 * r.image.pixels.size()));
        std::printf("epsilon %g: RMSE vs standard at step %.4f = %.3g, %llu vs %llu evaluations\n",
                    eps, standard.integration.step, rmse, (unsigned long long)r.stats.mlsEvaluations,
                    (unsigned long long)reference.stats.mlsEvaluations);
        EXPECT_LE(rmse, previous * 1.05);
        previous = rmse;
    }
    EXPECT_LE(previous, 3e-3);
}

TEST(PredictedSubdivision, LevelFromHowFarEq17Missed) {
    // The relative error of an interval falls as its length squared: a factor rho takes
    // ceil(log4 rho) halvings, at least one, at most down to l_min.
    EXPECT_EQ(predictedLevel(0, 4, 1.0), 1u);
    EXPECT_EQ(predictedLevel(0, 4, 3.9), 1u);
    EXPECT_EQ(predictedLevel(0, 4, 4.1), 2u);
    EXPECT_EQ(predictedLevel(0, 4, 16.1), 3u);
    EXPECT_EQ(predictedLevel(2, 4, 1.5), 3u);
    EXPECT_EQ(predictedLevel(0, 4, 1e30), 4u);
    EXPECT_EQ(predictedLevel(0, 12, HUGE_VAL), 12u);
    EXPECT_EQ(predictedLevel(0, 12, std::nan("")), 1u) << "NaN counts as a bare miss";
}

TEST(PredictedSubdivision, SplitPieceCostsOneEvaluationPerSubInterval) {
    // One ray through a curved ramp whose transfer function is a narrow peak: every l_max piece
    // the peak lies in is split into 2^L equal parts, so each ray's evaluations are the entry,
    // one per piece end and 2^L - 1 per split piece; the opacity agrees with the standard
    // scheme at l_min / 8.
    RegularGrid g = gridFrom({41, 9, 9}, [](const dvec3& p) { return p.x * p.x / 1600.0; });
    TransferFunction tf({{0.0, dvec3(0.0), 0.0}, {0.45, dvec3(0.0), 0.0}, {0.5, dvec3(1.0, 0.5, 0.2), 3.0},
                         {0.55, dvec3(0.0), 0.0}, {1.0, dvec3(0.0), 0.0}},
                        {0.0, 1.0});
    const ReconstructionParams mls{Basis::Linear, 2.4};
    dvec3 eye(-4.0, 4.0, 4.0), dir(1.0, 0.0, 0.0);  // enters at x = 0: pieces of 4 up to x = 40
    IntegratorSettings s = adaptiveSettings(0.25, 4.0, 1e-3);
    s.integration.subdivision = Subdivision::Predicted;
    s.integration.opacityCutoff = 1.0;
    PreintTables tables = tablesFor(tf, s);
    RayResult r = integrateRay(g, mls, tables, s, eye, dir);
    const uint64_t extra = r.evaluations - 11;  // entry + 10 piece ends
    std::printf("curved ramp through a peak: %llu evaluations (%llu in split pieces), alpha %.4f\n",
                (unsigned long long)r.evaluations, (unsigned long long)extra, r.color.w);
    EXPECT_GT(extra, 0u);
    // Each split piece adds 2^L - 1 with L in 1..4: a sum of such terms.
    bool decomposes = false;
    for (uint64_t a : {0u, 1u, 3u, 7u, 15u})
        for (uint64_t b : {0u, 1u, 3u, 7u, 15u})
            for (uint64_t c : {0u, 1u, 3u, 7u, 15u}) decomposes |= a + b + c == extra;
    EXPECT_TRUE(decomposes) << extra;
    IntegratorSettings fine = standardSettings(0.25 / 8.0, 1.0);
    RayResult truth = integrateRay(g, mls, tablesFor(tf, fine), fine, eye, dir);
    EXPECT_GT(truth.color.w, 0.05);
    EXPECT_NEAR(r.color.w, truth.color.w, 0.02 * truth.color.w);
}
