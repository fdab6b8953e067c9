// Empty-space skipping: the value ranges hold every value the reconstruction takes (with the
// overshoot measured and bounded), leaping changes no image on the GPU or the CPU, a thin opaque
// feature in empty space is kept, and ranges without the support's reach would lose it.
#include <cmath>
#include <random>

#include "gpu_fixture.h"
#include "io/image_compare.h"
#include "reference/mls_reference.h"
#include "reference/reference_renderer.h"
#include "render/renderer.h"
#include "render/scene_renderer.h"
#include "scene/prepared_scene.h"
#include "scene/tables.h"
#include "scene/value_ranges.h"
#include "support/test_grids.h"
#include "support/test_settings.h"

using namespace vmls;
using vmls::testing::GpuTest;

namespace {

const std::filesystem::path kSource = VMLS_SOURCE_DIR;

// Values outside a macrocell's range at random points of the grid's box (CPU reference, double),
// and the largest overshoot seen, in units of the half range of the samples reaching the cell.
struct BoundCheck {
    size_t outside = 0, points = 0;
};

BoundCheck checkGridBound(const RegularGrid& grid, const ReconstructionParams& mls,
                          const ValueRangeGrid& ranges, size_t n, uint32_t seed) {
    BoundCheck out;
    for (const dvec3& x : vmls::testing::randomPoints(grid.box(), n, seed)) {
        const double f = mlsGrid(grid, mls, x).value;
        const vec2 r = ranges.ranges[ranges.index(ranges.cellOf(x))];
        out.points++;
        if (!(f >= double(r.x) && f <= double(r.y))) out.outside++;
    }
    return out;
}

// The ranges of gridValueRanges but with the samples' values only: no support reach and no
// overshoot (an unsafe structure, for the negative controls).
ValueRangeGrid unsafeGridRanges(const RegularGrid& grid, double overshoot, bool reach,
                                const ReconstructionParams& mls) {
    const Box box = grid.box();
    ValueRangeBuilder b(box, ValueRangeGrid(*gridValueRanges(grid, mls)).dims);
    const dvec3 half = reach ? mls.support * grid.spacing : dvec3(0.0);
    for (uint32_t k = 0; k < grid.dims.z; ++k)
        for (uint32_t j = 0; j < grid.dims.y; ++j)
            for (uint32_t i = 0; i < grid.dims.x; ++i) {
                const dvec3 x = grid.origin + dvec3(i, j, k) * grid.spacing;
                b.add(x - half, x + half, grid.samples()[grid.index(i, j, k)]);
            }
    return b.finish(overshoot, 0.0);
}

// The distance from the centre on [-1, 1]^3: a shell of the transfer function is a sphere, with
// empty space inside and outside it.
RegularGrid sphereGrid() {
    return vmls::testing::gridOf(uvec3(65), dvec3(-1.0), dvec3(2.0 / 64.0),
                                 [](const dvec3& p) { return glm::length(p); });
}

// Opaque only on the shell 0.55 .. 0.75 of the distance, transparent elsewhere.
TransferFunction shellTf() {
    return TransferFunction({{0.0, dvec3(0.2, 0.4, 1.0), 0.0},
                             {0.55, dvec3(0.2, 0.4, 1.0), 0.0},
                             {0.6, dvec3(0.3, 0.6, 1.0), 0.4},
                             {0.65, dvec3(1.0, 0.8, 0.3), 3.0},
                             {0.7, dvec3(0.9, 0.3, 0.2), 0.4},
                             {0.75, dvec3(0.9, 0.3, 0.2), 0.0},
                             {2.0, dvec3(0.9, 0.3, 0.2), 0.0}},
                            {0.0, 1.8});
}

CameraBasis obliqueCamera(uint32_t size) {
    CameraParams cam;
    cam.eye = dvec3(2.2, -3.1, 1.7);
    cam.target = dvec3(0.05, 0.0, -0.02);
    cam.fov = 34.0;
    cam.width = size;
    cam.height = size;
    return makeCameraBasis(cam);
}

PreintTables tablesFor(const TransferFunction& tf, const IntegratorSettings& s) {
    std::vector<double> lengths = tableLengths(s.integration);
    return buildPreintTables(tf, 128, lengths, lengths.back() / 4, {}, s.lighting.enabled);
}

double meanAlpha(const Image& image) {
    double a = 0.0;
    for (const vec4& p : image.pixels) a += p.w;
    return a / double(image.pixels.size());
}

}  // namespace

