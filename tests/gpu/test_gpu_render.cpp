// GPU standard-scheme renders against the CPU reference and analytic truth, including rays that
// need far more loop trips than lavapipe allows one invocation.
#include <cmath>
#include <random>

#include "support/error_measure.h"
#include "support/test_scenes.h"
#include "gpu_fixture.h"
#include "io/scene_file.h"
#include "scene/camera_resolution.h"
#include "scene/grid_loading.h"
#include "support/test_settings.h"
#include "io/image_compare.h"
#include "reference/reference_renderer.h"
#include "render/renderer.h"

using namespace vmls;
using vmls::testing::GpuTest;

namespace {

struct RenderCase {
    RegularGrid grid;
    ReconstructionParams mls{Basis::Linear, 2.4};
    IntegratorSettings settings;
    PreintTables tables;
    CameraBasis camera;
};

// Marschner-Lobb with a TF that has a narrow peak (an isosurface-like spike) and a faint ramp.
RenderCase marschnerLobb(uint32_t size, double step) {
    RenderCase s;
    s.grid = vmls::testing::marschnerLobbGrid();
    s.settings.integration.step = step;
    s.settings.integration.opacityCutoff = 0.99;
    TransferFunction tf = vmls::testing::marschnerLobbTf();
    s.tables = buildPreintTables(tf, 128, standardLengths(step), standardLengths(step).back() / 4);
    s.camera = vmls::testing::marschnerLobbCamera(size, size);
    return s;
}

// RMSE over premultiplied RGB: the measure of vmls compare.
double rmse(const Image& a, const Image& b) { return compareImages(a, b).rmse; }

}  // namespace

class GpuRender : public GpuTest {};

TEST_F(GpuRender, MatchesCpuReference64) {
    RenderCase s = marschnerLobb(64, 0.5);
    Renderer renderer(ctx(), s.grid, s.mls, s.tables, s.settings);
    Rendering g = renderer.render(s.camera);
    Rendering c = renderReference(s.grid, s.mls, s.tables, s.settings, s.camera);
    const Image& gpu = g.image;
    const Image& cpu = c.image;
    const RenderStats& gpuStats = g.stats;
    const RenderStats& cpuStats = c.stats;
    double e = rmse(gpu, cpu);
    std::printf("64x64 GPU vs CPU reference: RMSE %.3g, evaluations %llu vs %llu\n", e,
                (unsigned long long)gpuStats.mlsEvaluations, (unsigned long long)cpuStats.mlsEvaluations);
    EXPECT_LE(e, 1e-3);
    EXPECT_EQ(gpuStats.unfinishedRays, 0u);
    // The image is not empty: the comparison is meaningful.
    double alpha = 0.0;
    for (const auto& p : cpu.pixels) alpha += p.w;
    EXPECT_GT(alpha / double(cpu.pixels.size()), 0.2);
    // Same sampling decisions: evaluation counts agree to a few rays' worth of float rounding.
    EXPECT_NEAR(double(gpuStats.mlsEvaluations), double(cpuStats.mlsEvaluations),
                1e-3 * double(cpuStats.mlsEvaluations));
}

TEST_F(GpuRender, MatchesCpuReferenceOnBuckyBall) {
    // Real data: the 32^3 bucky ball from ../shared/data, through the same path as a scene file.
    const std::filesystem::path scene = VMLS_SOURCE_DIR "/scenes/bucky.toml";
    Scene sc = loadScene(scene);
    if (!std::filesystem::exists(sc.volume.file)) GTEST_SKIP() << "missing " << sc.volume.file;
    RenderCase s;
    s.grid = loadRegularGrid(sc.volume, sc.file);
    sc.camera.width = 48;
    sc.camera.height = 48;
    resolveCamera(sc.camera, s.grid.box());
    s.camera = makeCameraBasis(sc.camera);
    s.settings.integration = sc.integration;
    TransferFunction tf(sc.transfer.points, transferRange(sc.volume, s.grid.minValue, s.grid.maxValue));
    s.tables = buildPreintTables(tf, 256, tableLengths(s.settings.integration), tableLengths(s.settings.integration).back() / 4);
    Renderer renderer(ctx(), s.grid, s.mls, s.tables, s.settings);
    Rendering g = renderer.render(s.camera);
    Rendering c = renderReference(s.grid, s.mls, s.tables, s.settings, s.camera);
    const Image& gpu = g.image;
    const Image& cpu = c.image;
    const RenderStats& gpuStats = g.stats;
    const RenderStats& cpuStats = c.stats;
    std::printf("bucky 48x48 GPU vs CPU reference: RMSE %.3g\n", rmse(gpu, cpu));
    EXPECT_LE(rmse(gpu, cpu), 1e-3);
    EXPECT_EQ(gpuStats.unfinishedRays, 0u);
}

