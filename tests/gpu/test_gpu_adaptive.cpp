// The adaptive scheme on the GPU against its CPU reference, the paper's claims, ground truth, and
// lavapipe's loop cap, with either subdivision (raycast_adaptive.comp, raycast_predicted.comp).
#include <cmath>

#include "gpu_fixture.h"
#include "io/image_compare.h"
#include "io/scene_file.h"
#include "reference/reference_renderer.h"
#include "render/renderer.h"
#include "scene/camera_resolution.h"
#include "scene/grid_loading.h"
#include "support/test_settings.h"

using namespace vmls;
using vmls::testing::adaptiveSettings;
using vmls::testing::GpuTest;

namespace {

// RMSE over premultiplied RGB: the measure of vmls compare.
double rmseRgb(const Image& a, const Image& b) { return compareImages(a, b).rmse; }

/// The shipped default scene (adaptive, the paper's parameters) at a test resolution.
struct DefaultScene {
    Scene scene;
    RegularGrid grid;
    ReconstructionParams mls;
    TransferFunction tf{{}, {0.0, 1.0}};
    CameraBasis camera;
    explicit DefaultScene(uint32_t size) {
        scene = loadScene(VMLS_SOURCE_DIR "/scenes/marschner_lobb.toml");
        grid = loadRegularGrid(scene.volume, scene.file);
        scene.camera.width = scene.camera.height = size;
        resolveCamera(scene.camera, grid.box());
        camera = makeCameraBasis(scene.camera);
        mls = {scene.reconstruction.basis, scene.reconstruction.support};
        tf = TransferFunction(scene.transfer.points,
                              transferRange(scene.volume, grid.minValue, grid.maxValue));
    }
    IntegratorSettings settings(Scheme scheme, Subdivision subdivision = Subdivision::Bisection) const {
        IntegratorSettings s;
        s.integration = scene.integration;
        s.integration.scheme = scheme;
        s.integration.subdivision = subdivision;
        return s;
    }
    PreintTables tables(const IntegratorSettings& s) const {
        const std::vector<double> lengths = tableLengths(s.integration);
        return buildPreintTables(tf, scene.integration.tableSize, lengths, lengths.back() / 4);
    }
};

}  // namespace

class GpuAdaptive : public GpuTest, public ::testing::WithParamInterface<Subdivision> {
protected:
    IntegratorSettings adaptive(double lMin, double lMax, double eps, double cutoff, bool extrema) const {
        IntegratorSettings s = adaptiveSettings(lMin, lMax, eps, cutoff, extrema);
        s.integration.subdivision = GetParam();
        return s;
    }
};

INSTANTIATE_TEST_SUITE_P(Subdivisions, GpuAdaptive,
                         ::testing::Values(Subdivision::Bisection, Subdivision::Predicted),
                         [](const auto& info) { return std::string(toString(info.param)); });

TEST_P(GpuAdaptive, MatchesCpuReferenceImageAndEvaluationCounts) {
    DefaultScene d(64);
    IntegratorSettings s = d.settings(Scheme::Adaptive, GetParam());
    PreintTables tables = d.tables(s);
    Renderer renderer(ctx(), d.grid, d.mls, tables, s);
    Rendering gpu = renderer.render(d.camera);
    Rendering cpu = renderReference(d.grid, d.mls, tables, s, d.camera);
    size_t equal = 0;
    for (size_t i = 0; i < gpu.evaluations.size(); ++i) equal += gpu.evaluations[i] == cpu.evaluations[i];
    double share = double(equal) / double(gpu.evaluations.size());
    std::printf("adaptive (%s) 64x64 GPU vs CPU: RMSE %.3g, evaluation counts equal on %.2f%% of pixels "
                "(%llu vs %llu in total)\n", toString(GetParam()).data(), rmseRgb(gpu.image, cpu.image), 100.0 * share,
                (unsigned long long)gpu.stats.mlsEvaluations, (unsigned long long)cpu.stats.mlsEvaluations);
    EXPECT_LE(rmseRgb(gpu.image, cpu.image), 1e-3);
    EXPECT_GE(share, 0.99);
    EXPECT_EQ(gpu.stats.unfinishedRays, 0u);
}

