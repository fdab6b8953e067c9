// vmls view --measure: figures of the window at the scene's size, presented as the interactive
// loop does: frame rates while orbiting, and the latency of transfer-function edits.
#include <algorithm>
#include <chrono>
#include <iostream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "core/error.h"
#include "core/progress.h"
#include "view/frame_loops.h"
#include "view/refinement.h"
#include "view/transfer_editor.h"

namespace vmls {
namespace {

double mean(const std::vector<double>& v) {
    double s = 0.0;
    for (double x : v) s += x;
    return s / double(v.size());
}

// The panel is hidden while measuring: only the frame's size matters.
FrameInfo frameInfo(uint32_t width, uint32_t height) {
    FrameInfo info;
    info.width = width;
    info.height = height;
    return info;
}

// Frames per second orbiting by 2 degrees a frame from `start`; previews (scale given) adapt
// their resolution as the window's do. Prints the frames' sizes and times.
double orbitFps(WindowParts& parts, const OrbitCamera& start, uint32_t width, uint32_t height,
                PreviewScale* preview, int n) {
    const FrameInfo info = frameInfo(width, height);
    OrbitCamera c = start;
    auto size = [&] {
        return preview ? std::pair(preview->of(width), preview->of(height))
                       : std::pair(width, height);
    };
    parts.drawer.present(parts.session.render(c.basis(size().first, size().second)).image, info,
                         false);
    double t0 = nowMs(), renderMs = 0.0;
    uint32_t minW = width, maxW = 0;
    for (int i = 0; i < n; ++i) {
        Window::pollEvents();
        c.orbit(glm::radians(2.0), 0.0);
        auto [w, h] = size();
        minW = std::min(minW, w);
        maxW = std::max(maxW, w);
        double r0 = nowMs();
        Rendering r = parts.session.render(c.basis(w, h));
        renderMs += nowMs() - r0;
        if (preview) preview->update(nowMs() - r0);
        parts.drawer.present(r.image, info, false);
    }
    double total = nowMs() - t0;
    std::cout << "  " << n << " frames " << minW << (minW != maxW ? cat("..", maxW) : std::string())
              << " pixels wide in " << total << " ms, rendering " << renderMs << " ms of it\n";
    return 1000.0 * n / total;
}

// Transfer-function edits through the editor, as the panel makes them: the extinction of the
// middle control point raised by 10% (its colour shifted). Then what the window does: it waits
// for the tables (the frame on screen stays, the cores build), shows two previews and the
// full-quality frame.
void editLatency(WindowParts& parts, const OrbitCamera& start, uint32_t width, uint32_t height,
                 const PreviewScale& scale) {
    const FrameInfo info = frameInfo(width, height);
    ViewSession& session = parts.session;
    std::vector<double> latency, preview, applied, tables;
    for (int e = 0; e < 5; ++e) {
        TransferEditor editor(session.scene().transfer, session.range());
        size_t i = editor.points() / 2;
        TransferPoint p = editor.point(i);
        editor.movePoint(i, p.s, p.tau * 1.1 + 0.01);
        const dvec3 shift(e % 2, 0.5, 1 - e % 2);
        editor.setColor(i, glm::clamp(p.color * 0.95 + 0.05 * shift, 0.0, 1.0));
        double t0 = nowMs();
        session.setTransfer(editor.desc());
        while (session.busy()) {
            Window::pollEvents();
            std::this_thread::sleep_for(std::chrono::milliseconds(2));
            session.update();
        }
        if (!session.error().empty()) fail("the measured edit failed: ", session.error());
        applied.push_back(nowMs() - t0);
        for (int k = 0; k < kIdleFramesBeforeRefine; ++k) {
            parts.drawer.present(
                session.render(start.basis(scale.of(width), scale.of(height))).image, info, false);
            if (k == 0) preview.push_back(nowMs() - t0);
        }
        parts.drawer.present(session.render(start.basis(width, height)).image, info, false);
        latency.push_back(nowMs() - t0);
        tables.push_back(session.tableMs());
    }
    std::cout << "transfer-function edit (" << latency.size() << " edits, means): tables built in "
              << mean(tables) << " ms, applied after " << mean(applied)
              << " ms, first preview after " << mean(preview)
              << " ms, refined full-quality frame after " << mean(latency) << " ms (max "
              << *std::max_element(latency.begin(), latency.end()) << " ms)\n";
}

}  // namespace

void runMeasure(WindowParts& parts, uint32_t width, uint32_t height, int frames) {
    const OrbitCamera start = parts.window.camera();
    PreviewScale scale;
    double progressive = orbitFps(parts, start, width, height, &scale, frames);
    std::cout << "orbiting, progressive (previews shown at " << width << "x" << height << ", "
              << scale.of(width) << "x" << scale.of(height) << " at the end): " << progressive
              << " frames/s\n";
    int fullFrames = std::max(1, std::min(frames, 5));
    double full = orbitFps(parts, start, width, height, nullptr, fullFrames);
    std::cout << "orbiting, full quality (" << width << "x" << height << "): " << full
              << " frames/s (" << 1000.0 / full << " ms per frame)\n";
    editLatency(parts, start, width, height, scale);
}

}  // namespace vmls
