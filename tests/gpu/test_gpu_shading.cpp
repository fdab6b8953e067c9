// Shading on the GPU: against the CPU reference (both schemes, both gradients), preintegrated
// lighting against one normal per interval (both measured against a fine-step truth), and finite
// output where gradients vanish.
#include <cmath>

#include "gpu_fixture.h"
#include "support/test_settings.h"
#include "io/image_compare.h"
#include "reference/reference_renderer.h"
#include "render/renderer.h"

using namespace vmls;
using vmls::testing::GpuTest;

namespace {

/// Marschner-Lobb with a shaded isosurface at 0.5 inside a faint volume, headlight.
struct ShadedCase {
    RegularGrid grid;
    TransferFunction tf{{}, {0.0, 1.0}};
    CameraBasis camera;
    LightingParams light;
    explicit ShadedCase(uint32_t size) {
        grid = vmls::testing::marschnerLobbGrid();
        tf = TransferFunction({{0.0, dvec3(0.2, 0.3, 0.8), 0.0}, {0.47, dvec3(0.3, 0.4, 0.9), 0.01},
                               {0.5, dvec3(1.0, 0.85, 0.5), 6.0}, {0.53, dvec3(0.3, 0.4, 0.9), 0.01},
                               {1.0, dvec3(0.8, 0.3, 0.2), 0.05}},
                              {0.0, 1.0});
        CameraParams cam;
        cam.eye = dvec3(2.6, -3.9, 2.2);
        cam.target = dvec3(0.0);
        cam.fov = 32.0;
        cam.width = cam.height = size;
        camera = makeCameraBasis(cam);
        light.enabled = true;
        light.ambient = 0.15;
        light.diffuse = 0.75;
        light.specular = 0.4;
        light.shininess = 24.0;
    }
    IntegratorSettings settings(Scheme scheme, double step) const {
        IntegratorSettings s;
        s.integration.scheme = scheme;
        s.integration.step = step;
        s.integration.opacityCutoff = 0.99;
        s.integration.lMin = 0.16;
        s.integration.lMax = 2.6;
        s.integration.epsilon = 0.03;
        s.integration.extrema = true;
        s = vmls::testing::lit(s, light, tf.range(), grid.unit());
        return s;
    }
    PreintTables tables(const IntegratorSettings& s) const {
        return buildPreintTables(tf, 256, tableLengths(s.integration), tableLengths(s.integration).back() / 4, {}, true);
    }
};

bool allFinite(const Image& image) {
    for (const vec4& v : image.pixels)
        if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z) || !std::isfinite(v.w))
            return false;
    return true;
}

}  // namespace

class GpuShading : public GpuTest {};

TEST_F(GpuShading, MatchesCpuReferenceForBothSchemesAndGradients) {
    ShadedCase c(48);
    for (int variant = 0; variant < 3; ++variant)
        for (Gradient gradient : {Gradient::Approximate, Gradient::Analytic}) {
            const Scheme scheme = variant == 0 ? Scheme::Standard : Scheme::Adaptive;
            IntegratorSettings s = c.settings(scheme, 0.5);
            s.integration.subdivision = variant == 2 ? Subdivision::Predicted : Subdivision::Bisection;
            PreintTables tables = c.tables(s);
            ReconstructionParams mls{Basis::Linear, 2.4, gradient};
            Rendering gpu = Renderer(ctx(), c.grid, mls, tables, s).render(c.camera);
            Rendering cpu = renderReference(c.grid, mls, tables, s, c.camera);
            size_t equal = 0;
            for (size_t i = 0; i < gpu.evaluations.size(); ++i) equal += gpu.evaluations[i] == cpu.evaluations[i];
            double e = compareImages(gpu.image, cpu.image).rmse;
            std::printf("shaded %s, %s gradient: GPU vs CPU RMSE %.3g, evaluation counts equal on %.2f%%\n",
                        variant == 2 ? "predicted" : scheme == Scheme::Adaptive ? "adaptive" : "standard",
                        gradient == Gradient::Analytic ? "analytic" : "approximate", e,
                        100.0 * double(equal) / double(gpu.evaluations.size()));
            EXPECT_LE(e, 1e-3);
            EXPECT_GE(double(equal), 0.99 * double(gpu.evaluations.size()));
            EXPECT_TRUE(allFinite(gpu.image));
        }
}

