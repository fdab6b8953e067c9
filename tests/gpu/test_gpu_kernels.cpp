// The reference reconstructions on the GPU (shaders/lib/kernel_grid.glsl) against the CPU reference
// and analytic truth, point by point and in renders of both integration schemes.
#include <cmath>
#include <random>

#include "support/error_measure.h"
#include "support/test_grids.h"
#include "support/test_scenes.h"
#include "support/test_settings.h"
#include "gpu_fixture.h"
#include "io/image_compare.h"
#include "reference/reconstruction.h"
#include "reference/reference_renderer.h"
#include "render/renderer.h"

using namespace vmls;
using vmls::testing::GpuTest;
using vmls::testing::gridOf;
using vmls::testing::randomPoints;
using vmls::testing::relativeError;
using vmls::testing::WorstError;

namespace {

ReconstructionParams method(Method m) {
    ReconstructionParams p;
    p.method = m;
    return p;
}

}  // namespace

class GpuKernels : public GpuTest {};

TEST_F(GpuKernels, ReproduceLinearFields) {
    const dvec3 a(0.5, -0.25, 0.125);
    const double b = 2.0;
    RegularGrid g = gridOf({9, 7, 6}, {-1.0, 0.5, 2.0}, {0.25, 0.25, 0.5},
                           [&](const dvec3& x) { return b + glm::dot(a, x); });
    auto pts = randomPoints(g.box(), 4000, 3);
    for (Method m : {Method::Trilinear, Method::Bspline}) {
        auto res = probeMls(ctx(), g, method(m), pts);
        WorstError worst, worstGrad;
        for (size_t i = 0; i < pts.size(); ++i) {
            double truth = b + glm::dot(a, pts[i]);
            worst.add(relativeError(res[i].valueGradient.x, truth));
            dvec3 grad(res[i].valueGradient.y, res[i].valueGradient.z, res[i].valueGradient.w);
            worstGrad.add(relativeError(grad, a));
        }
        std::printf("%s on the GPU, linear field: max rel error value %.3g, gradient %.3g\n",
                    std::string(toString(m)).c_str(), worst.value(), worstGrad.value());
        EXPECT_LE(worst.value(), 1e-5);
        EXPECT_LE(worstGrad.value(), 1e-4);
    }
}

TEST_F(GpuKernels, MatchCpuReferenceOnMarschnerLobb) {
    RegularGrid g = vmls::testing::marschnerLobbGrid();
    auto pts = randomPoints(g.box(), 10000, 8);
    for (Method m : {Method::Trilinear, Method::Bspline}) {
        auto res = probeMls(ctx(), g, method(m), pts);
        WorstError worstValue, worstGrad;
        for (size_t i = 0; i < pts.size(); ++i) {
            FieldSample ref = reconstruct(g, method(m), pts[i]);
            dvec3 grad(res[i].valueGradient.y, res[i].valueGradient.z, res[i].valueGradient.w);
            worstValue.add(std::abs(res[i].valueGradient.x - ref.value));
            worstGrad.add(relativeError(grad, ref.gradient, 0.1));
            EXPECT_EQ(res[i].flags.x, 0u);
        }
        std::printf("%s, 10000 points: GPU vs CPU max |df| %.3g, gradient rel error %.3g\n",
                    std::string(toString(m)).c_str(), worstValue.value(), worstGrad.value());
        EXPECT_LE(worstValue.value(), 1e-5);
        EXPECT_LE(worstGrad.value(), 1e-3);
    }
}

TEST_F(GpuKernels, RendersMatchCpuReference) {
    RegularGrid g = vmls::testing::marschnerLobbGrid();
    TransferFunction tf = vmls::testing::marschnerLobbTf();
    CameraBasis camera = vmls::testing::marschnerLobbCamera(48, 48);
    for (Scheme scheme : {Scheme::Standard, Scheme::Adaptive}) {
        IntegratorSettings settings;
        settings.integration.scheme = scheme;
        std::vector<double> lengths = tableLengths(settings.integration);
        PreintTables tables = buildPreintTables(tf, 128, lengths, lengths.back() / 4);
        for (Method m : {Method::Trilinear, Method::Bspline}) {
            Renderer renderer(ctx(), g, method(m), tables, settings);
            Rendering gpu = renderer.render(camera);
            Rendering cpu = renderReference(g, method(m), tables, settings, camera);
            double e = compareImages(gpu.image, cpu.image).rmse;
            uint64_t ge = 0, ce = 0;
            for (auto v : gpu.evaluations) ge += v;
            for (auto v : cpu.evaluations) ce += v;
            std::printf("%s, %s 48x48: GPU vs CPU RMSE %.3g, evaluations %llu vs %llu\n",
                        std::string(toString(m)).c_str(), std::string(toString(scheme)).c_str(), e,
                        (unsigned long long)ge, (unsigned long long)ce);
            // Adaptive: float and double may split a handful of intervals differently where the
            // error estimate sits at epsilon (trilinear's kinks make that likelier).
            EXPECT_LE(e, scheme == Scheme::Adaptive ? 5e-4 : 1e-4);
            EXPECT_NEAR(double(ge), double(ce), 0.002 * double(ce));
        }
    }
}