TEST_F(GpuRender, RaysFarBeyondTheLoopCapFinishAndMatch) {
    // step 0.02 units: ~3,500 evaluations of ~150 loop trips each on the longest rays, i.e.
    // ~500,000 trips per ray, far beyond the 65,535 one lavapipe invocation may take.
    RenderCase s = marschnerLobb(16, 0.02);
    s.settings.integration.opacityCutoff = 1.0;  // no early termination: rays run to the far side
    Renderer renderer(ctx(), s.grid, s.mls, s.tables, s.settings);
    Rendering g = renderer.render(s.camera);
    Rendering c = renderReference(s.grid, s.mls, s.tables, s.settings, s.camera);
    const Image& gpu = g.image;
    const Image& cpu = c.image;
    const RenderStats& gpuStats = g.stats;
    const RenderStats& cpuStats = c.stats;
    uint64_t maxTrips = cpuStats.mlsEvaluations / cpuStats.rays * loopTripsPerEvaluation(s.mls);
    std::printf("loop cap: %llu evaluations/ray on average (~%llu trips), %u passes, RMSE %.3g\n",
                (unsigned long long)(cpuStats.mlsEvaluations / cpuStats.rays),
                (unsigned long long)maxTrips, gpuStats.passes, rmse(gpu, cpu));
    EXPECT_GT(maxTrips, 2u * 65535u);
    EXPECT_GT(gpuStats.passes, 4u);
    EXPECT_EQ(gpuStats.unfinishedRays, 0u);
    // float vs double may place a sample on the other side of the exit point on a few rays.
    EXPECT_NEAR(double(gpuStats.mlsEvaluations), double(cpuStats.mlsEvaluations),
                1e-4 * double(cpuStats.mlsEvaluations));
    EXPECT_LE(rmse(gpu, cpu), 1e-3);

    // Negative control, on lavapipe only: with the pass budget lifted above the loop cap the same
    // render is cut short, so this test would catch a renderer that ignored the cap.
    if (ctx().deviceName().find("llvmpipe") != std::string::npos) {
        renderer.setTripBudget(50'000'000u);
        Rendering cutShort = renderer.render(s.camera);
        const Image& cut = cutShort.image;
        const RenderStats& capped = cutShort.stats;
        std::printf("loop cap ignored: %llu of %llu rays unfinished, RMSE vs reference %.3g\n",
                    (unsigned long long)capped.unfinishedRays, (unsigned long long)capped.rays,
                    rmse(cut, cpu));
        EXPECT_TRUE(capped.unfinishedRays > 0 || rmse(cut, cpu) > 1e-2);
    }
}