TEST_F(GpuShading, PreintegratedLightingHalvesTheErrorOfOneNormalPerInterval) {
    // Nested shaded spheres (isosurfaces of a distance field, smooth along rays, so the scalar
    // integrates well at step 1.0) and a faint shell between them: what differs between the two
    // renders is how shading varies along an interval. Ground truth: step 0.01.
    RegularGrid g;
    g.dims = uvec3(33);
    g.spacing = dvec3(1.0);
    for (uint32_t k = 0; k < 33; ++k)
        for (uint32_t j = 0; j < 33; ++j)
            for (uint32_t i = 0; i < 33; ++i) g.values.push_back(float(glm::length(dvec3(i, j, k) - dvec3(16.0))));
    TransferFunction tf({{0.0, dvec3(0.0), 0.0}, {6.7, dvec3(0.9, 0.5, 0.3), 0.0}, {7.0, dvec3(0.9, 0.5, 0.3), 8.0},
                         {7.3, dvec3(0.4, 0.6, 0.9), 0.02}, {11.7, dvec3(0.4, 0.6, 0.9), 0.02},
                         {12.0, dvec3(0.9, 0.9, 0.6), 1.5}, {12.3, dvec3(0.0), 0.0}, {28.0, dvec3(0.0), 0.0}},
                        {0.0, 28.0});
    LightingParams ld;
    ld.enabled = true;
    ld.ambient = 0.15;
    ld.diffuse = 0.75;
    ld.specular = 0.5;
    ld.shininess = 24.0;
    ld.lights.push_back({dvec3(1.0, 0.5, -1.0), 0.7});
    CameraParams cam;
    cam.eye = dvec3(16.0) + dvec3(-34.0, -25.0, 20.0);
    cam.target = dvec3(16.0);
    cam.fov = 32.0;
    cam.width = cam.height = 64;
    CameraBasis camera = makeCameraBasis(cam);
    auto settings = [&](double step) {
        IntegratorSettings s;
        s.integration.step = step;
        s.integration.opacityCutoff = 0.99;
        s = vmls::testing::lit(s, ld, tf.range(), g.unit());
        return s;
    };
    auto tables = [&](const IntegratorSettings& s) {
        return buildPreintTables(tf, 512, tableLengths(s.integration), tableLengths(s.integration).back() / 4, {}, true);
    };
    const ReconstructionParams mls{Basis::Linear, 2.4};
    IntegratorSettings truth = settings(0.01);
    Image reference = Renderer(ctx(), g, mls, tables(truth), truth).render(camera).image;
    IntegratorSettings s = settings(1.0);
    PreintTables ts = tables(s);
    Image preintegrated = Renderer(ctx(), g, mls, ts, s).render(camera).image;
    s.preintegratedLighting = false;
    Image perInterval = Renderer(ctx(), g, mls, ts, s).render(camera).image;
    double ePre = compareImages(preintegrated, reference).rmse;
    double eOne = compareImages(perInterval, reference).rmse;
    std::printf("step 1.0 vs shaded truth (step 0.01): RMSE preintegrated lighting %.4f, one normal "
                "per interval %.4f\n", ePre, eOne);
    EXPECT_LE(ePre, 0.5 * eOne);
    EXPECT_GT(eOne, 1e-3);  // the comparison is not between two near-perfect images
}

TEST_F(GpuShading, NoNaNWhereGradientsVanish) {
    // A constant field (zero gradient everywhere) and a distance field (zero at its centre).
    RegularGrid flat;
    flat.dims = uvec3(9);
    flat.spacing = dvec3(1.0);
    flat.values.assign(9 * 9 * 9, 0.5f);
    RegularGrid dist;
    dist.dims = uvec3(17);
    dist.spacing = dvec3(1.0);
    for (uint32_t k = 0; k < 17; ++k)
        for (uint32_t j = 0; j < 17; ++j)
            for (uint32_t i = 0; i < 17; ++i) dist.values.push_back(float(glm::length(dvec3(i, j, k) - dvec3(8.0))));
    TransferFunction tf({{0.0, dvec3(0.6, 0.4, 0.2), 0.3}, {12.0, dvec3(0.2, 0.4, 0.6), 0.05}}, {0.0, 12.0});
    LightingParams ld;
    ld.enabled = true;
    ld.lights.push_back({dvec3(0.0, 0.0, -1.0), 0.5});
    for (const RegularGrid* g : {&flat, &dist})
        for (int variant = 0; variant < 3; ++variant)
            for (Gradient gradient : {Gradient::Approximate, Gradient::Analytic}) {
                IntegratorSettings s;
                s.integration.scheme = variant == 0 ? Scheme::Standard : Scheme::Adaptive;
                s.integration.subdivision =
                    variant == 2 ? Subdivision::Predicted : Subdivision::Bisection;
                s.integration.step = 0.5;
                s.integration.opacityCutoff = 0.99;
                s.integration.lMin = 0.25;
                s.integration.lMax = 2.0;
                s.integration.epsilon = 0.03;
                s.integration.extrema = true;
                s = vmls::testing::lit(s, ld, tf.range(), g->unit());
                PreintTables tables = buildPreintTables(tf, 64, tableLengths(s.integration), 0.01, {}, true);
                CameraParams cam;
                Box box = g->box();
                cam.target = 0.5 * (box.lo + box.hi);
                cam.eye = *cam.target + dvec3(0.0, -30.0, 0.0);  // rays through the centre too
                cam.width = cam.height = 24;
                Rendering r = Renderer(ctx(), *g, {Basis::Linear, 2.4, gradient}, tables, s)
                                  .render(makeCameraBasis(cam));
                EXPECT_TRUE(allFinite(r.image));
                EXPECT_EQ(r.stats.unfinishedRays, 0u);
            }
}