TEST_P(GpuAdaptive, ConstantTransferFunctionOverLinearFieldNeverSubdivides) {
    RegularGrid g;
    g.dims = {21, 9, 9};
    g.spacing = dvec3(1.0);
    for (uint32_t k = 0; k < 9; ++k)
        for (uint32_t j = 0; j < 9; ++j)
            for (uint32_t i = 0; i < 21; ++i) g.values.push_back(float(0.2 + 0.03 * i + 0.01 * j));
    TransferFunction tf({{0.0, dvec3(0.8, 0.6, 0.4), 0.05}, {1.0, dvec3(0.8, 0.6, 0.4), 0.05}}, {0.0, 1.0});
    IntegratorSettings s = adaptive(0.16, 2.6, 0.03, 1.0, true);
    PreintTables tables = buildPreintTables(tf, 64, tableLengths(s.integration), 0.01);
    CameraParams cam;
    cam.eye = dvec3(-6.0, 4.0, 4.0);
    cam.target = dvec3(10.0, 4.0, 4.0);
    cam.fov = 40.0;
    cam.width = cam.height = 24;
    CameraBasis camera = makeCameraBasis(cam);
    Renderer renderer(ctx(), g, {Basis::Linear, 2.4}, tables, s);
    Rendering gpu = renderer.render(camera);
    size_t checked = 0;
    for (uint32_t j = 0; j < cam.height; ++j)
        for (uint32_t i = 0; i < cam.width; ++i) {
            double t0, t1;
            if (!intersectBox(g.box(), camera.eye, camera.rayDirection(i, j), t0, t1)) continue;
            uint64_t intervals = uint64_t(std::ceil((t1 - t0) / 2.6 - 1e-4));
            EXPECT_EQ(gpu.evaluations[j * cam.width + i], intervals + 1) << "pixel " << i << "," << j;
            ++checked;
        }
    EXPECT_GT(checked, 300u);
}

TEST_P(GpuAdaptive, ExtremumBetweenIntervalEndsIsFoundThroughEq18) {
    RegularGrid g;
    g.dims = {33, 13, 13};
    g.spacing = dvec3(1.0);
    for (uint32_t k = 0; k < 13; ++k)
        for (uint32_t j = 0; j < 13; ++j)
            for (uint32_t i = 0; i < 33; ++i)
                g.values.push_back(float(0.1 + 0.9 * std::exp(-(i - 8.0) * (i - 8.0) / (2.0 * 1.6 * 1.6))));
    TransferFunction tf({{0.0, dvec3(0.0), 0.0}, {0.40, dvec3(0.0), 0.0}, {0.45, dvec3(1.0), 8.0},
                         {0.50, dvec3(0.0), 0.0}, {1.0, dvec3(0.0), 0.0}},
                        {0.0, 1.0});
    CameraParams cam;
    cam.eye = dvec3(-8.0, 6.0, 6.0);
    cam.target = dvec3(0.0, 6.0, 6.0);
    cam.fov = 1e-3;
    cam.width = cam.height = 1;  // one ray along +x, l_max ends at x = 0, 16, 32
    CameraBasis camera = makeCameraBasis(cam);
    float alpha[2];
    for (int extrema = 0; extrema < 2; ++extrema) {
        IntegratorSettings s = adaptive(0.25, 16.0, 0.03, 0.99, extrema == 1);
        PreintTables tables = buildPreintTables(tf, 256, tableLengths(s.integration), 0.01);
        Renderer renderer(ctx(), g, {Basis::Linear, 2.4}, tables, s);
        alpha[extrema] = renderer.render(camera).image.pixels[0].w;
    }
    std::printf("bump on the GPU: alpha %.4f with the extrema test, %.4f without\n", alpha[1], alpha[0]);
    EXPECT_GT(alpha[1], 0.5f);
    EXPECT_LT(alpha[0], 1e-3f);
}

