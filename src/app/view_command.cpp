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
#include <vector>

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>

#include "app/prepared.h"
#include "core/error.h"
#include "io/image_io.h"
#include "view/orbit_camera.h"
#include "view/presenter.h"

namespace fs = std::filesystem;

namespace vmls {

const char* const kViewUsage = R"(  vmls view SCENE [--set TABLE.KEY=VALUE ...] [--device N] [--validate]
            [--frames N --orbit DEG --screenshot FILE.exr]
      Opens a window on SCENE: left drag orbits, right or middle drag pans, the wheel zooms, R
      resets the camera, Esc closes. --frames renders N full-resolution frames orbiting DEG
      degrees in total about the up axis, writes the last to FILE.exr and .png, and exits.
)";

namespace {

constexpr const char* kUseRender = "use 'vmls render SCENE' to render to a file instead";
constexpr uint32_t kPreviewDivisor = 4;  // reduced resolution while the view moves, per axis
constexpr int kIdleFramesBeforeRefine = 2;
constexpr double kFrameBudgetMs = 100.0;  // a refinement band's target render time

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
            if (n < 1 || n != std::floor(n)) fail("--frames needs a whole number >= 1");
            a.frames = int(n);
        } else if (s == "--orbit") {
            a.orbitDeg = number("an angle in degrees");
        } else if (s == "--screenshot") {
            a.screenshot = value("an EXR path");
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

// What the input callbacks change; read by the frame loop.
struct Input {
    OrbitCamera* camera = nullptr;
    bool changed = true;    // the view moved: preview, then refine
    bool redraw = false;    // the window needs the last frame again
    double lastX = 0.0, lastY = 0.0;
};

Input& inputOf(GLFWwindow* w) { return *static_cast<Input*>(glfwGetWindowUserPointer(w)); }

void onCursor(GLFWwindow* w, double x, double y) {
    Input& in = inputOf(w);
    double dx = x - in.lastX, dy = y - in.lastY;
    in.lastX = x;
    in.lastY = y;
    int width = 0, height = 0;
    glfwGetWindowSize(w, &width, &height);
    if (height <= 0) return;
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
    inputOf(w).camera->zoom(std::pow(0.9, yoffset));
    inputOf(w).changed = true;
}

void onKey(GLFWwindow* w, int key, int, int action, int) {
    if (action != GLFW_PRESS) return;
    if (key == GLFW_KEY_R) {
        inputOf(w).camera->reset();
        inputOf(w).changed = true;
    } else if (key == GLFW_KEY_ESCAPE || key == GLFW_KEY_Q) {
        glfwSetWindowShouldClose(w, GLFW_TRUE);
    }
}

void onResize(GLFWwindow* w, int, int) { inputOf(w).changed = true; }
void onRefresh(GLFWwindow* w) { inputOf(w).redraw = true; }

double msSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int runViewCommand(int argc, char** argv) {
    ViewArgs args = parseViewArgs(argc, argv);
    GlfwSession glfw;

    Prepared p = prepare(args.scene, args.overrides, false);
    for (const auto& w : stabilityWarnings(p)) std::cerr << "vmls: warning: " << w << "\n";
    double tableMs = 0.0;
    PreintTables tables = buildTables(p, tableMs);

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

    const CameraDesc& sceneCamera = p.scene.camera;
    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    std::string title = "vmls view " + p.scene.file.filename().string();
    GLFWwindow* window = glfwCreateWindow(int(sceneCamera.width), int(sceneCamera.height),
                                          title.c_str(), nullptr, nullptr);
    if (!window) fail("cannot open a window (", g_glfwError, "); ", kUseRender);
    struct WindowCloser {
        GLFWwindow* w;
        ~WindowCloser() { glfwDestroyWindow(w); }
    } closer{window};

    int exitCode = 0;
    {
        Presenter presenter(*ctx, window);
        SceneRenderer renderer(*ctx, p, tables);
        OrbitCamera camera(sceneCamera);

        if (args.frames) {
            // Scripted: full resolution at the scene's size, so that frame N equals vmls render.
            Image last;
            for (int i = 0; i < *args.frames; ++i) {
                glfwPollEvents();
                OrbitCamera c = camera;
                c.orbit(glm::radians(args.orbitDeg) * double(i + 1) / double(*args.frames), 0.0);
                auto t0 = std::chrono::steady_clock::now();
                Rendering r = renderer.render(c.basis(sceneCamera.width, sceneCamera.height));
                double renderMs = msSince(t0);
                presenter.present(r.image);
                std::cout << "frame " << i + 1 << ": " << r.image.width << "x" << r.image.height
                          << " in " << msSince(t0) << " ms (render " << renderMs << " ms, GPU "
                          << r.stats.renderMs << " ms)\n";
                last = std::move(r.image);
            }
            if (args.screenshot) {
                fs::path png = fs::path(*args.screenshot).replace_extension(".png");
                writeExr(*args.screenshot, last);
                writePng(png, last);
                std::cout << args.screenshot->string() << ": " << last.width << "x" << last.height
                          << " after " << *args.frames << " frames\n";
            }
        } else {
            Input input;
            input.camera = &camera;
            glfwSetWindowUserPointer(window, &input);
            glfwGetCursorPos(window, &input.lastX, &input.lastY);
            glfwSetCursorPosCallback(window, onCursor);
            glfwSetScrollCallback(window, onScroll);
            glfwSetKeyCallback(window, onKey);
            glfwSetFramebufferSizeCallback(window, onResize);
            glfwSetWindowRefreshCallback(window, onRefresh);
            int idleFrames = 0;
            bool refined = false;
            Image shown;               // what the window shows
            uint32_t bandRow = 0;      // refinement: the next full-resolution row to render
            uint32_t bandRows = 0;     // rows per band, sized to kFrameBudgetMs
            auto refineStart = std::chrono::steady_clock::now();
            while (!glfwWindowShouldClose(window)) {
                if (refined) glfwWaitEvents(); else glfwPollEvents();
                if (input.changed) {
                    input.changed = false;
                    idleFrames = 0;
                    refined = false;
                }
                int fw = 0, fh = 0;
                glfwGetFramebufferSize(window, &fw, &fh);
                if (fw <= 0 || fh <= 0) continue;
                const uint32_t width = uint32_t(fw), height = uint32_t(fh);
                if (refined) {
                    if (input.redraw && !shown.pixels.empty()) presenter.present(shown);
                    input.redraw = false;
                    continue;
                }
                input.redraw = false;
                if (idleFrames < kIdleFramesBeforeRefine) {
                    uint32_t w = std::max(1u, width / kPreviewDivisor);
                    uint32_t h = std::max(1u, height / kPreviewDivisor);
                    auto t0 = std::chrono::steady_clock::now();
                    Rendering r = renderer.render(camera.basis(w, h));
                    presenter.present(r.image);
                    glfwSetWindowTitle(window, cat(title, " - preview ", w, "x", h, " in ",
                                                   int(msSince(t0)), " ms").c_str());
                    if (++idleFrames == kIdleFramesBeforeRefine) {
                        // Refine over the preview, band by band, each within the frame budget.
                        shown = upscaled(r.image, width, height);
                        bandRow = 0;
                        bandRows = std::max(1u, height / 16);
                        refineStart = std::chrono::steady_clock::now();
                    }
                    continue;
                }
                if (shown.width != width || shown.height != height) {
                    idleFrames = 0;  // resized without a callback: start over
                    continue;
                }
                uint32_t rows = std::min(bandRows, height - bandRow);
                auto t0 = std::chrono::steady_clock::now();
                Rendering r = renderer.render(bandCamera(camera.basis(width, height), bandRow, rows));
                double ms = msSince(t0);
                std::copy(r.image.pixels.begin(), r.image.pixels.end(),
                          shown.pixels.begin() + ptrdiff_t(size_t(bandRow) * width));
                bandRow += rows;
                bandRows = std::clamp(uint32_t(double(rows) * kFrameBudgetMs / std::max(ms, 1.0)), 1u,
                                      height);
                presenter.present(shown);
                if (bandRow >= height) {
                    refined = true;
                    glfwSetWindowTitle(window, cat(title, " - ", width, "x", height, " in ",
                                                   int(msSince(refineStart)), " ms").c_str());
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
