// Shaded isosurfaces against analytic truth (Blinn-Phong on the exact sphere normal) and the
// never-NaN rule where the gradient vanishes.
#include <gtest/gtest.h>

#include <cmath>

#include "support/error_measure.h"
#include "support/test_settings.h"
#include "reference/reference_renderer.h"

using namespace vmls;
using namespace vmls::testing;

namespace {

// f = distance to the centre of a 33^3 grid: its isosurfaces are spheres.
RegularGrid sphereGrid() {
    RegularGrid g;
    g.dims = uvec3(33);
    g.spacing = dvec3(1.0);
    for (uint32_t k = 0; k < 33; ++k)
        for (uint32_t j = 0; j < 33; ++j)
            for (uint32_t i = 0; i < 33; ++i) g.values.push_back(float(glm::length(dvec3(i, j, k) - dvec3(16.0))));
    g.minValue = 0.0;
    g.maxValue = *std::max_element(g.values.begin(), g.values.end());
    return g;
}

}  // namespace

TEST(Shading, SphereIsosurfaceMatchesAnalyticBlinnPhong) {
    const double radius = 9.0;
    const dvec3 centre(16.0), colour(0.8, 0.5, 0.3);
    RegularGrid g = sphereGrid();
    // Only the isosurface: a narrow opaque peak on a transparent base.
    TransferFunction tf({{0.0, dvec3(0.0), 0.0}, {radius - 0.3, colour, 0.0}, {radius, colour, 20.0},
                         {radius + 0.3, colour, 0.0}, {28.0, dvec3(0.0), 0.0}},
                        {0.0, 28.0});
    LightingParams ld;
    ld.enabled = true;
    ld.ambient = 0.1;
    ld.diffuse = 0.8;
    ld.specular = 0.5;
    ld.shininess = 16.0;
    ld.headlight = false;
    ld.lights.push_back({dvec3(1.0, 1.0, 2.0), 1.0});  // one light, travelling along +x+y+2z
    IntegratorSettings s = lit(standardSettings(0.25, 0.99), ld, tf.range(), g.unit());
    PreintTables tables = buildPreintTables(tf, 512, tableLengths(s.integration),
                                            tableLengths(s.integration).back() / 4, {}, true);
    CameraParams cam;
    cam.eye = centre + dvec3(-30.0, -22.0, -18.0);
    cam.target = centre;
    cam.fov = 30.0;
    cam.width = cam.height = 40;
    CameraBasis camera = makeCameraBasis(cam);
    Rendering r = renderReference(g, {Basis::Linear, 2.4}, tables, s, camera);
    const dvec3 l = glm::normalize(-dvec3(1.0, 1.0, 2.0));
    WorstError worst;
    int checked = 0;
    for (uint32_t j = 0; j < cam.height; ++j)
        for (uint32_t i = 0; i < cam.width; ++i) {
            dvec3 dir = camera.rayDirection(i, j);
            // First hit of the exact sphere.
            dvec3 oc = camera.eye - centre;
            double b = glm::dot(oc, dir), c = glm::dot(oc, oc) - radius * radius, disc = b * b - c;
            if (disc <= 0.0) continue;
            dvec3 n = glm::normalize(camera.eye + (-b - std::sqrt(disc)) * dir - centre);
            // Grazing rays cross a thick stretch of the shell and see both sides: left out.
            if (std::abs(glm::dot(n, dir)) < 0.3) continue;
            dvec3 h = glm::normalize(l - dir);
            dvec3 expected = colour * (ld.ambient + ld.diffuse * std::abs(glm::dot(n, l))) +
                             dvec3(ld.specular * std::pow(std::abs(glm::dot(n, h)), ld.shininess));
            vec4 p = r.image.pixels[j * cam.width + i];
            ASSERT_GT(p.w, 0.98f) << "the isosurface is opaque";
            dvec3 got = dvec3(p) / double(p.w);  // un-premultiplied: the surface's shaded colour
            double e = glm::length(got - expected) / std::sqrt(3.0);
            worst.add(e);
            ++checked;
        }
    // Tolerance 0.03 (RMS over channels, colours of order 1): the peak is a shell 0.6 units wide
    // around the sphere, so a ray crosses 0.6/|n.v| units of it (2 units at the grazing cutoff,
    // where the largest errors are), over which the true normal turns by up to 2/9 rad while the
    // shading is interpolated linearly between interval ends; linear MLS also sees the sphere's
    // curvature (1/9). Measured: 0.021 near |n.v| = 0.33, much less at normal incidence.
    std::printf("sphere: %d pixels, max colour error vs analytic Blinn-Phong %.4f\n", checked,
                worst.value());
    EXPECT_GT(checked, 400);
    EXPECT_LE(worst.value(), 0.03);
}

TEST(Shading, VanishingGradientIsFiniteAndUnlitByNormal) {
    // A constant field: the gradient vanishes everywhere, so the colour is c (ambient + diffuse).
    RegularGrid g;
    g.dims = uvec3(9);
    g.spacing = dvec3(1.0);
    g.values.assign(9 * 9 * 9, 0.5f);
    TransferFunction tf({{0.0, dvec3(0.6, 0.4, 0.2), 0.1}, {1.0, dvec3(0.6, 0.4, 0.2), 0.1}}, {0.0, 1.0});
    LightingParams ld;
    ld.enabled = true;
    for (Scheme scheme : {Scheme::Standard, Scheme::Adaptive}) {
        IntegratorSettings s = adaptiveSettings(0.25, 2.0, 0.03, 0.99, true);
        s.integration.scheme = scheme;
        s = lit(s, ld, tf.range(), g.unit());
        IntegratorSettings unlit = s;
        unlit.lighting.enabled = false;
        PreintTables litTables = buildPreintTables(tf, 32, tableLengths(s.integration), 0.01, {}, true);
        PreintTables plain = buildPreintTables(tf, 32, tableLengths(s.integration), 0.01);
        CameraParams cam;
        cam.eye = dvec3(-10.0, -8.0, 12.0);
        cam.target = dvec3(4.0);
        cam.width = cam.height = 16;
        CameraBasis camera = makeCameraBasis(cam);
        Rendering a = renderReference(g, {Basis::Linear, 2.4, Gradient::Analytic}, litTables, s, camera);
        Rendering b = renderReference(g, {Basis::Linear, 2.4}, plain, unlit, camera);
        for (size_t p = 0; p < a.image.pixels.size(); ++p) {
            vec4 v = a.image.pixels[p];
            ASSERT_TRUE(std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z) && std::isfinite(v.w));
            EXPECT_NEAR(v.x, (ld.ambient + ld.diffuse) * b.image.pixels[p].x, 1e-5);
            EXPECT_NEAR(v.w, b.image.pixels[p].w, 1e-6);
        }
    }
}