// MLS overshoots its samples: at a point near a corner, the data +-1 with the signs of the shape
// functions there (found by linearity, one unit sample at a time) reconstruct to sum |phi_i| > 1.
// That worst case stays below the measured bound, and the ranges of that data hold it; at 20,000
// random points of the Marschner-Lobb grid every value lies in its macrocell's range.
TEST(SkipRanges, OvershootIsBoundedOnGrids) {
    ReconstructionParams interpolating{Basis::Linear, 2.0};
    interpolating.weight = Weight::Interpolating;
    const ReconstructionParams cases[] = {{Basis::Linear, 2.4}, {Basis::Quadratic, 3.0}, interpolating};
    for (const ReconstructionParams& mls : cases) {
        RegularGrid unit = vmls::testing::gridOf(uvec3(8), dvec3(0.0), dvec3(1.0),
                                                 [](const dvec3&) { return 0.0; });
        // The point of the largest Lebesgue function among those every eighth spacing.
        dvec3 x0(0.0);
        double largest = 0.0;
        for (int k = 0; k <= 24; ++k)
            for (int j = 0; j <= k; ++j)
                for (int i = 0; i <= j; ++i) {
                    double lebesgue = 0.0;
                    const dvec3 x = dvec3(i, j, k) / 8.0;
                    mlsGrid(unit, mls, x, &lebesgue);
                    if (lebesgue > largest) largest = lebesgue, x0 = x;
                }
        RegularGrid worst = unit;
        for (size_t i = 0; i < unit.values.size(); ++i) {
            unit.values.assign(unit.values.size(), 0.0f);
            unit.values[i] = 1.0f;
            worst.values[i] = mlsGrid(unit, mls, x0).value < 0.0 ? -1.0f : 1.0f;
        }
        worst.updateValueRange();
        const double f = mlsGrid(worst, mls, x0).value;
        auto worstRanges = gridValueRanges(worst, mls);
        const vec2 r = worstRanges->ranges[worstRanges->index(worstRanges->cellOf(x0))];

        const RegularGrid ml = vmls::testing::marschnerLobbGrid();
        auto ranges = gridValueRanges(ml, mls);
        BoundCheck check = checkGridBound(ml, mls, *ranges, 20000, 7);
        std::printf("%s basis, support %.1f, %s weight: worst-case overshoot %.3f (samples +-1), "
                    "bound %.3f, its macrocell's range [%.3f, %.3f]; Marschner-Lobb: outside the "
                    "ranges %zu of %zu points\n",
                    toString(mls.basis).data(), mls.support, toString(mls.weight).data(), f,
                    ranges->overshoot, r.x, r.y, check.outside, check.points);
        EXPECT_NEAR(f, largest, 1e-9);
        if (mls.weight == Weight::Wendland) EXPECT_GT(f, 1.05) << "no overshoot to bound";
        EXPECT_LE(f, worstRanges->overshoot);
        EXPECT_TRUE(f >= r.x && f <= r.y);
        EXPECT_EQ(check.outside, 0u);
    }
    EXPECT_EQ(gridOvershootBound({Basis::Constant, 2.0}, uvec3(8)), 1.0);
}

// The same on the Utah torso's mesh (MLS over its vertices): random points inside random tets, the
// CPU reference's values, and the GPU's float values through the same octree.
class GpuSkip : public GpuTest {};

