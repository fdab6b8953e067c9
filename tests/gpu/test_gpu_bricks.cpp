// Data past one binding on one device: a volume whose arrays exceed the binding limit renders in
// bricks one after the other (distributed/bricked_render), equal to the image of one render.
#include <string>
#include <utility>
#include <vector>

#include "distributed/bricked_render.h"
#include "gpu_fixture.h"
#include "io/image_compare.h"
#include "scene/prepared_scene.h"
#include "scene/tables.h"

using namespace vmls;
using vmls::testing::GpuTest;

namespace {

struct Loaded {
    Prepared p;
    PreintTables tables;
    CameraBasis camera;
};

Loaded load(const std::string& name, std::vector<std::string> overrides) {
    // The default opacity cutoff: each brick continues the rays of the bricks in front, so a
    // ray stops where one render's does.
    for (const char* o : {"camera.width=48", "camera.height=48", "integration.scheme=standard"})
        overrides.emplace_back(o);
    Loaded s{prepare(std::string(VMLS_SOURCE_DIR) + "/scenes/" + name, overrides, false), {}, {}};
    double ms = 0.0;
    s.tables = buildTables(s.p, ms);
    s.camera = makeCameraBasis(s.p.scene.camera);
    return s;
}

}  // namespace

class GpuBricks : public GpuTest {};

TEST_F(GpuBricks, ArraysPastTheBindingRenderInBricksAsOne) {
    // The binding limit lowered below the volume's largest array (the octree's references, the
    // grid's samples per part): the render splits the volume into bricks that fit.
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"torso.toml", "reconstruction.method=mls"},
        {"torso.toml", "reconstruction.method=tet_linear"},  // the tets split, not the vertices
        {"torus_tets.toml", "reconstruction.method=mls"},
        {"marschner_lobb.toml", "reconstruction.method=mls"}};
    for (const auto& [file, method] : cases) {
        const std::string name = file + " " + method;
        Loaded s = load(file, {"lighting.enabled=true", method});
        const Rendering whole = renderFitting(ctx(), s.p, s.tables, s.camera);
        EXPECT_EQ(whole.stats.bricks, 1u) << name;
        const size_t largest = largestVolumeArray(s.p);
        const Rendering split = renderFitting(ctx(), s.p, s.tables, s.camera, largest / 3);
        const ImageDiff d = compareImages(split.image, whole.image);
        std::printf("%s: %u bricks (largest array %zu, limit %zu), RMSE %.3g, max %.3g\n", name.c_str(),
                    split.stats.bricks, largest, largest / 3, d.rmse, d.maxAbs);
        EXPECT_GE(split.stats.bricks, 3u) << name;
        EXPECT_LE(d.rmse, 1e-5) << name;  // fails on NaN
        EXPECT_GT(whole.stats.mlsEvaluations, 0u) << name;
    }
}

TEST_F(GpuBricks, SkippedShareIsWeightedByLength) {
    // Without early termination every ray crosses every brick on its path: the bricks' ray
    // lengths add up to the whole render's, and the share leapt over is theirs summed (each
    // brick's own macrocells may skip a little more than the whole volume's).
    Loaded s = load("headsq.toml", {"integration.opacity_cutoff=1.0"});
    const Rendering whole = renderFitting(ctx(), s.p, s.tables, s.camera);
    const Rendering split = renderFitting(ctx(), s.p, s.tables, s.camera, largestVolumeArray(s.p) / 3);
    std::printf("headsq: %u bricks, ray length %.6g in bricks, %.6g whole; skipped share %.4f, "
                "%.4f whole\n", split.stats.bricks, split.stats.enteredLength,
                whole.stats.enteredLength, split.stats.skippedShare(), whole.stats.skippedShare());
    EXPECT_GE(split.stats.bricks, 3u);
    EXPECT_GT(whole.stats.skippedShare(), 0.1);
    EXPECT_NEAR(split.stats.enteredLength, whole.stats.enteredLength, 0.01 * whole.stats.enteredLength);
    // 3e-4 apart here; a mean of the bricks' shares is 5e-3 off.
    EXPECT_NEAR(split.stats.skippedShare(), whole.stats.skippedShare(), 0.002);
}

TEST_F(GpuBricks, NoSplitThatFitsIsAClearError) {
    Loaded s = load("marschner_lobb.toml", {});
    try {
        renderFitting(ctx(), s.p, s.tables, s.camera, 2);
        FAIL() << "no error";
    } catch (const Error& e) {
        std::printf("%s\n", e.what());
        EXPECT_NE(std::string(e.what()).find("do not fit one binding"), std::string::npos) << e.what();
    }
}
