// `vmls view`: a GLFW window showing the GPU rendering of a scene, orbited, panned and zoomed with
// the mouse; reduced resolution while the view moves, full resolution once it rests.
#include "app/view_command.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>

#include "core/error.h"
#include "core/progress.h"
#include "io/image_io.h"
#include "io/scene_file.h"
#include "scene/outputs.h"
#include "scene/prepared_scene.h"
#include "scene/scene_edit.h"
#include "scene/stability_warnings.h"
#include "view/orbit_camera.h"
#include "view/panel.h"
#include "view/presenter.h"
#include "view/transfer_editor.h"
#include "view/view_session.h"

#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_vulkan.h>

namespace fs = std::filesystem;

namespace vmls {

const char* const kViewUsage = R"(  vmls view SCENE [--set TABLE.KEY=VALUE ...] [--device N] [--validate]
            [--frames N [--orbit DEG] [--screenshot FILE.exr] [--panel] [--window-shot FILE.png]
            [--save-scene FILE.toml]]
            [--measure [--frames N]]
      Opens a window on SCENE with a panel (F1 hides it): the transfer-function editor,
      integration, reconstruction and lighting, statistics, screenshot and save. Left drag
      orbits, right or middle drag pans, the wheel zooms, R resets the camera, Esc closes. While
      the view or a parameter changes it renders previews (1/4 resolution per axis, coarser when
      a preview would take over 100 ms), then refines to full quality in bands of about 100 ms.
      --frames renders N full-resolution frames orbiting DEG degrees in total about the up axis,
      writes the last to FILE.exr and .png (the rendering) and, with --window-shot, the window as
      shown (with --panel, the panel open), with --save-scene the scene with the last frame's
      camera (what the panel's Save writes), and exits. --measure prints frames per second while
      orbiting (progressive) and at full quality, and the latency of transfer-function edits.
)";

namespace {

constexpr const char* kUseRender = "use 'vmls render SCENE' to render to a file instead";
constexpr double kPreviewDivisor = 4.0;      // reduced resolution while the view moves, per axis
constexpr double kMaxPreviewDivisor = 16.0;  // ... and at most this much reduced
constexpr int kIdleFramesBeforeRefine = 2;
constexpr double kFrameBudgetMs = 100.0;  // target render time of a preview or a refinement band

// The rows [row0, row0 + rows) of `full`'s image as a camera of their own: the same rays (the
// vertical extent and centre of the image plane shift; forward need not be unit length, the ray
// direction is normalized after the sum).
CameraBasis bandCamera(const CameraBasis& full, uint32_t row0, uint32_t rows) {
    CameraBasis b = full;
    double share = double(rows) / double(full.height);
    b.height = rows;
    b.tanHalfFov = full.tanHalfFov * share;
    b.aspect = full.aspect / share;
    b.forward = full.forward +
                (1.0 - double(2 * row0 + rows) / double(full.height)) * full.tanHalfFov * full.up;
    return b;
}

// `image` scaled to width x height by nearest pixel.
Image upscaled(const Image& image, uint32_t width, uint32_t height) {
    Image out;
    out.width = width;
    out.height = height;
    out.pixels.resize(size_t(width) * height);
    for (uint32_t y = 0; y < height; ++y)
        for (uint32_t x = 0; x < width; ++x)
            out.at(x, y) = image.at(uint32_t(uint64_t(x) * image.width / width),
                                    uint32_t(uint64_t(y) * image.height / height));
    return out;
}

struct ViewArgs {
    fs::path scene;
    std::vector<std::string> overrides;
    GpuOptions gpu;
    std::optional<int> frames;
    double orbitDeg = 0.0;
    std::optional<fs::path> screenshot;
    std::optional<fs::path> windowShot;
    std::optional<fs::path> saveScene;
    bool panel = false;
    bool measure = false;
};

ViewArgs parseViewArgs(int argc, char** argv) {
    ViewArgs a;
    std::vector<fs::path> inputs;
    for (int i = 2; i < argc; ++i) {
        std::string s = argv[i];
        auto value = [&](const char* what) -> std::string {
            if (i + 1 >= argc) fail("option ", s, " needs ", what);
            return argv[++i];
        };
        auto number = [&](const char* what) {
            std::string v = value(what);
            char* end = nullptr;
            double x = std::strtod(v.c_str(), &end);
            if (v.empty() || *end != '\0' || !std::isfinite(x)) fail(s, " needs ", what, ", got '", v, "'");
            return x;
        };
        if (s == "--set") {
            a.overrides.push_back(value("TABLE.KEY=VALUE"));
        } else if (s == "--frames") {
            double n = number("a frame count");
            if (n < 1 || n > 1e6 || n != std::floor(n))
                fail("--frames needs a whole number from 1 to 1000000, got ", n);
            a.frames = int(n);
        } else if (s == "--orbit") {
            a.orbitDeg = number("an angle in degrees");
        } else if (s == "--screenshot") {
            a.screenshot = value("an EXR path");
        } else if (s == "--window-shot") {
            a.windowShot = value("a PNG path");
        } else if (s == "--save-scene") {
            a.saveScene = value("a TOML path");
        } else if (s == "--panel") {
            a.panel = true;
        } else if (s == "--measure") {
            a.measure = true;
        } else if (s == "--validate") {
            a.gpu.validation = true;
        } else if (s == "--device") {
            double n = number("a device index");
            if (n < 0 || n != std::floor(n)) fail("--device needs a device index");
            a.gpu.device = int(n);
        } else if (!s.empty() && s[0] == '-') {
            fail("unknown option '", s, "'\nusage:\n", kViewUsage);
        } else {
            inputs.push_back(s);
        }
    }
    if (inputs.size() != 1) fail("vmls view needs exactly one scene file\nusage:\n", kViewUsage);
    a.scene = inputs[0];
    if (a.screenshot && !a.frames) fail("--screenshot needs --frames N (a scripted session)");
    if (a.windowShot && !a.frames) fail("--window-shot needs --frames N (a scripted session)");
    if (a.saveScene && !a.frames) fail("--save-scene needs --frames N (a scripted session); the panel saves");
    if (a.panel && !a.frames) fail("--panel is for scripted sessions (--frames N); the window shows it anyway");
    if (a.measure && (a.screenshot || a.windowShot || a.orbitDeg != 0.0))
        fail("--measure runs its own session; it takes --frames N only");
    if (a.orbitDeg != 0.0 && !a.frames) fail("--orbit needs --frames N (a scripted session)");
    return a;
}

std::string g_glfwError;
void onGlfwError(int, const char* description) { g_glfwError = description ? description : ""; }

// glfwInit and glfwTerminate.
struct GlfwSession {
    GlfwSession() {
        const char* x = std::getenv("DISPLAY");
        const char* wl = std::getenv("WAYLAND_DISPLAY");
        if ((!x || !*x) && (!wl || !*wl))
            fail("vmls view needs a display, and neither DISPLAY nor WAYLAND_DISPLAY is set; ",
                 kUseRender);
        glfwSetErrorCallback(onGlfwError);
        if (!glfwInit())
            fail("cannot open the display (", g_glfwError, "); ", kUseRender);
        if (!glfwVulkanSupported()) {
            glfwTerminate();
            fail("GLFW finds no Vulkan loader for windows on this display; ", kUseRender);
        }
    }
    ~GlfwSession() { glfwTerminate(); }
};

// The Dear ImGui context and its GLFW backend (installed after vmls's callbacks, which it
// chains to).
struct ImGuiSession {
    explicit ImGuiSession(GLFWwindow* window) {
        IMGUI_CHECKVERSION();
        ImGui::CreateContext();
        ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini next to the user's files
        ImGui::StyleColorsDark();
        if (!ImGui_ImplGlfw_InitForVulkan(window, true)) fail("the panel's GLFW backend failed to start");
    }
    ~ImGuiSession() {
        ImGui_ImplGlfw_Shutdown();
        ImGui::DestroyContext();
    }
};

// What the input callbacks change; read by the frame loop.
struct Input {
    OrbitCamera* camera = nullptr;
    bool panel = false;     // the panel is drawn (and so ImGui's capture flags are current)
    bool changed = true;    // the view moved: preview, then refine
    bool redraw = false;    // the window needs the last frame again
    double lastX = 0.0, lastY = 0.0;
};

Input& inputOf(GLFWwindow* w) { return *static_cast<Input*>(glfwGetWindowUserPointer(w)); }

bool panelHasMouse(const Input& in) { return in.panel && ImGui::GetIO().WantCaptureMouse; }

void onCursor(GLFWwindow* w, double x, double y) {
    Input& in = inputOf(w);
    double dx = x - in.lastX, dy = y - in.lastY;
    in.lastX = x;
    in.lastY = y;
    in.redraw = in.redraw || in.panel;  // hover feedback of the panel
    int width = 0, height = 0;
    glfwGetWindowSize(w, &width, &height);
    if (height <= 0 || panelHasMouse(in)) return;
    if (glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS) {
        // A drag across the window's height turns the view by pi.
        double k = 3.14159265358979 / height;
        in.camera->orbit(-dx * k, -dy * k);
        in.changed = true;
    } else if (glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS ||
               glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_MIDDLE) == GLFW_PRESS) {
        in.camera->pan(dx / height, dy / height);
        in.changed = true;
    }
}

void onScroll(GLFWwindow* w, double, double yoffset) {
    Input& in = inputOf(w);
    in.redraw = true;
    if (panelHasMouse(in)) return;
    in.camera->zoom(std::pow(0.9, yoffset));
    in.changed = true;
}

void onKey(GLFWwindow* w, int key, int, int action, int) {
    Input& in = inputOf(w);
    in.redraw = true;
    if (action != GLFW_PRESS) return;
    if (key == GLFW_KEY_F1) {
        in.panel = !in.panel;
        return;
    }
    if (in.panel && ImGui::GetIO().WantCaptureKeyboard) return;  // typing in the panel
    if (key == GLFW_KEY_R) {
        in.camera->reset();
        in.changed = true;
    } else if (key == GLFW_KEY_ESCAPE || key == GLFW_KEY_Q) {
        glfwSetWindowShouldClose(w, GLFW_TRUE);
    }
}

void onButton(GLFWwindow* w, int, int, int) { inputOf(w).redraw = true; }
void onResize(GLFWwindow* w, int, int) { inputOf(w).changed = true; }
void onRefresh(GLFWwindow* w) { inputOf(w).redraw = true; }

// The preview's resolution while the view moves: 1/4 per axis, coarser (to 1/16) while a preview
// takes longer than the frame budget, finer again when it is fast, so that input stays live on a
// slow device or a large window.
class PreviewScale {
public:
    uint32_t of(uint32_t full) const { return std::max(1u, uint32_t(double(full) / m_divisor)); }
    void update(double ms) {
        if (ms > 1.25 * kFrameBudgetMs || ms < 0.5 * kFrameBudgetMs)
            m_divisor = std::clamp(m_divisor * std::sqrt(std::max(ms, 1.0) / kFrameBudgetMs),
                                   kPreviewDivisor, kMaxPreviewDivisor);
    }

private:
    double m_divisor = kPreviewDivisor;
};

// Frames per second over the last second of presents.
class FpsCounter {
public:
    void tick() {
        double now = nowMs();
        m_times.push_back(now);
        while (m_times.size() > 2 && now - m_times.front() > 1000.0) m_times.erase(m_times.begin());
    }
    double fps() const {
        if (m_times.size() < 2) return 0.0;
        return 1000.0 * double(m_times.size() - 1) / (m_times.back() - m_times.front());
    }

private:
    std::vector<double> m_times;
};

// The stats of two renders of one frame (bands) together.
void accumulate(RenderStats& total, const RenderStats& band) {
    total.rays += band.rays;
    total.mlsEvaluations += band.mlsEvaluations;
    total.evaluationsMaxPerRay = std::max(total.evaluationsMaxPerRay, band.evaluationsMaxPerRay);
    total.fallbacks += band.fallbacks;
    total.unfinishedRays += band.unfinishedRays;
    total.passes += band.passes;
    total.renderMs += band.renderMs;
}

// One frame of the window: the panel built (when shown) and drawn over `image`.
class FrameDrawer {
public:
    FrameDrawer(Presenter& presenter, Panel& panel) : m_presenter(presenter), m_panel(panel) {}
    PanelActions present(const Image& image, const FrameInfo& info, bool panel,
                         std::vector<uint8_t>* capture = nullptr) {
        PanelActions actions;
        ImDrawData* ui = nullptr;
        if (panel) {
            ImGui_ImplVulkan_NewFrame();
            ImGui_ImplGlfw_NewFrame();
            ImGui::NewFrame();
            actions = m_panel.draw(info);
            ImGui::Render();
            ui = ImGui::GetDrawData();
        }
        m_presenter.present(image, ui, capture);
        m_fps.tick();
        return actions;
    }
    double fps() const { return m_fps.fps(); }

private:
    Presenter& m_presenter;
    Panel& m_panel;
    FpsCounter m_fps;
};

// The scene as the window has it: edited, with the window's camera.
Scene sceneToSave(const ViewSession& session, const OrbitCamera& camera) {
    Scene s = session.scene();
    CameraParams c = camera.desc();
    c.width = s.camera.width;
    c.height = s.camera.height;
    s.camera = c;
    return s;
}

// --measure: figures of the window at the scene's size, presented as the interactive loop does.
void measure(ViewSession& session, FrameDrawer& drawer, const OrbitCamera& start, uint32_t width,
             uint32_t height, int frames) {
    FrameInfo info;
    info.width = width;
    info.height = height;
    // Orbiting by 2 degrees a frame; previews (scale given) adapt their resolution as the window's.
    PreviewScale scale;
    auto orbitFps = [&](PreviewScale* preview, int n) {
        OrbitCamera c = start;
        auto size = [&] { return preview ? std::pair(preview->of(width), preview->of(height))
                                         : std::pair(width, height); };
        drawer.present(session.render(c.basis(size().first, size().second)).image, info, false);
        double t0 = nowMs(), renderMs = 0.0;
        uint32_t minW = width, maxW = 0;
        for (int i = 0; i < n; ++i) {
            glfwPollEvents();
            c.orbit(glm::radians(2.0), 0.0);
            auto [w, h] = size();
            minW = std::min(minW, w);
            maxW = std::max(maxW, w);
            double r0 = nowMs();
            Rendering r = session.render(c.basis(w, h));
            renderMs += nowMs() - r0;
            if (preview) preview->update(nowMs() - r0);
            drawer.present(r.image, info, false);
        }
        double total = nowMs() - t0;
        std::cout << "  " << n << " frames " << minW << (minW != maxW ? cat("..", maxW) : std::string())
                  << " pixels wide in " << total << " ms, rendering " << renderMs << " ms of it\n";
        return 1000.0 * n / total;
    };
    double progressive = orbitFps(&scale, frames);
    std::cout << "orbiting, progressive (previews shown at " << width << "x" << height
              << ", " << scale.of(width) << "x" << scale.of(height) << " at the end): " << progressive
              << " frames/s\n";
    int fullFrames = std::max(1, std::min(frames, 5));
    double full = orbitFps(nullptr, fullFrames);
    std::cout << "orbiting, full quality (" << width << "x" << height << "): " << full
              << " frames/s (" << 1000.0 / full << " ms per frame)\n";

    // Transfer-function edits through the editor, as the panel makes them: the extinction of the
    // middle control point raised by 10% (its colour shifted). Then what the window does: it waits
    // for the tables (the frame on screen stays, the cores build), shows two previews and the
    // full-quality frame.
    std::vector<double> latency, preview, applied, tables;
    for (int e = 0; e < 5; ++e) {
        TransferEditor editor(session.scene().transfer, session.range());
        size_t i = editor.points() / 2;
        TransferPoint p = editor.point(i);
        editor.movePoint(i, p.s, p.tau * 1.1 + 0.01);
        editor.setColor(i, glm::clamp(p.color * 0.95 + 0.05 * dvec3(e % 2, 0.5, 1 - e % 2), 0.0, 1.0));
        double t0 = nowMs();
        session.setTransfer(editor.desc());
        while (session.busy()) {
            glfwPollEvents();
            std::this_thread::sleep_for(std::chrono::milliseconds(2));
            session.update();
        }
        if (!session.error().empty()) fail("the measured edit failed: ", session.error());
        applied.push_back(nowMs() - t0);
        for (int k = 0; k < kIdleFramesBeforeRefine; ++k) {
            drawer.present(session.render(start.basis(scale.of(width), scale.of(height))).image, info,
                           false);
            if (k == 0) preview.push_back(nowMs() - t0);
        }
        Rendering r = session.render(start.basis(width, height));
        drawer.present(r.image, info, false);
        latency.push_back(nowMs() - t0);
        tables.push_back(session.tableMs());
    }
    auto mean = [](const std::vector<double>& v) {
        double s = 0.0;
        for (double x : v) s += x;
        return s / double(v.size());
    };
    std::cout << "transfer-function edit (" << latency.size() << " edits, means): tables built in "
              << mean(tables) << " ms, applied after " << mean(applied) << " ms, first preview after "
              << mean(preview) << " ms, refined full-quality frame after " << mean(latency)
              << " ms (max " << *std::max_element(latency.begin(), latency.end()) << " ms)\n";
}

}  // namespace