TEST_F(GpuSkip, OvershootIsBoundedOnAMesh) {
    Prepared p = prepare(kSource / "scenes/torso.toml", {}, false);
    ASSERT_TRUE(p.irregular && p.ranges);
    const IrregularVolume& v = *p.irregular;
    const ValueRangeGrid& ranges = *p.ranges;
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<dvec3> points;
    for (int s = 0; s < 20000; ++s) {
        const Tet& t = v.mesh.tets[size_t(u(rng) * double(v.mesh.tets.size() - 1))];
        dvec4 l(u(rng), u(rng), u(rng), u(rng));
        l /= l.x + l.y + l.z + l.w;
        points.push_back(l.x * v.mesh.points[t[0]] + l.y * v.mesh.points[t[1]] +
                         l.z * v.mesh.points[t[2]] + l.w * v.mesh.points[t[3]]);
    }
    std::vector<shared::ProbeResult> gpu =
        probeMlsPoints(ctx(), v.points, v.octree, p.scene.reconstruction, points);
    size_t cpuOutside = 0, gpuOutside = 0;
    for (size_t i = 0; i < points.size(); ++i) {
        const vec2 r = ranges.ranges[ranges.index(ranges.cellOf(points[i]))];
        const double f = mlsPoints(v.points, v.octree, p.scene.reconstruction, points[i]).value;
        const double g = gpu[i].valueGradient.x;
        cpuOutside += !(f >= r.x && f <= r.y);
        gpuOutside += !(g >= r.x && g <= r.y);
    }
    std::printf("torso: overshoot bound %.3f, %u x %u x %u macrocells; outside the ranges: CPU %zu, "
                "GPU %zu of %zu points\n", ranges.overshoot, ranges.dims.x, ranges.dims.y,
                ranges.dims.z, cpuOutside, gpuOutside, points.size());
    EXPECT_EQ(cpuOutside, 0u);
    EXPECT_EQ(gpuOutside, 0u);
}

// Leaping changes no image: both schemes, shaded and not, on the GPU (RMSE against the render
// without skipping) and on the CPU, with far fewer evaluations; GPU and CPU agree with skipping.
TEST_F(GpuSkip, SameImagesWithFewerEvaluations) {
    const RegularGrid grid = sphereGrid();
    const ReconstructionParams mls{Basis::Linear, 2.4};
    auto ranges = gridValueRanges(grid, mls);
    LightingParams light;
    light.enabled = true;
    const struct {
        const char* name;
        IntegratorSettings settings;
    } cases[] = {
        {"standard", vmls::testing::standardSettings(0.5)},
        {"adaptive", vmls::testing::adaptiveSettings(0.16, 2.0, 0.03)},
        {"standard shaded",
         vmls::testing::lit(vmls::testing::standardSettings(0.5), light, {0.0, 1.8}, grid.unit())},
        {"adaptive shaded", vmls::testing::lit(vmls::testing::adaptiveSettings(0.16, 2.0, 0.03),
                                              light, {0.0, 1.8}, grid.unit())},
        {"predicted", vmls::testing::predicted(vmls::testing::adaptiveSettings(0.16, 2.0, 0.03))},
        {"predicted shaded",
         vmls::testing::lit(vmls::testing::predicted(vmls::testing::adaptiveSettings(0.16, 2.0, 0.03)),
                            light, {0.0, 1.8}, grid.unit())},
    };
    const CameraBasis camera = obliqueCamera(48);
    for (const auto& c : cases) {
        PreintTables tables = tablesFor(shellTf(), c.settings);
        Renderer plain(ctx(), grid, mls, tables, c.settings);
        Renderer skipping(ctx(), grid, mls, tables, c.settings);
        skipping.setValueRanges(ranges.get());
        Rendering a = plain.render(camera), b = skipping.render(camera);
        Field field = gridField(grid, mls);
        Rendering cpuPlain = renderReference(field, tables, c.settings, camera);
        field.ranges = ranges.get();
        Rendering cpuSkip = renderReference(field, tables, c.settings, camera);
        const double gpuRmse = compareImages(a.image, b.image).rmse;
        const double cpuRmse = compareImages(cpuPlain.image, cpuSkip.image).rmse;
        const double twins = compareImages(b.image, cpuSkip.image).rmse;
        std::printf("%s: skipped %.0f%% of the ray length; evaluations GPU %llu -> %llu, CPU %llu "
                    "-> %llu; RMSE with/without GPU %.3g, CPU %.3g; GPU vs CPU %.3g\n",
                    c.name, 100.0 * b.stats.skippedShare(), (unsigned long long)a.stats.mlsEvaluations,
                    (unsigned long long)b.stats.mlsEvaluations,
                    (unsigned long long)cpuPlain.stats.mlsEvaluations,
                    (unsigned long long)cpuSkip.stats.mlsEvaluations, gpuRmse, cpuRmse, twins);
        EXPECT_GT(meanAlpha(a.image), 0.1) << "the shell is not in view";
        EXPECT_LE(gpuRmse, 1e-6);
        EXPECT_LE(cpuRmse, 1e-9);
        EXPECT_LE(twins, 1e-3);
        EXPECT_GT(b.stats.skippedShare(), 0.3);
        EXPECT_LT(double(b.stats.mlsEvaluations), 0.8 * double(a.stats.mlsEvaluations));
        EXPECT_LT(double(cpuSkip.stats.mlsEvaluations), 0.8 * double(cpuPlain.stats.mlsEvaluations));
        EXPECT_NEAR(double(b.stats.mlsEvaluations), double(cpuSkip.stats.mlsEvaluations),
                    5e-3 * double(cpuSkip.stats.mlsEvaluations));
        EXPECT_EQ(b.stats.unfinishedRays, 0u);
    }
}

