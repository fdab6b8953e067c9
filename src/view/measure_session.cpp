// vmls view --measure: figures of the window at the scene's size, presented as the interactive
// loop does: frame rates while orbiting, and the latency of transfer-function edits.
#include <algorithm>
#include <chrono>
#include <cmath>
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

// One orbit frame: its size, host time of the render and the device's time (renderMs), when it
// started (ms since the orbit's start, leaving out the paired renders), and the paired render's.
struct OrbitFrame {
    uint32_t width = 0;
    double ms = 0.0;
    double gpuMs = 0.0;
    double atMs = 0.0;
    double pairMs = 0.0;
    double pairGpuMs = 0.0;
};

// An orbit: its frames and its time, without the paired renders.
struct Orbit {
    std::vector<OrbitFrame> frames;
    double ms = 0.0;
};

// `n` frames orbiting by 2 degrees a frame from `start`, presented: previews at the size `scale`
// picks from their GPU time (as the window's do), or, without it, at width x height. With `pair`,
// each frame is followed by a frame of its size outside the previews' loop, not presented, under
// whatever load the preview saw: the view 1 degree on, one not rendered before (a cost paid once
// per view, as lavapipe's compiles for inlined uniforms were, would not hide in it).
Orbit orbit(WindowParts& parts, const OrbitCamera& start, uint32_t width, uint32_t height,
            PreviewScale* scale, int n, bool pair) {
    const FrameInfo info = frameInfo(width, height);
    OrbitCamera c = start;
    Orbit out;
    double paired = 0.0;  // host time of the paired renders, left out of the orbit's
    const double begin = nowMs();
    for (int i = 0; i < n; ++i) {
        Window::pollEvents();
        c.orbit(glm::radians(2.0), 0.0);
        const uint32_t w = scale ? scale->of(width) : width, h = scale ? scale->of(height) : height;
        OrbitFrame f;
        f.width = w;
        const double t0 = nowMs();
        f.atMs = t0 - begin - paired;
        Rendering r = parts.session.render(c.basis(w, h));
        f.ms = nowMs() - t0;
        f.gpuMs = r.stats.renderMs;
        if (scale) scale->update(r.stats.renderMs);
        parts.drawer.present(r.image, info, false);
        if (pair) {
            const double t1 = nowMs();
            OrbitCamera next = c;
            next.orbit(glm::radians(1.0), 0.0);
            const Rendering again = parts.session.render(next.basis(w, h));
            f.pairMs = nowMs() - t1;
            f.pairGpuMs = again.stats.renderMs;
            paired += f.pairMs;
        }
        out.frames.push_back(f);
    }
    out.ms = nowMs() - begin - paired;
    return out;
}

// Prints the frames' sizes and times; returns the frames per second.
double report(const Orbit& orbit) {
    const std::vector<OrbitFrame>& frames = orbit.frames;
    double ms = 0.0, gpuMs = 0.0;
    uint32_t minW = frames.front().width, maxW = 0;
    for (const OrbitFrame& f : frames) {
        ms += f.ms;
        gpuMs += f.gpuMs;
        minW = std::min(minW, f.width);
        maxW = std::max(maxW, f.width);
    }
    std::cout << "  " << frames.size() << " frames " << minW
              << (minW != maxW ? cat("..", maxW) : std::string()) << " pixels wide in " << orbit.ms
              << " ms, rendering " << ms << " ms of it (GPU " << gpuMs << " ms)\n";
    return 1000.0 * double(frames.size()) / orbit.ms;
}

// The previews' widths in order, as runs: "128 x1, 64 x3, 45 x36"; then each second of the orbit
// with its frames and their widths: "0 s: 31 x128; 1 s: 12 x90, 4 x128".
void printWidths(const std::vector<OrbitFrame>& frames) {
    auto runs = [](const std::vector<OrbitFrame>& fs) {
        std::string text;
        for (size_t i = 0; i < fs.size();) {
            size_t j = i;
            while (j < fs.size() && fs[j].width == fs[i].width) ++j;
            text += cat(i ? ", " : "", fs[i].width, " x", j - i);
            i = j;
        }
        return text;
    };
    std::cout << "  preview widths in order: " << runs(frames) << "\n  each second:";
    for (size_t i = 0; i < frames.size();) {
        const int second = int(frames[i].atMs / 1000.0);
        std::vector<OrbitFrame> inSecond;
        for (; i < frames.size() && int(frames[i].atMs / 1000.0) == second; ++i)
            inSecond.push_back(frames[i]);
        std::cout << (second ? "; " : " ") << second << " s: " << runs(inSecond);
    }
    std::cout << "\n";
}

// A preview against a frame of its size outside the previews' loop, over the previews of the last
// size: the paired renders (1 degree on, right after each preview, under the same load), and an
// orbit of fixed-size frames afterwards (1 degree on from the previews' views, so none was
// rendered before; a load that has ended by then favours it).
void compareFixed(WindowParts& parts, const OrbitCamera& start, uint32_t width, uint32_t height,
                  const std::vector<OrbitFrame>& previews) {
    const uint32_t w = previews.back().width;
    const uint32_t h = uint32_t(std::lround(double(w) * double(height) / double(width)));
    OrbitCamera from = start;
    from.orbit(glm::radians(1.0), 0.0);
    const Orbit fixed =
        orbit(parts, from, w, std::max(h, 1u), nullptr, int(previews.size()), false);
    double pMs = 0.0, pGpu = 0.0, qMs = 0.0, qGpu = 0.0, fMs = 0.0, fGpu = 0.0;
    int n = 0;
    for (size_t i = 0; i < previews.size(); ++i) {
        if (previews[i].width != w) continue;
        pMs += previews[i].ms;
        pGpu += previews[i].gpuMs;
        qMs += previews[i].pairMs;
        qGpu += previews[i].pairGpuMs;
        fMs += fixed.frames[i].ms;
        fGpu += fixed.frames[i].gpuMs;
        ++n;
    }
    std::cout << "  previews " << w << " pixels wide (" << n << " frames): " << pMs / n
              << " ms each (GPU " << pGpu / n << " ms); the views 1 degree on, right after each: "
              << qMs / n << " ms (GPU " << qGpu / n << " ms), preview / fixed " << pMs / qMs
              << " (GPU " << pGpu / qGpu << "); an orbit of fixed-size frames afterwards: "
              << fMs / n << " ms (GPU " << fGpu / n << " ms), preview / fixed " << pMs / fMs
              << " (GPU " << pGpu / fGpu << ")\n";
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
    // The first frame at the starting size, outside the timing (as the window's first preview).
    parts.drawer.present(parts.session.render(start.basis(scale.of(width), scale.of(height))).image,
                         frameInfo(width, height), false);
    const Orbit progressive = orbit(parts, start, width, height, &scale, frames, true);
    const std::vector<OrbitFrame>& previews = progressive.frames;
    const double progressiveFps = report(progressive);
    printWidths(previews);
    std::cout << "orbiting, progressive (previews shown at " << width << "x" << height << ", "
              << scale.of(width) << "x" << scale.of(height) << " at the end): " << progressiveFps
              << " frames/s\n";
    compareFixed(parts, start, width, height, previews);
    int fullFrames = std::max(1, std::min(frames, 5));
    const double fullFps = report(orbit(parts, start, width, height, nullptr, fullFrames, false));
    std::cout << "orbiting, full quality (" << width << "x" << height << "): " << fullFps
              << " frames/s (" << 1000.0 / fullFps << " ms per frame)\n";
    editLatency(parts, start, width, height, scale);
}

}  // namespace vmls
