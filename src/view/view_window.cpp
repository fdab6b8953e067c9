// vmls view's set-up: display, scene, presenting device, window, panel and session, then a loop.
#include "view/view_window.h"

#include <algorithm>
#include <iostream>
#include <optional>
#include <string>
#include <utility>

#include "core/error.h"
#include "scene/auto_scheme.h"
#include "scene/prepared_scene.h"
#include "scene/stability_warnings.h"
#include "view/frame_drawer.h"
#include "view/frame_loops.h"
#include "view/panel.h"
#include "view/presenter.h"
#include "view/view_session.h"
#include "view/window.h"

namespace vmls {
namespace {

// The window, its panel and the session on `ctx`, driven by the loop `options` asks for.
void runWindow(const GpuContext& ctx, Prepared p, const ViewOptions& options) {
    const CameraParams sceneCamera = p.scene.camera;
    const std::string title = "vmls view " + p.scene.file.filename().string();
    // A scripted session's window is the scene's image; an interactive one has room for the panel.
    const bool scripted = options.frames || options.measure;
    const int width = int(sceneCamera.width) + (scripted ? 0 : 340);
    const int height = scripted ? int(sceneCamera.height) : std::max(int(sceneCamera.height), 720);
    OrbitCamera camera(sceneCamera);
    Window window(width, height, title, camera, !options.frames || options.panel);
    ImGuiSession imgui(window);
    Presenter presenter(ctx, window.handle(), true);
    ViewSession session(ctx, std::move(p));
    Panel panel(session, ctx.deviceName());
    FrameDrawer drawer(presenter, panel);
    WindowParts parts{window, session, panel, drawer, presenter};
    if (options.frames && options.panel) panel.openAll();

    if (options.measure)
        runMeasure(parts, sceneCamera.width, sceneCamera.height, options.frames.value_or(20));
    else if (options.frames)
        runScripted(parts, options, sceneCamera.width, sceneCamera.height);
    else
        runInteractive(parts, title);
}

}  // namespace

int runView(ViewOptions options) {
    GlfwSession glfw;
    Prepared p = prepare(options.scene, options.overrides, false);
    for (const std::string& w : stabilityWarnings(p)) std::cerr << "vmls: warning: " << w << "\n";

    glfw.addPresentation(options.gpu);
    std::optional<GpuContext> ctx;
    try {
        ctx.emplace(options.gpu);
    } catch (const Error& e) {
        fail("no Vulkan device can show a window on this display (", e.what(), "); ", kUseRender);
    }
    // scheme = "auto": chosen once for the scene's view (and again on an integration, lighting
    // or reconstruction edit, not on transfer-function edits or camera moves).
    resolveAutoScheme(p, *ctx);
    if (p.autoChoice) {
        std::cout << "vmls: " << p.autoChoice->summary() << std::endl;
        if (p.autoChoice->warning) std::cerr << "vmls: warning: " << *p.autoChoice->warning << "\n";
    }
    runWindow(*ctx, std::move(p), options);
    if (ctx->validation().errors + ctx->validation().warnings > 0)
        fail("the Vulkan validation layer reported ", ctx->validation().errors.load(),
             " errors and ", ctx->validation().warnings.load(), " warnings");
    return 0;
}

}  // namespace vmls