// A slab one sample thick in an otherwise empty grid: with skipping it renders exactly as without
// (even with a loop-trip budget that cuts rays into many passes); ranges without the supports'
// reach mark the macrocell its blur spills into as transparent and lose part of it.
TEST_F(GpuSkip, ThinFeatureInEmptySpaceIsKept) {
    RegularGrid grid = vmls::testing::gridOf(uvec3(48), dvec3(0.0), dvec3(1.0),
                                             [](const dvec3& p) { return p.x == 23.0 ? 1.0 : 0.0; });
    const ReconstructionParams mls{Basis::Linear, 2.4};
    auto ranges = gridValueRanges(grid, mls);
    const TransferFunction tf({{0.0, dvec3(1.0), 0.0},
                               {0.02, dvec3(1.0), 0.0},
                               {0.05, dvec3(1.0, 0.7, 0.3), 1.5},
                               {1.0, dvec3(1.0, 0.7, 0.3), 1.5}},
                              {0.0, 1.0});
    CameraParams cam;
    cam.eye = dvec3(80.0, 30.0, 36.0);
    cam.target = dvec3(23.0, 23.5, 23.5);
    cam.fov = 40.0;
    cam.width = cam.height = 48;
    const CameraBasis camera = makeCameraBasis(cam);
    for (const IntegratorSettings& settings :
         {vmls::testing::standardSettings(0.5), vmls::testing::adaptiveSettings(0.16, 2.0, 0.03),
          vmls::testing::predicted(vmls::testing::adaptiveSettings(0.16, 2.0, 0.03))}) {
        PreintTables tables = tablesFor(tf, settings);
        Renderer plain(ctx(), grid, mls, tables, settings);
        Renderer skipping(ctx(), grid, mls, tables, settings);
        skipping.setValueRanges(ranges.get());
        Renderer cut(ctx(), grid, mls, tables, settings);
        cut.setValueRanges(ranges.get());
        cut.setTripBudget(settings.integration.scheme == Scheme::Adaptive ? 3000 : 1500);
        ValueRangeGrid bare = unsafeGridRanges(grid, 1.0, false, mls);
        Renderer unsafe(ctx(), grid, mls, tables, settings);
        unsafe.setValueRanges(&bare);
        Rendering a = plain.render(camera), b = skipping.render(camera), c = cut.render(camera),
                  d = unsafe.render(camera);
        const double safeRmse = compareImages(a.image, b.image).rmse;
        const double cutRmse = compareImages(a.image, c.image).rmse;
        const double unsafeRmse = compareImages(a.image, d.image).rmse;
        std::printf("%s: slab mean alpha %.3f; skipped %.0f%%; RMSE with/without skipping %.3g "
                    "(%u passes: %.3g); without the supports' reach %.3g\n",
                    settings.integration.subdivision == Subdivision::Predicted
                        ? "predicted"
                        : toString(settings.integration.scheme).data(),
                    meanAlpha(a.image),
                    100.0 * b.stats.skippedShare(), safeRmse, c.stats.passes, cutRmse, unsafeRmse);
        EXPECT_GT(meanAlpha(a.image), 0.2);
        EXPECT_GT(b.stats.skippedShare(), 0.3);
        EXPECT_LE(safeRmse, 1e-6);
        EXPECT_LE(cutRmse, 1e-6);
        EXPECT_GT(c.stats.passes, b.stats.passes);
        EXPECT_EQ(c.stats.unfinishedRays, 0u);
        EXPECT_GT(unsafeRmse, 1e-3) << "the negative control kept the feature";
    }
}