int runViewCommand(int argc, char** argv) {
    ViewArgs args = parseViewArgs(argc, argv);
    GlfwSession glfw;

    Prepared p = prepare(args.scene, args.overrides, false);
    for (const auto& w : stabilityWarnings(p)) std::cerr << "vmls: warning: " << w << "\n";

    uint32_t extensionCount = 0;
    const char** extensions = glfwGetRequiredInstanceExtensions(&extensionCount);
    if (!extensions) fail("GLFW cannot name the Vulkan extensions for windows (", g_glfwError, "); ", kUseRender);
    for (uint32_t i = 0; i < extensionCount; ++i) args.gpu.instanceExtensions.emplace_back(extensions[i]);
    args.gpu.canPresent = [](VkInstance instance, VkPhysicalDevice device, uint32_t family) {
        return glfwGetPhysicalDevicePresentationSupport(instance, device, family) == GLFW_TRUE;
    };
    std::optional<GpuContext> ctx;
    try {
        ctx.emplace(args.gpu);
    } catch (const Error& e) {
        fail("no Vulkan device can show a window on this display (", e.what(), "); ", kUseRender);
    }

    const CameraParams sceneCamera = p.scene.camera;
    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    std::string title = "vmls view " + p.scene.file.filename().string();
    // A scripted session's window is the scene's image; an interactive one has room for the panel.
    const bool scripted = args.frames || args.measure;
    const int windowWidth = int(sceneCamera.width) + (scripted ? 0 : 340);
    const int windowHeight = scripted ? int(sceneCamera.height) : std::max(int(sceneCamera.height), 720);
    GLFWwindow* window = glfwCreateWindow(windowWidth, windowHeight, title.c_str(), nullptr, nullptr);
    if (!window) fail("cannot open a window (", g_glfwError, "); ", kUseRender);
    struct WindowCloser {
        GLFWwindow* w;
        ~WindowCloser() { glfwDestroyWindow(w); }
    } closer{window};

    int exitCode = 0;
    {
        OrbitCamera camera(sceneCamera);
        Input input;
        input.camera = &camera;
        input.panel = !args.frames || args.panel;
        glfwSetWindowUserPointer(window, &input);
        glfwGetCursorPos(window, &input.lastX, &input.lastY);
        glfwSetCursorPosCallback(window, onCursor);
        glfwSetScrollCallback(window, onScroll);
        glfwSetKeyCallback(window, onKey);
        glfwSetMouseButtonCallback(window, onButton);
        glfwSetFramebufferSizeCallback(window, onResize);
        glfwSetWindowRefreshCallback(window, onRefresh);
        ImGuiSession imgui(window);

        Presenter presenter(*ctx, window, true);
        ViewSession session(*ctx, std::move(p));
        Panel panel(session, ctx->deviceName());
        FrameDrawer drawer(presenter, panel);
        FrameInfo info;
        if (args.frames && args.panel) panel.openAll();

        if (args.measure) {
            measure(session, drawer, camera, sceneCamera.width, sceneCamera.height,
                    args.frames.value_or(20));
        } else if (args.frames) {
            // Scripted: full resolution at the scene's size, so that frame N equals vmls render.
            Image last;
            std::vector<uint8_t> shot;
            OrbitCamera c = camera;
            for (int i = 0; i < *args.frames; ++i) {
                glfwPollEvents();
                c = camera;
                c.orbit(glm::radians(args.orbitDeg) * double(i + 1) / double(*args.frames), 0.0);
                double t0 = nowMs();
                Rendering r = session.render(c.basis(sceneCamera.width, sceneCamera.height));
                double renderMs = nowMs() - t0;
                info.stats = r.stats;
                info.frameMs = renderMs;
                info.refineMs = renderMs;
                info.fps = drawer.fps();
                info.width = r.image.width;
                info.height = r.image.height;
                info.state = "full quality";
                const bool lastFrame = i + 1 == *args.frames;
                drawer.present(r.image, info, args.panel, lastFrame && args.windowShot ? &shot : nullptr);
                std::cout << "frame " << i + 1 << ": " << r.image.width << "x" << r.image.height
                          << " in " << nowMs() - t0 << " ms (render " << renderMs << " ms";
                // (lavapipe's timestamps miss compute work after the panel's graphics pass)
                if (!args.panel) std::cout << ", GPU " << r.stats.renderMs << " ms";
                std::cout << ")\n";
                last = std::move(r.image);
            }
            if (args.screenshot) {
                fs::path png = fs::path(*args.screenshot).replace_extension(".png");
                writeExr(*args.screenshot, last);
                writePng(png, last);
                std::cout << args.screenshot->string() << ": " << last.width << "x" << last.height
                          << " after " << *args.frames << " frames\n";
            }
            if (args.saveScene) {
                saveScene(*args.saveScene, sceneToSave(session, c));
                std::cout << args.saveScene->string() << ": the scene with the last frame's camera\n";
            }
            if (args.windowShot) {
                writePngRgba8(*args.windowShot, presenter.captureWidth(), presenter.captureHeight(), shot);
                std::cout << args.windowShot->string() << ": the window, " << presenter.captureWidth()
                          << "x" << presenter.captureHeight() << (args.panel ? ", panel open" : "")
                          << "\n";
            }
        } else {
            int idleFrames = 0;
            bool refined = false;
            PreviewScale previewScale;
            Image shown;               // what the window shows
            uint32_t bandRow = 0;      // refinement: the next full-resolution row to render
            uint32_t bandRows = 0;     // rows per band, sized to kFrameBudgetMs
            double refineStart = nowMs();
            while (!glfwWindowShouldClose(window)) {
                // At rest, wake for input, for a finished edit and for the panel's hover.
                if (refined && !session.busy()) glfwWaitEventsTimeout(0.1);
                else glfwPollEvents();
                if (session.update()) input.changed = true;
                // While an edit builds (and the view rests), the frame on screen stays and the
                // cores go to the build: refining the old state would be thrown away.
                const bool waitForEdit = session.busy() && !input.changed;
                if (input.changed) {
                    input.changed = false;
                    idleFrames = 0;
                    refined = false;
                }
                info.fps = drawer.fps();
                int fw = 0, fh = 0;
                glfwGetFramebufferSize(window, &fw, &fh);
                if (fw <= 0 || fh <= 0) continue;
                const uint32_t width = uint32_t(fw), height = uint32_t(fh);
                PanelActions actions;
                if (refined || waitForEdit) {
                    // The panel's own frames: at rest about 10 a second, while a build only on input.
                    const bool draw = !shown.pixels.empty() &&
                                      (input.redraw || (input.panel && !waitForEdit));
                    if (draw) actions = drawer.present(shown, info, input.panel);
                    else if (waitForEdit) std::this_thread::sleep_for(std::chrono::milliseconds(5));
                    input.redraw = false;
                } else if (idleFrames < kIdleFramesBeforeRefine) {
                    input.redraw = false;
                    uint32_t w = previewScale.of(width), h = previewScale.of(height);
                    double t0 = nowMs();
                    Rendering r = session.render(camera.basis(w, h));
                    info.stats = r.stats;
                    info.frameMs = nowMs() - t0;
                    previewScale.update(info.frameMs);
                    info.width = w;
                    info.height = h;
                    info.state = cat("preview ", w, "x", h);
                    if (++idleFrames == kIdleFramesBeforeRefine) {
                        // Refine over the preview, band by band, each within the frame budget.
                        shown = upscaled(r.image, width, height);
                        bandRow = 0;
                        bandRows = std::max(1u, height / 16);
                        refineStart = nowMs();
                        info.stats = RenderStats{};
                    }
                    actions = drawer.present(r.image, info, input.panel);
                } else if (shown.width != width || shown.height != height) {
                    idleFrames = 0;  // resized without a callback: start over
                    continue;
                } else {
                    input.redraw = false;
                    uint32_t rows = std::min(bandRows, height - bandRow);
                    double t0 = nowMs();
                    Rendering r = session.render(bandCamera(camera.basis(width, height), bandRow, rows));
                    double ms = nowMs() - t0;
                    std::copy(r.image.pixels.begin(), r.image.pixels.end(),
                              shown.pixels.begin() + ptrdiff_t(size_t(bandRow) * width));
                    bandRow += rows;
                    bandRows = std::clamp(uint32_t(double(rows) * kFrameBudgetMs / std::max(ms, 1.0)),
                                          1u, height);
                    accumulate(info.stats, r.stats);
                    info.frameMs = ms;
                    info.width = width;
                    info.height = height;
                    info.state = cat("refining ", int(100.0 * bandRow / height), "%");
                    if (bandRow >= height) {
                        refined = true;
                        info.refineMs = nowMs() - refineStart;
                        info.state = "full quality";
                        glfwSetWindowTitle(window, cat(title, " - ", width, "x", height, " in ",
                                                       int(info.refineMs), " ms").c_str());
                    }
                    actions = drawer.present(shown, info, input.panel);
                }
                if (actions.resetCamera) {
                    camera.reset();
                    input.changed = true;
                }
                if (actions.screenshot) {
                    try {
                        // The full-quality frame of the current view, rendered now if need be.
                        Image image = refined ? shown : session.render(camera.basis(width, height)).image;
                        fs::path exr = *actions.screenshot + ".exr", png = *actions.screenshot + ".png";
                        writeExr(exr, image);
                        writePng(png, image);
                        panel.setMessage(cat("wrote ", exr.string(), " and ", png.string()));
                    } catch (const Error& e) {
                        panel.setMessage(e.what());
                    }
                }
                if (actions.saveScene) {
                    try {
                        saveScene(*actions.saveScene, sceneToSave(session, camera));
                        panel.setMessage(cat("saved ", *actions.saveScene));
                    } catch (const Error& e) {
                        panel.setMessage(e.what());
                    }
                }
            }
        }
        if (ctx->validation().errors + ctx->validation().warnings > 0) exitCode = -1;
    }
    if (exitCode != 0)
        fail("the Vulkan validation layer reported ", ctx->validation().errors.load(), " errors and ",
             ctx->validation().warnings.load(), " warnings");
    return 0;
}

}  // namespace vmls