TEST_F(GpuRender, ConstantSlabGivesExpMinusTauL) {
    const double tau = 0.35;
    RenderCase s;
    s.grid.dims = {9, 7, 6};
    s.grid.origin = dvec3(0.0);
    s.grid.spacing = dvec3(0.5);
    s.grid.values.assign(9 * 7 * 6, 0.5f);
    s.settings.integration.step = 0.7;
    s.settings.integration.opacityCutoff = 1.0;
    TransferFunction tf({{0.0, dvec3(1.0, 0.5, 0.25), tau}, {1.0, dvec3(1.0, 0.5, 0.25), tau}},
                        {0.0, 1.0});
    s.tables = buildPreintTables(tf, 16, standardLengths(0.7), 0.01);
    CameraParams cam;
    cam.eye = dvec3(-3.0, -2.5, 5.0);
    cam.target = dvec3(2.0, 1.5, 1.2);
    cam.fov = 40.0;
    cam.width = 48;
    cam.height = 40;
    s.camera = makeCameraBasis(cam);
    Renderer renderer(ctx(), s.grid, s.mls, s.tables, s.settings);
    Image gpu = renderer.render(s.camera).image;
    vmls::testing::WorstError worst;
    int hits = 0;
    for (uint32_t j = 0; j < cam.height; ++j)
        for (uint32_t i = 0; i < cam.width; ++i) {
            double t0, t1;
            dvec3 dir = s.camera.rayDirection(i, j);
            double expected = 1.0;
            if (intersectBox(s.grid.box(), s.camera.eye, dir, t0, t1)) {
                expected = std::exp(-tau * (t1 - t0) / s.grid.unit());
                ++hits;
            }
            double transmittance = 1.0 - double(gpu.pixels[j * cam.width + i].w);
            worst.add(std::abs(transmittance - expected));
        }
    std::printf("constant slab, GPU: max |T - exp(-tau l)| = %.3g over %d rays in the box\n",
                worst.value(), hits);
    EXPECT_GT(hits, 500);
    EXPECT_LE(worst.value(), 1e-5);
}

TEST_F(GpuRender, QuadraticAndInterpolatingMatchCpuReference64) {
    const ReconstructionParams cases[] = {
        {Basis::Quadratic, 2.4},
        {Basis::Linear, 2.4, Gradient::Approximate, Method::Mls, Weight::Interpolating},
        {Basis::Quadratic, 2.4, Gradient::Approximate, Method::Mls, Weight::Interpolating},
    };
    for (const ReconstructionParams& mls : cases) {
        RenderCase s = marschnerLobb(64, 0.5);
        s.mls = mls;
        Renderer renderer(ctx(), s.grid, s.mls, s.tables, s.settings);
        Rendering g = renderer.render(s.camera);
        Rendering c = renderReference(s.grid, s.mls, s.tables, s.settings, s.camera);
        double e = rmse(g.image, c.image);
        std::printf("64x64 %s: GPU vs CPU reference RMSE %.3g, fallbacks %llu vs %llu\n",
                    describe(mls).c_str(), e, (unsigned long long)g.stats.fallbacks,
                    (unsigned long long)c.stats.fallbacks);
        EXPECT_LE(e, 1e-4) << describe(mls);
        EXPECT_EQ(g.stats.unfinishedRays, 0u);
        EXPECT_NEAR(double(g.stats.mlsEvaluations), double(c.stats.mlsEvaluations),
                    1e-3 * double(c.stats.mlsEvaluations));
    }
}

TEST_F(GpuRender, QuadraticRaysBeyondTheLoopCapFinishAndMatch) {
    // As RaysFarBeyondTheLoopCapFinishAndMatch with the quadratic basis and the analytic
    // gradient: the pass budget counts only the window walks, so any loop of the 10 x 10 solve
    // left by the compiler (~1,000 trips per evaluation) would cut rays short here.
    RenderCase s = marschnerLobb(16, 0.02);
    s.mls = {Basis::Quadratic, 2.4, Gradient::Analytic};
    s.settings.integration.opacityCutoff = 1.0;
    Renderer renderer(ctx(), s.grid, s.mls, s.tables, s.settings);
    Rendering g = renderer.render(s.camera);
    Rendering c = renderReference(s.grid, s.mls, s.tables, s.settings, s.camera);
    std::printf("quadratic loop cap: %llu evaluations/ray on average, %u passes, RMSE %.3g\n",
                (unsigned long long)(c.stats.mlsEvaluations / c.stats.rays), g.stats.passes,
                rmse(g.image, c.image));
    EXPECT_GT(g.stats.passes, 4u);
    EXPECT_EQ(g.stats.unfinishedRays, 0u);
    EXPECT_NEAR(double(g.stats.mlsEvaluations), double(c.stats.mlsEvaluations),
                1e-4 * double(c.stats.mlsEvaluations));
    EXPECT_LE(rmse(g.image, c.image), 1e-3);
}
