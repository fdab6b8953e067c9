// vmls render: a scene to OUT.exr (float RGBA), OUT.png (preview) and OUT.json (stats), on the
// GPU or with the CPU reference renderer.
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/commands.h"
#include "core/error.h"
#include "gpu/vulkan_context.h"
#include "preint/preint_table.h"
#include "reference/reference_renderer.h"
#include "scene/auto_scheme.h"
#include "scene/outputs.h"
#include "scene/prepared_scene.h"
#include "scene/render_scene.h"
#include "scene/stability_warnings.h"
#include "scene/tables.h"

namespace fs = std::filesystem;

namespace vmls {
namespace {

constexpr const char* kHelp =
    "Renders SCENE (TOML) to OUT.exr (float RGBA), OUT.png (preview) and OUT.json (stats).\n"
    "Default OUT: out/<scene name>.exr. --reference uses the CPU reference renderer; --truth\n"
    "integrates with the scene's truth_step (ground truth); --heatmap writes MLS evaluations\n"
    "per pixel as a colour-mapped PNG. --set overrides a scene key, e.g.\n"
    "--set integration.scheme=standard --set camera.width=256 (repeatable).";

struct RenderArgs {
    std::vector<std::string> inputs;
    std::optional<fs::path> output;
    std::optional<fs::path> heatmap;
    std::vector<std::string> overrides;
    bool reference = false;
    bool truth = false;
    GpuOptions gpu;
};

int runRender(const CLI::App& app, const RenderArgs& args) {
    rejectUnknown(app);
    Prepared p = prepare(oneInput(app, args.inputs, "scene file"), args.overrides, args.truth);
    for (const std::string& w : stabilityWarnings(p)) std::cerr << "vmls: warning: " << w << "\n";
    // scheme = "auto": a pilot on the GPU picks the scheme (for --reference too).
    resolveAutoScheme(p, args.gpu);
    if (p.autoChoice) {
        std::cout << "vmls: " << p.autoChoice->summary() << std::endl;
        if (p.autoChoice->warning) std::cerr << "vmls: warning: " << *p.autoChoice->warning << "\n";
    }
    const fs::path out =
        args.output ? *args.output : fs::path("out") / (p.scene.file.stem().string() + ".exr");

    double tableMs = 0.0;
    PreintTables tables = buildTables(p, tableMs);
    CameraBasis camera = makeCameraBasis(p.scene.camera);
    Rendering rendering = args.reference
                              ? renderReference(p.field(), tables, p.settings(), camera)
                              : renderOnGpu(p, tables, camera, args.gpu);
    RenderStats& stats = rendering.stats;
    stats.tableMs = tableMs;
    writeRenderOutputs(out, p, rendering, args.reference ? "cpu-reference" : "gpu", args.heatmap);
    std::cout << out.string() << ": " << stats.width << "x" << stats.height << ", "
              << stats.mlsEvaluations << " evaluations, " << stats.fallbacks << " fallbacks, "
              << "tables " << stats.tableMs << " ms, render " << stats.renderMs << " ms on "
              << stats.device << "\n";
    return 0;
}

}  // namespace

Command addRenderCommand(CLI::App& vmls) {
    auto args = std::make_shared<RenderArgs>();
    CLI::App* app = vmls.add_subcommand("render", "renders a scene to an EXR, a PNG and stats");
    setUsage(*app,
             "vmls render SCENE [-o OUT.exr] [--set TABLE.KEY=VALUE ...] [--reference] [--truth]\n"
             "            [--heatmap FILE.png] [--device N] [--validate]");
    app->footer(kHelp);
    addInputs(*app, "SCENE", "the scene file (TOML)", args->inputs);
    addValue(*app, "-o,--output", "an output path", "OUT.exr",
             "the image; OUT.png and OUT.json go beside it (default out/<scene name>.exr)",
             [args](const std::string& v) { args->output = v; });
    addOverrides(*app, args->overrides);
    app->add_flag("--reference", args->reference, "renders with the CPU reference renderer");
    app->add_flag("--truth", args->truth, "integrates with the scene's truth_step");
    addValue(*app, "--heatmap", "a PNG path", "FILE.png",
             "writes the MLS evaluations per pixel as a colour-mapped PNG",
             [args](const std::string& v) { args->heatmap = v; });
    addGpuOptions(*app, args->gpu);
    return {app, [app, args] { return runRender(*app, *args); }};
}

}  // namespace vmls
