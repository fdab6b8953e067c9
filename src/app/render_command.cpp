// vmls render: a scene to OUT.exr (float RGBA), OUT.png (preview) and OUT.json (stats), on the
// GPU or with the CPU reference renderer.
#include <filesystem>
#include <iostream>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/commands.h"
#include "core/error.h"
#include "distributed/bricked_render.h"
#include "distributed/brick_volume.h"
#include "distributed/distributed_render.h"
#include "io/scene_file.h"
#include "distributed/mpi_session.h"
#include "gpu/vulkan_context.h"
#include "preint/preint_table.h"
#include "reference/reference_renderer.h"
#include "scene/auto_scheme.h"
#include "scene/outputs.h"
#include "scene/prepared_scene.h"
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
    std::optional<std::string> distribute;  // under mpirun: "data" (default) or "image"
    std::string compositing = "direct";
    bool noGhosts = false;
    size_t brickTexels = 0;
    GpuOptions gpu;
};

int runRender(const CLI::App& app, const RenderArgs& args) {
    rejectUnknown(app);
    const MpiSession& mpi = MpiSession::current();
    DistributedOptions distributed;
    if (args.distribute) distributed.mode = parseDistribute(*args.distribute);
    distributed.compositing = parseCompositing(args.compositing);
    distributed.ghosts = !args.noGhosts;
    distributed.brickTexels = args.brickTexels;
    if (args.reference && args.brickTexels > 0)
        fail("--brick-texels splits the volume on the GPU; --reference renders on the CPU");
    if (!mpi.active() && (args.distribute || args.noGhosts))
        fail("--distribute and --no-ghosts are for runs under mpirun (mpirun -np N vmls render "
             "SCENE); this process was not launched by it");
    if (mpi.active() && args.reference)
        fail("--reference renders on the CPU of one process; run it without mpirun");
    // Data-parallel ranks read only their brick where the format allows it (a raw grid).
    Scene scene = loadScene(oneInput(app, args.inputs, "scene file"), args.overrides);
    // Otherwise one rank reads the file and sends each rank its brick.
    std::shared_ptr<const BrickVolume> brick;
    std::shared_ptr<const Decomposition> split;
    Prepared p;
    if (mpi.active() && scene.integration.scheme == Scheme::Auto && !args.truth)
        fail(scene.file.string(), ": [integration] scheme = \"auto\" picks by a timed pilot, on "
             "which ranks would not agree; run the pilot in one process (vmls render prints its "
             "choice) and give that choice with --set");
    if (mpi.active() && distributed.mode == Distribute::Data &&
        (readsInParts(scene) || mpi.size() > 1)) {
        PartPrepared part = readsInParts(scene)
                                ? prepareInParts(std::move(scene), args.truth, distributed.ghosts)
                                : prepareByOneReader(std::move(scene), args.truth, distributed.ghosts);
        p = std::move(part.p);
        brick = std::move(part.brick);
        split = std::move(part.split);
    } else {
        p = prepareScene(std::move(scene), args.truth);
    }
    if (mpi.rank() == 0)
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
    Rendering rendering =
        mpi.active()     ? renderDistributed(p, tables, camera, args.gpu, distributed, brick, split)
        : args.reference ? renderReference(p.field(), tables, p.settings(), camera)
                         : renderFitting(GpuContext(args.gpu), p, tables, camera, args.brickTexels);
    if (mpi.rank() != 0) return 0;  // rank 0 writes the outputs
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
    addValue(*app, "--distribute", "data or image", "MODE",
             "under mpirun: split the volume into bricks, one per rank (data, the default), or "
             "the image into bands of rows over the whole volume (image)",
             [args](const std::string& v) { args->distribute = v; });
    addValue(*app, "--compositing", "direct or reduce_scatter", "HOW",
             "data-parallel compositing: all-to-all direct send (default) or "
             "MPI_Reduce_scatter_block with a non-commutative over",
             [args](const std::string& v) { args->compositing = v; });
    addValue(*app, "--brick-texels", "a positive integer", "N",
             "diagnostic: render the volume (under mpirun: each rank's brick) in bricks whose "
             "arrays hold at most N texels, as data past one binding is (default: the device's "
             "limit)",
             [args](const std::string& v) {
                 const double n = positiveNumber("--brick-texels", v, false);
                 if (n != std::floor(n) || n > 4e9)
                     fail("--brick-texels needs a whole number of texels up to 4e9, got '", v, "'");
                 args->brickTexels = size_t(n);
             });
    app->add_flag("--no-ghosts", args->noGhosts,
                  "data-parallel diagnostic: bricks hold no ghost samples (shows seams)");
    addGpuOptions(*app, args->gpu);
    return {app, [app, args] { return runRender(*app, *args); }};
}

}  // namespace vmls
