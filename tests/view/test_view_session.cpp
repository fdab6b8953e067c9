// The edits of vmls view's panel, made through the same code the panel runs (TransferEditor, then
// ViewSession), must reach the next frame: after each, the frame equals a render of the edited
// scene prepared from scratch, and differs from the frame before. A failed edit keeps the frames.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "gpu/gpu_fixture.h"
#include "io/image_compare.h"
#include "scene/auto_scheme.h"
#include "view/transfer_editor.h"
#include "scene/tables.h"
#include "view/view_session.h"

namespace vmls {
namespace {

const std::filesystem::path kSource = VMLS_SOURCE_DIR;

using ViewSessionTest = testing::GpuTest;

// What `vmls render` makes of `scene`: prepared, tabled and rendered from scratch.
Image renderFresh(const GpuContext& ctx, const Scene& scene, const CameraBasis& camera) {
    Prepared p = prepareScene(scene);
    double ms = 0.0;
    PreintTables tables = buildTables(p, ms);
    SceneRenderer renderer(ctx, p.renderInputs(), tables);
    return renderer.render(camera).image;
}

TEST_F(ViewSessionTest, TransferFunctionEditReachesTheNextFrame) {
    Prepared p = prepare(kSource / "scenes/marschner_lobb.toml",
                         {"camera.width=48", "camera.height=48"}, false);
    const CameraBasis camera = makeCameraBasis(p.scene.camera);
    ViewSession session(ctx(), std::move(p));
    const Image before = session.render(camera).image;

    // What a drag in the editor does: a point moved up, its colour picked, a point added.
    TransferEditor editor(session.scene().transfer, session.range());
    const size_t mid = editor.points() / 2;
    editor.movePoint(mid, editor.point(mid).s, editor.point(mid).tau * 0.5);
    editor.setColor(mid, dvec3(0.1, 1.0, 0.2));
    editor.addPoint(0.5 * (session.range().x + session.range().y));
    editor.addIso(0.3, dvec3(1.0, 0.0, 1.0), 6.0);
    session.setTransfer(editor.desc());
    EXPECT_TRUE(session.busy());
    EXPECT_TRUE(session.update(true));
    EXPECT_FALSE(session.busy());
    EXPECT_TRUE(session.error().empty()) << session.error();
    EXPECT_EQ(session.prepared().scene.transfer.isos.size(), editor.desc().isos.size());

    const Image after = session.render(camera).image;
    const Image fresh = renderFresh(ctx(), session.scene(), camera);
    ImageDiff changed = compareImages(before, after);
    ImageDiff same = compareImages(after, fresh);
    std::printf("transfer edit: frame change RMSE %.3g; next frame vs fresh render RMSE %.3g "
                "(max %.3g); tables %.0f ms, edit applied after %.0f ms\n",
                changed.rmse, same.rmse, same.maxAbs, session.tableMs(), session.editMs());
    EXPECT_GT(changed.rmse, 1e-2);
    EXPECT_LE(same.maxAbs, 1e-6);
}

TEST_F(ViewSessionTest, OverlappingIsoPeaksAreRefusedAndTheFramesStay) {
    Prepared p = prepare(kSource / "scenes/marschner_lobb.toml",
                         {"camera.width=32", "camera.height=32"}, false);
    const CameraBasis camera = makeCameraBasis(p.scene.camera);
    ViewSession session(ctx(), std::move(p));
    const Image before = session.render(camera).image;
    const size_t isosBefore = session.scene().transfer.isos.size();

    TransferEditor editor(session.scene().transfer, session.range());
    editor.addIso(0.40, dvec3(1.0), 4.0);
    editor.addIso(0.405, dvec3(1.0), 4.0);  // windows of 1% of the range overlap
    session.setTransfer(editor.desc());
    session.update(true);
    std::printf("refused edit: %s\n", session.error().c_str());
    EXPECT_NE(session.error().find("transfer.iso"), std::string::npos) << session.error();
    EXPECT_EQ(session.scene().transfer.isos.size(), isosBefore);  // back to what is shown
    EXPECT_EQ(compareImages(before, session.render(camera).image).maxAbs, 0.0);
}

TEST_F(ViewSessionTest, IntegrationReconstructionAndLightingEditsReachTheNextFrame) {
    Prepared p = prepare(kSource / "scenes/marschner_lobb.toml",
                         {"camera.width=40", "camera.height=40"}, false);
    const CameraBasis camera = makeCameraBasis(p.scene.camera);
    ViewSession session(ctx(), std::move(p));
    Image last = session.render(camera).image;
    auto check = [&](const char* what) {
        // Frames go on (the old state) while the worker builds the new renderer: under the
        // validation layer, which reports any unsynchronized use of a Vulkan object.
        bool applied = false;
        int framesMeanwhile = 0;
        while (!applied && session.busy()) {
            session.render(camera);
            ++framesMeanwhile;
            applied = session.update();
        }
        if (!applied) applied = session.update(true);
        ASSERT_TRUE(applied) << what;
        std::printf("%s: %d frames rendered while it was built\n", what, framesMeanwhile);
        ASSERT_TRUE(session.error().empty()) << what << ": " << session.error();
        Image next = session.render(camera).image;
        ImageDiff changed = compareImages(last, next);
        ImageDiff same = compareImages(next, renderFresh(ctx(), session.scene(), camera));
        std::printf("%s: frame change RMSE %.3g, vs fresh render max %.3g\n", what, changed.rmse,
                    same.maxAbs);
        EXPECT_GT(changed.rmse, 1e-4) << what;
        EXPECT_LE(same.maxAbs, 1e-6) << what;
        last = std::move(next);
    };
    IntegrationParams integration = session.scene().integration;
    integration.scheme = Scheme::Standard;
    integration.step = 0.25;
    session.setIntegration(integration);
    check("integration: standard, step 0.25");

    ReconstructionParams reconstruction = session.scene().reconstruction;
    reconstruction.basis = Basis::Quadratic;
    reconstruction.support = 2.0;
    reconstruction.supportGiven = true;
    session.setReconstruction(reconstruction);
    check("reconstruction: quadratic, support 2");

    LightingParams lighting = session.scene().lighting;
    lighting.enabled = true;
    lighting.specular = 0.6;
    session.setLighting(lighting);
    check("lighting: on, specular 0.6");

    // An impossible value is refused with the reader's message, and the frames stay.
    integration = session.scene().integration;
    integration.opacityCutoff = 1.5;
    session.setIntegration(integration);
    session.update(true);
    std::printf("refused edit: %s\n", session.error().c_str());
    EXPECT_NE(session.error().find("opacity_cutoff"), std::string::npos) << session.error();
    EXPECT_EQ(compareImages(last, session.render(camera).image).maxAbs, 0.0);
}

// scheme = "auto" in the window: chosen when the session starts, kept across transfer-function
// edits (the scene still asks for auto), chosen again on an integration edit, on the worker.
TEST_F(ViewSessionTest, AutoSchemeIsChosenOnceAndAgainOnSettingsEdits) {
    Prepared p = prepare(kSource / "scenes/marschner_lobb.toml",
                         {"camera.width=40", "camera.height=40", "integration.scheme=auto"}, false);
    const CameraBasis camera = makeCameraBasis(p.scene.camera);
    ViewSession session(ctx(), std::move(p));
    ASSERT_TRUE(session.prepared().autoChoice);
    const auto first = session.prepared().autoChoice;
    EXPECT_EQ(session.scene().integration.scheme, Scheme::Auto);
    EXPECT_EQ(session.prepared().scene.integration.scheme, first->chosen.scheme);
    session.render(camera);

    TransferEditor editor(session.scene().transfer, session.range());
    editor.addIso(0.3, dvec3(1.0, 0.0, 1.0), 6.0);
    session.setTransfer(editor.desc());
    ASSERT_TRUE(session.update(true));
    ASSERT_TRUE(session.error().empty()) << session.error();
    EXPECT_EQ(session.prepared().autoChoice, first);  // no new pilot
    EXPECT_EQ(session.scene().integration.scheme, Scheme::Auto);
    session.render(camera);

    IntegrationParams integration = session.scene().integration;
    integration.targetRmse = 0.002;
    session.setIntegration(integration);
    ASSERT_TRUE(session.update(true));
    ASSERT_TRUE(session.error().empty()) << session.error();
    ASSERT_TRUE(session.prepared().autoChoice);
    const AutoChoice& again = *session.prepared().autoChoice;
    std::printf("window: %s; after target 0.002: %s\n", first->summary().c_str(),
                again.summary().c_str());
    EXPECT_NE(session.prepared().autoChoice, first);
    EXPECT_EQ(again.targetRmse, 0.002);
    EXPECT_LE(again.pilotRmse, first->pilotRmse);
    EXPECT_EQ(session.scene().integration.scheme, Scheme::Auto);
    session.render(camera);
}

TEST_F(ViewSessionTest, SupportEditOfAMeshPreparesItsSupportsAgain) {
    Prepared p = prepare(kSource / "scenes/torso.toml", {"camera.width=40", "camera.height=40"}, false);
    const CameraBasis camera = makeCameraBasis(p.scene.camera);
    ViewSession session(ctx(), std::move(p));
    const Image before = session.render(camera).image;
    const double radiusBefore = session.prepared().irregular->points.radii[0];
    ReconstructionParams reconstruction = session.scene().reconstruction;
    reconstruction.support = 2.0;
    reconstruction.supportGiven = true;
    session.setReconstruction(reconstruction);
    ASSERT_TRUE(session.update(true));
    ASSERT_TRUE(session.error().empty()) << session.error();
    const double radiusAfter = session.prepared().irregular->points.radii[0];
    const Image after = session.render(camera).image;
    ImageDiff changed = compareImages(before, after);
    ImageDiff same = compareImages(after, renderFresh(ctx(), session.scene(), camera));
    std::printf("torso support 1.4 -> 2: radius of sample 0 %.4g -> %.4g, frame change RMSE %.3g, "
                "vs fresh render max %.3g\n", radiusBefore, radiusAfter, changed.rmse, same.maxAbs);
    EXPECT_NEAR(radiusAfter / radiusBefore, 2.0 / kMeshSupport, 1e-9);
    EXPECT_GT(changed.rmse, 1e-4);
    EXPECT_LE(same.maxAbs, 1e-6);
}

}  // namespace
}  // namespace vmls
