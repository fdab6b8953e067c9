// vmls view --frames N: full-resolution frames at the scene's size, orbiting, then the files the
// command line asks for.
#include <filesystem>
#include <iostream>
#include <vector>

#include "core/error.h"
#include "core/progress.h"
#include "scene/outputs.h"
#include "scene/scene_edit.h"
#include "view/frame_loops.h"

namespace fs = std::filesystem;

namespace vmls {
namespace {

// The files of the session: the last frame, the scene with its camera, the window as shown.
void writeSessionFiles(WindowParts& parts, const ViewOptions& options, const Image& last,
                       const OrbitCamera& camera, const std::vector<uint8_t>& shot) {
    if (options.screenshot) {
        writeImages(*options.screenshot, last);
        std::cout << options.screenshot->string() << ": " << last.width << "x" << last.height
                  << " after " << *options.frames << " frames\n";
    }
    if (options.saveScene) {
        saveEditedScene(*options.saveScene, sceneToSave(parts.session, camera));
        std::cout << options.saveScene->string() << ": the scene with the last frame's camera\n";
    }
    if (options.windowShot) {
        const Presenter& p = parts.presenter;
        writeWindowShot(*options.windowShot, p.captureWidth(), p.captureHeight(), shot);
        std::cout << options.windowShot->string() << ": the window, " << p.captureWidth() << "x"
                  << p.captureHeight() << (options.panel ? ", panel open" : "") << "\n";
    }
}

}  // namespace

void runScripted(WindowParts& parts, const ViewOptions& options, uint32_t width, uint32_t height) {
    const int frames = *options.frames;
    FrameInfo info;
    Image last;
    std::vector<uint8_t> shot;
    OrbitCamera c = parts.window.camera();
    for (int i = 0; i < frames; ++i) {
        Window::pollEvents();
        c = parts.window.camera();
        c.orbit(glm::radians(options.orbitDeg) * double(i + 1) / double(frames), 0.0);
        double t0 = nowMs();
        Rendering r = parts.session.render(c.basis(width, height));
        double renderMs = nowMs() - t0;
        info.stats = r.stats;
        info.frameMs = renderMs;
        info.refineMs = renderMs;
        info.fps = parts.drawer.fps();
        info.width = r.image.width;
        info.height = r.image.height;
        info.state = "full quality";
        const bool lastFrame = i + 1 == frames;
        parts.drawer.present(r.image, info, options.panel,
                             lastFrame && options.windowShot ? &shot : nullptr);
        std::cout << "frame " << i + 1 << ": " << r.image.width << "x" << r.image.height << " in "
                  << nowMs() - t0 << " ms (render " << renderMs << " ms";
        // (lavapipe's timestamps miss compute work after the panel's graphics pass)
        if (!options.panel) std::cout << ", GPU " << r.stats.renderMs << " ms";
        std::cout << ")\n";
        last = std::move(r.image);
    }
    writeSessionFiles(parts, options, last, c, shot);
}

}  // namespace vmls
