// Regular grids of more samples than one texel buffer holds: the renderer splits them into parts
// (GpuGrid, lib/bindings.glsl volumeSample) instead of refusing them.
#include <algorithm>

#include "support/test_scenes.h"
#include "support/test_settings.h"
#include "gpu_fixture.h"
#include "io/image_compare.h"
#include "reference/reference_renderer.h"
#include "render/renderer.h"

using namespace vmls;
using vmls::testing::GpuTest;

namespace {

PreintTables tablesFor(const TransferFunction& tf, const IntegratorSettings& s) {
    std::vector<double> lengths = tableLengths(s.integration);
    return buildPreintTables(tf, 128, lengths, lengths.back() / 4);
}

}  // namespace

class GpuLargeVolume : public GpuTest {};

TEST_F(GpuLargeVolume, SplitVolumeRendersAsOne) {
    // The 41^3 Marschner-Lobb grid (68,921 samples) in parts of 2^15: three texel buffers. Every
    // scheme and the reference kernels fetch the same samples, so the images are the same.
    RegularGrid grid = vmls::testing::marschnerLobbGrid();
    TransferFunction tf = vmls::testing::marschnerLobbTf();
    CameraBasis camera = vmls::testing::marschnerLobbCamera(32, 32);
    struct Case {
        const char* name;
        IntegratorSettings settings;
        Method method;
    };
    const Case cases[] = {
        {"standard", vmls::testing::standardSettings(0.5), Method::Mls},
        {"predicted", vmls::testing::predicted(vmls::testing::adaptiveSettings(0.25, 4.0, 0.01)),
         Method::Mls},
        {"bisection", vmls::testing::adaptiveSettings(0.25, 4.0, 0.01), Method::Mls},
        {"trilinear", vmls::testing::standardSettings(0.5), Method::Trilinear},
    };
    for (const Case& c : cases) {
        ReconstructionParams mls{Basis::Linear, 2.4};
        mls.method = c.method;
        PreintTables tables = tablesFor(tf, c.settings);
        Renderer renderer(ctx(), grid, mls, tables, c.settings);
        EXPECT_EQ(renderer.volumeParts(), 1u);
        Rendering whole = renderer.render(camera);
        renderer.setVolumePartLimit(40000);
        EXPECT_EQ(renderer.volumeParts(), 3u) << c.name;
        Rendering split = renderer.render(camera);
        ImageDiff d = compareImages(split.image, whole.image);
        std::printf("%s: 3 parts vs 1, RMSE %.3g, max %.3g, evaluations %llu vs %llu\n", c.name,
                    d.rmse, d.maxAbs, (unsigned long long)split.stats.mlsEvaluations,
                    (unsigned long long)whole.stats.mlsEvaluations);
        EXPECT_EQ(d.maxAbs, 0.0) << c.name;
        EXPECT_EQ(split.stats.mlsEvaluations, whole.stats.mlsEvaluations) << c.name;
        EXPECT_GT(whole.stats.mlsEvaluations, 0u) << c.name;
        EXPECT_EQ(split.stats.unfinishedRays, 0u) << c.name;
    }
}

TEST_F(GpuLargeVolume, MorePartsThanBindingsIsAClearError) {
    RegularGrid grid = vmls::testing::marschnerLobbGrid();
    IntegratorSettings settings = vmls::testing::standardSettings(0.5);
    PreintTables tables = tablesFor(vmls::testing::marschnerLobbTf(), settings);
    Renderer renderer(ctx(), grid, ReconstructionParams{Basis::Linear, 2.4}, tables, settings);
    try {
        renderer.setVolumePartLimit(20000);  // 2^14 per part: 5 parts
        FAIL() << "five parts were accepted";
    } catch (const Error& e) {
        std::printf("%s\n", e.what());
        EXPECT_NE(std::string(e.what()).find("68921 samples"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("texel buffers"), std::string::npos) << e.what();
    }
}

TEST_F(GpuLargeVolume, VolumePastOneTexelBufferMatchesCpuReference) {
    // A grid of 8 slices more than the device's maxTexelBufferElements (2^27 on lavapipe: 512 MiB
    // of floats, past its 128 MiB storage-buffer range too) holding a linear field, which MLS
    // reproduces exactly: the GPU image through both parts equals the CPU reference's.
    const size_t limit = ctx().limits().maxTexelBufferElements;
    if (limit > (size_t(1) << 28)) GTEST_SKIP() << "the device holds 2^28 samples in one buffer";
    RegularGrid grid;
    grid.dims = uvec3(512, 512, uint32_t(limit / (512 * 512)) + 8);
    grid.spacing = dvec3(1.0);
    grid.values.resize(size_t(grid.dims.x) * grid.dims.y * grid.dims.z);
    for (uint32_t k = 0; k < grid.dims.z; ++k)
        for (uint32_t j = 0; j < grid.dims.y; ++j)
            for (uint32_t i = 0; i < grid.dims.x; ++i)
                grid.values[grid.index(i, j, k)] = float(i + 0.5 * j + 2.0 * k);
    grid.updateValueRange();
    TransferFunction tf({{grid.minValue, dvec3(0.2, 0.4, 1.0), 0.0},
                         {grid.maxValue, dvec3(1.0, 0.6, 0.2), 0.004}},
                        {grid.minValue, grid.maxValue});
    IntegratorSettings settings = vmls::testing::standardSettings(4.0, 1.0);
    PreintTables tables = tablesFor(tf, settings);
    CameraParams cam;
    const Box box = grid.box();
    cam.target = 0.5 * (box.lo + box.hi);
    cam.eye = *cam.target + dvec3(-900.0, -1100.0, 700.0);
    cam.fov = 30.0;
    cam.width = 24;
    cam.height = 24;
    CameraBasis camera = makeCameraBasis(cam);
    ReconstructionParams mls{Basis::Linear, 1.5};
    Renderer renderer(ctx(), grid, mls, tables, settings);
    EXPECT_EQ(renderer.volumeParts(), 2u);
    Rendering gpu = renderer.render(camera);
    Rendering cpu = renderReference(grid, mls, tables, settings, camera);
    ImageDiff d = compareImages(gpu.image, cpu.image);
    double alpha = 0.0;
    for (const auto& p : cpu.image.pixels) alpha += p.w;
    alpha /= double(cpu.image.pixels.size());
    std::printf("%ux%ux%u grid (%zu samples, %zu per texel buffer): GPU vs CPU RMSE %.3g, "
                "mean alpha %.3f, %llu evaluations\n",
                grid.dims.x, grid.dims.y, grid.dims.z, grid.values.size(), limit, d.rmse, alpha,
                (unsigned long long)gpu.stats.mlsEvaluations);
    EXPECT_LE(d.rmse, 1e-4);
    EXPECT_GT(alpha, 0.1);
    EXPECT_EQ(gpu.stats.unfinishedRays, 0u);
}
