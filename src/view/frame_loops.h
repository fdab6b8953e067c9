// The loops of the vmls view window: the interactive one, a scripted session of N frames (what
// the tests and screenshots use), and --measure.
#pragma once

#include <cstdint>
#include <string>

#include "base/scene.h"
#include "view/frame_drawer.h"
#include "view/orbit_camera.h"
#include "view/panel.h"
#include "view/presenter.h"
#include "view/view_options.h"
#include "view/view_session.h"
#include "view/window.h"

namespace vmls {

/// What the loops drive: the window (with its camera and input), the session, its panel, the
/// drawer and the presenter behind it.
struct WindowParts {
    Window& window;
    ViewSession& session;
    Panel& panel;
    FrameDrawer& drawer;
    Presenter& presenter;
};

/// The interactive window until it is closed: previews while the view or a parameter changes,
/// then refinement to full quality in bands (view/refinement.h); the panel's screenshot, save
/// and camera reset. `title` is the window's title, to which the last refinement time is added.
void runInteractive(WindowParts& parts, const std::string& title);

/// options.frames full-resolution frames of width x height (the scene's size, so that the last
/// equals vmls render), orbiting options.orbitDeg in total; then the screenshot, window shot and
/// saved scene that `options` asks for. Prints a line per frame and per file.
void runScripted(WindowParts& parts, const ViewOptions& options, uint32_t width, uint32_t height);

/// Prints the frame rates of a width x height window while orbiting `frames` frames
/// (progressive and at full quality) and the latency of transfer-function edits.
void runMeasure(WindowParts& parts, uint32_t width, uint32_t height, int frames);

/// The scene as the window has it: edited, with `camera` (at the scene's image size).
inline Scene sceneToSave(const ViewSession& session, const OrbitCamera& camera) {
    Scene s = session.scene();
    CameraParams c = camera.desc();
    c.width = s.camera.width;
    c.height = s.camera.height;
    s.camera = c;
    return s;
}

}  // namespace vmls
