// scheme = "auto": on four scenes (an analytic grid, a raw grid, a tet mesh, a curvilinear grid
// with ellipsoids) the choice's image meets target_rmse against the truth render (vmls render
// --truth), at a size larger than the pilot's so that the pilot only estimates the error.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "gpu_fixture.h"
#include "io/image_compare.h"
#include "scene/auto_scheme.h"
#include "scene/outputs.h"
#include "scene/prepared_scene.h"
#include "scene/tables.h"

namespace vmls {
namespace {

using testing::GpuTest;

const std::filesystem::path kSource = VMLS_SOURCE_DIR;

class GpuAuto : public GpuTest {
protected:
    Rendering render(const Prepared& p) {
        double ms = 0.0;
        PreintTables tables = buildTables(p, ms);
        SceneRenderer renderer(ctx(), p.renderInputs(), tables);
        Rendering r = renderer.render(makeCameraBasis(p.scene.camera));
        EXPECT_EQ(r.stats.unfinishedRays, 0u);
        return r;
    }
};

// The RMSE side of the acceptance: the choice meets the target against --truth on every scene.
TEST_F(GpuAuto, MeetsTheTargetAgainstTheTruth) {
    const struct {
        const char* scene;
        double target;
        std::vector<std::string> overrides;
    } cases[] = {
        {"scenes/marschner_lobb.toml", 0.01, {}},
        {"scenes/bucky.toml", 0.01, {}},
        {"scenes/torso.toml", 0.01, {}},
        // (The blunt fin's truth_step is a quarter of its l_min: its unit is tiny.)
        {"scenes/bluntfin.toml", 0.01, {}},
        // A tighter target on one scene: the choice moves to finer settings.
        {"scenes/bucky.toml", 0.003, {}},
    };
    for (const auto& c : cases) {
        SCOPED_TRACE(c.scene);
        std::vector<std::string> sets = c.overrides;
        sets.insert(sets.end(), {"camera.width=96", "camera.height=96", "integration.scheme=auto",
                                 cat("integration.target_rmse=", c.target)});
        Prepared p = prepare(kSource / c.scene, sets, false);  // data from ../shared/data
        resolveAutoScheme(p, ctx(), true);
        ASSERT_TRUE(p.autoChoice);
        const AutoChoice& choice = *p.autoChoice;
        EXPECT_NE(p.scene.integration.scheme, Scheme::Auto);
        EXPECT_EQ(p.scene.integration.scheme, choice.chosen.scheme);
        EXPECT_EQ(choice.pilotWidth, 64u);
        EXPECT_EQ(choice.pilotHeight, 64u);
        EXPECT_TRUE(choice.met) << choice.warning.value_or("");
        EXPECT_LE(choice.pilotRmse, kAutoMargin * c.target);
        EXPECT_GE(choice.candidates.size(), 2u);

        const Rendering image = render(p);
        const Rendering truth = render(prepare(kSource / c.scene, sets, true));
        const double rmse = compareImages(image.image, truth.image).rmse;
        std::printf("%s target %g: %s, pilot RMSE %.3g, RMSE at 96x96 %.3g, %zu candidates, "
                    "pilot %.0f ms\n", c.scene, c.target, choice.summary().c_str(),
                    choice.pilotRmse, rmse, choice.candidates.size(), choice.pilotMs);
        EXPECT_LE(rmse, c.target);  // false for NaN

        // The stats JSON records the choice.
        const std::string json = statsJson(p, image.stats, "gpu").str();
        EXPECT_NE(json.find("\"auto_choice\""), std::string::npos);
        EXPECT_NE(json.find("\"pilot_rmse\""), std::string::npos);
    }
}

// An unreachable target takes the most accurate candidate and says so.
TEST_F(GpuAuto, UnreachableTargetWarnsAndTakesTheMostAccurate) {
    Prepared p = prepare(kSource / "scenes/marschner_lobb.toml",
                         {"camera.width=32", "camera.height=32", "integration.scheme=auto",
                          "integration.target_rmse=1e-9"},
                         false);
    resolveAutoScheme(p, ctx(), true);
    ASSERT_TRUE(p.autoChoice);
    const AutoChoice& choice = *p.autoChoice;
    EXPECT_FALSE(choice.met);
    ASSERT_TRUE(choice.warning);
    EXPECT_NE(choice.warning->find("target_rmse"), std::string::npos) << *choice.warning;
    EXPECT_EQ(choice.pilotWidth, 32u);  // an image this small is its own pilot
    double lowest = INFINITY;
    for (const AutoCandidate& c : choice.candidates) lowest = std::min(lowest, c.rmse);
    EXPECT_EQ(choice.pilotRmse, lowest);
}

// Other schemes pass through; an unresolved "auto" never reaches the tables.
TEST_F(GpuAuto, OnlyAutoIsResolved) {
    Prepared p = prepare(kSource / "scenes/marschner_lobb.toml",
                         {"camera.width=16", "camera.height=16", "integration.scheme=standard"},
                         false);
    resolveAutoScheme(p, ctx(), true);
    EXPECT_FALSE(p.autoChoice);
    EXPECT_EQ(p.scene.integration.scheme, Scheme::Standard);
    Prepared q = prepare(kSource / "scenes/marschner_lobb.toml",
                         {"camera.width=16", "camera.height=16", "integration.scheme=auto"}, false);
    double ms = 0.0;
    EXPECT_THROW(buildTables(q, ms), Error);
}

}  // namespace
}  // namespace vmls
