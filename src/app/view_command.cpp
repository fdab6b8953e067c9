// vmls view: the window's arguments, checked together, handed to view/'s window (runView).
#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "app/commands.h"
#include "core/error.h"
#include "view/view_options.h"
#include "view/view_window.h"

namespace vmls {
namespace {

constexpr const char* kHelp =
    "Opens a window on SCENE with a panel (F1 hides it): the transfer-function editor,\n"
    "integration, reconstruction and lighting, statistics, screenshot and save. Left drag\n"
    "orbits, right or middle drag pans, the wheel zooms, R resets the camera, Esc closes. While\n"
    "the view or a parameter changes it renders previews (one of five sizes from 1/4 to 1/16 per\n"
    "axis, chosen from the previews' GPU time), then refines to full quality in bands of about\n"
    "100 ms.\n"
    "--frames renders N full-resolution frames orbiting DEG degrees in total about the up axis,\n"
    "writes the last to FILE.exr and .png (the rendering) and, with --window-shot, the window as\n"
    "shown (with --panel, the panel open), with --save-scene the scene with the last frame's\n"
    "camera (what the panel's Save writes), and exits. --measure prints frames per second while\n"
    "orbiting (progressive) and at full quality, and the latency of transfer-function edits.";

struct ViewArgs {
    std::vector<std::string> inputs;
    ViewOptions options;
};

double number(const std::string& option, const std::string& what, const std::string& v) {
    char* end = nullptr;
    double x = std::strtod(v.c_str(), &end);
    if (v.empty() || *end != '\0' || !std::isfinite(x))
        fail(option, " needs ", what, ", got '", v, "'");
    return x;
}

// The options that only a scripted session (--frames) or --measure takes.
void checkCombinations(const ViewOptions& o) {
    if (o.screenshot && !o.frames) fail("--screenshot needs --frames N (a scripted session)");
    if (o.windowShot && !o.frames) fail("--window-shot needs --frames N (a scripted session)");
    if (o.saveScene && !o.frames)
        fail("--save-scene needs --frames N (a scripted session); the panel saves");
    if (o.panel && !o.frames)
        fail("--panel is for scripted sessions (--frames N); the window shows it anyway");
    if (o.measure && (o.screenshot || o.windowShot || o.orbitDeg != 0.0))
        fail("--measure runs its own session; it takes --frames N only");
    if (o.orbitDeg != 0.0 && !o.frames) fail("--orbit needs --frames N (a scripted session)");
}

int runViewCommand(const CLI::App& app, ViewArgs args) {
    rejectUnknown(app);
    args.options.scene = oneInput(app, args.inputs, "scene file");
    checkCombinations(args.options);
    return runView(std::move(args.options));
}

void addSessionOptions(CLI::App& app, ViewOptions& o) {
    addValue(app, "--frames", "a frame count", "N",
             "a scripted session: renders N full-resolution frames, then exits",
             [&o](const std::string& v) {
                 double n = number("--frames", "a frame count", v);
                 if (n < 1 || n > 1e6 || n != std::floor(n))
                     fail("--frames needs a whole number from 1 to 1000000, got ", n);
                 o.frames = int(n);
             });
    addValue(app, "--orbit", "an angle in degrees", "DEG",
             "the scripted session orbits DEG degrees in total about the up axis",
             [&o](const std::string& v) {
                 o.orbitDeg = number("--orbit", "an angle in degrees", v);
             });
    addValue(app, "--screenshot", "an EXR path", "FILE.exr",
             "writes the last frame to FILE.exr and FILE.png",
             [&o](const std::string& v) { o.screenshot = v; });
    app.add_flag("--panel", o.panel, "the scripted session shows the panel, every section open");
    addValue(app, "--window-shot", "a PNG path", "FILE.png", "writes the window as shown",
             [&o](const std::string& v) { o.windowShot = v; });
    addValue(app, "--save-scene", "a TOML path", "FILE.toml",
             "writes the scene with the last frame's camera",
             [&o](const std::string& v) { o.saveScene = v; });
    app.add_flag("--measure", o.measure,
                 "prints frame rates while orbiting (--frames N of them, default 20) and the "
                 "latency of transfer-function edits");
}

}  // namespace

Command addViewCommand(CLI::App& vmls) {
    auto args = std::make_shared<ViewArgs>();
    CLI::App* app = vmls.add_subcommand("view", "opens a scene in a window with a panel");
    setUsage(*app,
             "vmls view SCENE [--set TABLE.KEY=VALUE ...] [--device N] [--validate]\n"
             "          [--frames N [--orbit DEG] [--screenshot FILE.exr] [--panel]\n"
             "           [--window-shot FILE.png] [--save-scene FILE.toml]]\n"
             "          [--measure [--frames N]]");
    app->footer(kHelp);
    addInputs(*app, "SCENE", "the scene file (TOML)", args->inputs);
    addOverrides(*app, args->options.overrides);
    addGpuOptions(*app, args->options.gpu);
    addSessionOptions(*app, args->options);
    return {app, [app, args] { return runViewCommand(*app, *args); }};
}

}  // namespace vmls