TEST_P(GpuAdaptive, MarschnerLobbAtThePapersParametersIsWithinThePapersRmse) {
    // Paper, Table 1: Marschner-Lobb, l_min 0.16, l_max 2.6, epsilon 0.03, RMSE 0.044 against a
    // ground truth integrated with a very small step.
    DefaultScene d(64);
    IntegratorSettings adaptive = d.settings(Scheme::Adaptive, GetParam());
    IntegratorSettings truth = d.settings(Scheme::Truth);
    ASSERT_DOUBLE_EQ(adaptive.integration.lMin, 0.16);
    ASSERT_DOUBLE_EQ(adaptive.integration.lMax, 2.6);
    ASSERT_DOUBLE_EQ(adaptive.integration.epsilon, 0.03);
    ASSERT_DOUBLE_EQ(truth.integration.standardStep(), 0.01);
    PreintTables ta = d.tables(adaptive), tt = d.tables(truth);
    Rendering a = Renderer(ctx(), d.grid, d.mls, ta, adaptive).render(d.camera);
    Rendering t = Renderer(ctx(), d.grid, d.mls, tt, truth).render(d.camera);
    double e = rmseRgb(a.image, t.image);
    std::printf("Marschner-Lobb 64x64: adaptive RMSE vs truth %.4f, %llu vs %llu evaluations\n", e,
                (unsigned long long)a.stats.mlsEvaluations, (unsigned long long)t.stats.mlsEvaluations);
    EXPECT_LE(e, 0.044);
    EXPECT_EQ(t.stats.unfinishedRays, 0u);
}

TEST_P(GpuAdaptive, DeepSubdivisionAcrossPassesAndTilesMatchesReference) {
    // l_max / l_min = 256 and a vanishing epsilon split every l_max interval into 256 pieces:
    // ~9,000 evaluations (~1.5 M loop trips) per ray, so passes stop inside l_max intervals and
    // resume from the stack in the ray state; tiny tiles exercise the tile loop too.
    DefaultScene d(16);
    IntegratorSettings s = d.settings(Scheme::Adaptive, GetParam());
    s.integration.lMax = 2.0;
    s.integration.lMin = 2.0 / 256.0;
    s.integration.epsilon = 1e-9;
    s.integration.opacityCutoff = 1.0;
    const std::vector<double> lengths = tableLengths(s.integration);
    PreintTables tables = buildPreintTables(d.tf, 128, lengths, lengths.back() / 4);
    Renderer renderer(ctx(), d.grid, d.mls, tables, s);
    renderer.setTileRays(16 * 8);  // tiles of 8 rows
    Rendering gpu = renderer.render(d.camera);
    Rendering cpu = renderReference(d.grid, d.mls, tables, s, d.camera);
    std::printf("deep subdivision: %u evaluations max per ray, %u passes over %u tiles, RMSE %.3g\n",
                gpu.stats.evaluationsMaxPerRay, gpu.stats.passes, gpu.stats.tiles, rmseRgb(gpu.image, cpu.image));
    EXPECT_GT(uint64_t(gpu.stats.evaluationsMaxPerRay) * loopTripsPerEvaluation(d.mls), 10u * 65535u);
    EXPECT_GT(gpu.stats.tiles, 1u);
    EXPECT_GT(gpu.stats.passes, 4u * gpu.stats.tiles);
    EXPECT_EQ(gpu.stats.unfinishedRays, 0u);
    EXPECT_LE(rmseRgb(gpu.image, cpu.image), 1e-3);
    // With epsilon = 1e-9 Eq. 17 compares rounding noise, so float and double split a few
    // intervals differently; the counts still agree to 1%.
    EXPECT_NEAR(double(gpu.stats.mlsEvaluations), double(cpu.stats.mlsEvaluations),
                1e-2 * double(cpu.stats.mlsEvaluations));
}
