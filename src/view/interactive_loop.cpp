// The interactive loop of vmls view: previews while the view or a parameter changes, then the
// full-quality frame refined in bands; the panel's frames at rest and its requests.
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <string>
#include <thread>

#include "core/error.h"
#include "core/progress.h"
#include "scene/outputs.h"
#include "scene/scene_edit.h"
#include "view/frame_loops.h"
#include "view/refinement.h"

namespace fs = std::filesystem;

namespace vmls {
namespace {

class InteractiveLoop {
public:
    InteractiveLoop(WindowParts& parts, std::string title)
        : m_parts(parts), m_window(parts.window), m_input(parts.window.input()),
          m_session(parts.session), m_title(std::move(title)) {}

    void run() {
        while (!m_window.shouldClose()) step();
    }

private:
    void step();
    PanelActions atRest(bool waitForEdit);
    PanelActions preview(uint32_t width, uint32_t height);
    PanelActions refineBand(uint32_t width, uint32_t height);
    void handle(const PanelActions& actions, uint32_t width, uint32_t height);
    void screenshot(const std::string& stem, uint32_t width, uint32_t height);
    void save(const std::string& path);

    WindowParts& m_parts;
    Window& m_window;
    WindowInput& m_input;
    ViewSession& m_session;
    const std::string m_title;
    FrameInfo m_info;
    int m_idleFrames = 0;
    bool m_refined = false;
    PreviewScale m_previewScale;
    Image m_shown;            // what the window shows
    uint32_t m_bandRow = 0;   // refinement: the next full-resolution row to render
    uint32_t m_bandRows = 0;  // rows per band, sized to kFrameBudgetMs
    double m_refineStart = nowMs();
};

void InteractiveLoop::step() {
    // At rest, wake for input, for a finished edit and for the panel's hover.
    if (m_refined && !m_session.busy())
        Window::waitEvents(0.1);
    else
        Window::pollEvents();
    if (m_session.update()) m_input.changed = true;
    // While an edit builds (and the view rests), the frame on screen stays and the cores go to
    // the build: refining the old state would be thrown away.
    const bool waitForEdit = m_session.busy() && !m_input.changed;
    if (m_input.changed) {
        m_input.changed = false;
        m_idleFrames = 0;
        m_refined = false;
    }
    m_info.fps = m_parts.drawer.fps();
    uint32_t width = 0, height = 0;
    m_window.framebufferSize(width, height);
    if (width == 0 || height == 0) return;
    PanelActions actions;
    if (m_refined || waitForEdit) {
        actions = atRest(waitForEdit);
    } else if (m_idleFrames < kIdleFramesBeforeRefine) {
        actions = preview(width, height);
    } else if (m_shown.width != width || m_shown.height != height) {
        m_idleFrames = 0;  // resized without a callback: start over
        return;
    } else {
        actions = refineBand(width, height);
    }
    handle(actions, width, height);
}

// The panel's own frames: at rest about 10 a second, while a build only on input.
PanelActions InteractiveLoop::atRest(bool waitForEdit) {
    PanelActions actions;
    const bool draw =
        !m_shown.pixels.empty() && (m_input.redraw || (m_input.panel && !waitForEdit));
    if (draw)
        actions = m_parts.drawer.present(m_shown, m_info, m_input.panel);
    else if (waitForEdit)
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    m_input.redraw = false;
    return actions;
}

PanelActions InteractiveLoop::preview(uint32_t width, uint32_t height) {
    m_input.redraw = false;
    uint32_t w = m_previewScale.of(width), h = m_previewScale.of(height);
    double t0 = nowMs();
    Rendering r = m_session.render(m_window.camera().basis(w, h));
    m_info.stats = r.stats;
    m_info.frameMs = nowMs() - t0;
    // The device's time: the host's would count whatever else the cores do, and a passing load
    // would keep the previews coarse.
    m_previewScale.update(r.stats.renderMs);
    m_info.width = w;
    m_info.height = h;
    m_info.state = cat("preview ", w, "x", h);
    if (++m_idleFrames == kIdleFramesBeforeRefine) {
        // Refine over the preview, band by band, each within the frame budget.
        m_shown = upscaled(r.image, width, height);
        m_bandRow = 0;
        m_bandRows = std::max(1u, height / 16);
        m_refineStart = nowMs();
        m_info.stats = RenderStats{};
    }
    return m_parts.drawer.present(r.image, m_info, m_input.panel);
}

PanelActions InteractiveLoop::refineBand(uint32_t width, uint32_t height) {
    m_input.redraw = false;
    uint32_t rows = std::min(m_bandRows, height - m_bandRow);
    double t0 = nowMs();
    Rendering r =
        m_session.render(bandCamera(m_window.camera().basis(width, height), m_bandRow, rows));
    double ms = nowMs() - t0;
    std::copy(r.image.pixels.begin(), r.image.pixels.end(),
              m_shown.pixels.begin() + ptrdiff_t(size_t(m_bandRow) * width));
    m_bandRow += rows;
    m_bandRows =
        std::clamp(uint32_t(double(rows) * kFrameBudgetMs / std::max(ms, 1.0)), 1u, height);
    accumulate(m_info.stats, r.stats);
    m_info.frameMs = ms;
    m_info.width = width;
    m_info.height = height;
    m_info.state = cat("refining ", int(100.0 * m_bandRow / height), "%");
    if (m_bandRow >= height) {
        m_refined = true;
        m_info.refineMs = nowMs() - m_refineStart;
        m_info.state = "full quality";
        m_window.setTitle(cat(m_title, " - ", width, "x", height, " in ", int(m_info.refineMs),
                              " ms"));
    }
    return m_parts.drawer.present(m_shown, m_info, m_input.panel);
}

void InteractiveLoop::handle(const PanelActions& actions, uint32_t width, uint32_t height) {
    if (actions.resetCamera) {
        m_window.camera().reset();
        m_input.changed = true;
    }
    if (actions.screenshot) screenshot(*actions.screenshot, width, height);
    if (actions.saveScene) save(*actions.saveScene);
}

// The full-quality frame of the current view, rendered now if need be, as STEM.exr and .png.
void InteractiveLoop::screenshot(const std::string& stem, uint32_t width, uint32_t height) {
    try {
        Image image =
            m_refined ? m_shown : m_session.render(m_window.camera().basis(width, height)).image;
        fs::path exr = stem + ".exr";
        fs::path png = writeImages(exr, image);
        m_parts.panel.setMessage(cat("wrote ", exr.string(), " and ", png.string()));
    } catch (const Error& e) {
        m_parts.panel.setMessage(e.what());
    }
}

void InteractiveLoop::save(const std::string& path) {
    try {
        saveEditedScene(path, sceneToSave(m_session, m_window.camera()));
        m_parts.panel.setMessage(cat("saved ", path));
    } catch (const Error& e) {
        m_parts.panel.setMessage(e.what());
    }
}

}  // namespace

void runInteractive(WindowParts& parts, const std::string& title) {
    InteractiveLoop(parts, title).run();
}

}  // namespace vmls