// The scene key switches skipping off; on real data (the Utah torso's mesh, the bucky ball's grid)
// the scene renderer's images with and without it agree.
TEST_F(GpuSkip, SceneKeyAndRealData) {
    const struct {
        const char* scene;
        std::vector<std::string> overrides;
    } cases[] = {
        {"scenes/torso.toml", {"integration.scheme=standard", "integration.step=1.0"}},
        {"scenes/torso.toml", {"integration.scheme=adaptive", "integration.subdivision=bisection"}},
        {"scenes/torso.toml", {"integration.scheme=adaptive", "integration.subdivision=predicted"}},
        {"scenes/bucky.toml", {"integration.scheme=adaptive", "integration.subdivision=bisection"}},
        {"scenes/bucky.toml", {"integration.scheme=adaptive", "integration.subdivision=predicted"}},
    };
    for (const auto& c : cases) {
        std::vector<std::string> on = c.overrides, off = c.overrides;
        on.insert(on.end(), {"camera.width=48", "camera.height=48"});
        off.insert(off.end(), {"camera.width=48", "camera.height=48", "integration.skip_empty=false"});
        Prepared pOn = prepare(kSource / c.scene, on, false);
        Prepared pOff = prepare(kSource / c.scene, off, false);
        if (!pOn.irregular && !std::filesystem::exists(pOn.scene.volume.file))
            GTEST_SKIP() << "missing " << pOn.scene.volume.file;
        EXPECT_TRUE(pOn.ranges);
        EXPECT_FALSE(pOff.ranges);
        double ms = 0.0;
        PreintTables tables = buildTables(pOn, ms);
        const CameraBasis camera = makeCameraBasis(pOn.scene.camera);
        SceneRenderer rOn(ctx(), pOn.renderInputs(), tables), rOff(ctx(), pOff.renderInputs(), tables);
        Rendering a = rOn.render(camera), b = rOff.render(camera);
        const double e = compareImages(a.image, b.image).rmse;
        std::printf("%s %s: transparent macrocells %.0f%%, skipped %.0f%%, evaluations %llu -> "
                    "%llu, RMSE %.3g\n", c.scene, c.overrides[0].c_str(),
                    100.0 * a.stats.transparentCells, 100.0 * a.stats.skippedShare(),
                    (unsigned long long)b.stats.mlsEvaluations,
                    (unsigned long long)a.stats.mlsEvaluations, e);
        EXPECT_FALSE(b.stats.skipEmpty);
        // Skipping is on exactly where enough macrocells are transparent to pay for its checks.
        EXPECT_EQ(a.stats.skipEmpty, a.stats.transparentCells >= kSkipMinTransparentShare);
        EXPECT_LE(e, 1e-5);
        EXPECT_LE(a.stats.mlsEvaluations, b.stats.mlsEvaluations);
    }
}
