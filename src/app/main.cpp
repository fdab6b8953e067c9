// vmls command line: parse, call the library, report. Every Error is caught here and printed as
// one sentence with a non-zero exit.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "app/bench.h"
#include "app/mesh_command.h"
#include "app/view_command.h"
#include "core/error.h"
#include "core/progress.h"
#include "gpu/vulkan_context.h"
#include "io/image_compare.h"
#include "io/image_io.h"
#include "io/study_file.h"
#include "preint/preint_table.h"
#include "reference/reference_renderer.h"
#include "render/scene_renderer.h"
#include "scene/outputs.h"
#include "scene/prepared_scene.h"
#include "scene/stability_warnings.h"
#include "scene/tables.h"

namespace fs = std::filesystem;
using namespace vmls;

namespace {

constexpr const char* kUsage = R"(usage:
  vmls render SCENE [-o OUT.exr] [--set TABLE.KEY=VALUE ...] [--reference] [--truth]
              [--heatmap FILE.png] [--device N] [--validate]
      Renders SCENE (TOML) to OUT.exr (float RGBA), OUT.png (preview) and OUT.json (stats).
      Default OUT: out/<scene name>.exr. --reference uses the CPU reference renderer; --truth
      integrates with the scene's truth_step (ground truth); --heatmap writes MLS evaluations
      per pixel as a colour-mapped PNG. --set overrides a scene key, e.g.
      --set integration.scheme=standard --set camera.width=256 (repeatable).
  vmls view SCENE [--set TABLE.KEY=VALUE ...] [--frames N ...] [--measure]
      Opens SCENE in a window with a panel (transfer-function editor, integration,
      reconstruction, lighting, statistics, screenshot, save); 'vmls view' prints the options.
  vmls compare A.exr B.exr [--diff FILE.png] [--gain G]
      RMSE over premultiplied RGB, max abs error and the share of pixels differing by more than
      1/255; --diff writes |A - B| * G (default 10) as a PNG.
  vmls info SCENE [--set TABLE.KEY=VALUE ...]
                         Prints what the scene resolves to (volume, units, camera, tables).
  vmls devices           Lists Vulkan devices and why any is rejected.
  vmls bench [BENCH.toml] [--quick] [-o DIR] [--no-charts] [--device N]
      Renders every configuration of BENCH.toml (default bench/table1.toml) on the GPU: median
      GPU time, evaluations, RMSE against each reconstruction's ground truth and the analytic
      truth; writes DIR/bench.csv, table1.md, quality.csv/.md and charts (default DIR out/bench).
      --quick runs the file's [quick] sweep. A stability sweep file (bench/stability/*.toml, with
      a [study] table) runs that study instead: DIR/STUDY.csv, STUDY.md (its findings) and
      charts (default DIR out/stability).
  vmls mesh box|surface|torus|info|convert ...
      Tetrahedral meshes with TetGen, and mesh file statistics ('vmls mesh' lists the options).
Options: --device N picks a device from 'vmls devices'; --validate enables the Vulkan validation
layer and fails on any message (also VMLS_VALIDATION=1).
)";

struct Args {
    std::string command;
    std::vector<fs::path> inputs;  // scene, or the two images of compare
    std::optional<fs::path> output;
    std::optional<fs::path> heatmap;
    std::optional<fs::path> diff;
    double gain = 10.0;
    std::vector<std::string> overrides;  // --set table.key=value
    bool reference = false;
    bool truth = false;
    bool quick = false;
    bool charts = true;
    GpuOptions gpu;
};

Args parseArgs(int argc, char** argv) {
    Args a;
    if (argc < 2) fail("no command given\n", kUsage);
    a.command = argv[1];
    for (int i = 2; i < argc; ++i) {
        std::string s = argv[i];
        auto value = [&](const char* what) -> std::string {
            if (i + 1 >= argc) fail("option ", s, " needs ", what);
            return argv[++i];
        };
        if (s == "-o" || s == "--output") {
            a.output = value("an output path");
        } else if (s == "--reference") {
            a.reference = true;
        } else if (s == "--set") {
            a.overrides.push_back(value("TABLE.KEY=VALUE"));
        } else if (s == "--truth") {
            a.truth = true;
        } else if (s == "--quick") {
            a.quick = true;
        } else if (s == "--no-charts") {
            a.charts = false;
        } else if (s == "--heatmap") {
            a.heatmap = value("a PNG path");
        } else if (s == "--diff") {
            a.diff = value("a PNG path");
        } else if (s == "--gain") {
            std::string v = value("a number");
            char* end = nullptr;
            a.gain = std::strtod(v.c_str(), &end);
            if (v.empty() || *end != '\0' || !(a.gain > 0.0) || !std::isfinite(a.gain))
                fail("--gain needs a positive number, got '", v, "'");
        } else if (s == "--validate") {
            a.gpu.validation = true;
        } else if (s == "--device") {
            std::string v = value("a device index");
            char* end = nullptr;
            long n = std::strtol(v.c_str(), &end, 10);
            if (v.empty() || *end != '\0' || n < 0) fail("--device needs a device index, got '", v, "'");
            a.gpu.device = int(n);
        } else if (!s.empty() && s[0] == '-') {
            fail("unknown option '", s, "'\n", kUsage);
        } else {
            a.inputs.push_back(s);
        }
    }
    return a;
}

/// The one scene file a command takes.
fs::path sceneArgument(const Args& args) {
    if (args.inputs.size() != 1)
        fail("vmls ", args.command, " needs exactly one scene file\n", kUsage);
    return args.inputs[0];
}

Prepared prepare(const Args& args) {
    return vmls::prepare(sceneArgument(args), args.overrides, args.truth);
}

int cmdDevices() {
    auto devices = GpuContext::enumerateDevices();
    if (devices.empty()) {
        std::cout << "no Vulkan devices (install mesa-vulkan-drivers for lavapipe)\n";
        return 1;
    }
    for (const auto& d : devices) {
        std::cout << d.index << ": " << d.name << " (" << d.type << ", Vulkan " << d.apiVersion
                  << ")";
        if (d.suitable)
            std::cout << " - usable\n";
        else
            std::cout << " - rejected: " << d.reason << "\n";
    }
    return 0;
}

std::string describeIntegration(const Prepared& p) {
    const IntegrationParams& s = p.scene.integration;
    std::vector<double> lengths = tableLengths(s);
    std::string tables = cat("tables ", s.tableSize, "^2 x ", lengths.size(), " lengths ",
                             lengths.front(), " .. ", lengths.back(), ", quadrature step ",
                             tableQuadratureStep(s, lengths));
    if (s.scheme == Scheme::Adaptive)
        return cat("adaptive, l_min ", s.lMin, ", l_max ", s.lMax, ", epsilon ", s.epsilon,
                   ", extrema test ", s.extrema ? "on" : "off", ", ", tables);
    return cat(toString(s.scheme), ", step ", s.standardStep(), " units, ", tables);
}

/// The volume lines of vmls info: the grid, or the mesh / points with supports, octree and hull.
void describeVolume(const Prepared& p) {
    if (!p.irregular) {
        const auto& g = p.grid;
        Box box = g.box();
        std::cout << "volume:       " << g.dims.x << " x " << g.dims.y << " x " << g.dims.z
                  << " regular grid, values " << g.minValue << " .. " << g.maxValue << "\n"
                  << "box:          [" << box.lo.x << ", " << box.lo.y << ", " << box.lo.z
                  << "] .. [" << box.hi.x << ", " << box.hi.y << ", " << box.hi.z << "]\n"
                  << "length unit:  " << g.unit() << " world units (smallest spacing)\n";
        return;
    }
    const IrregularVolume& v = *p.irregular;
    const OctreeStats& o = v.octree.stats;
    const ReconstructionParams& rec = p.scene.reconstruction;
    if (v.fromGrid) {
        const auto& g = p.grid;
        std::cout << "volume:       " << g.dims.x << " x " << g.dims.y << " x " << g.dims.z
                  << " regular grid, values " << g.minValue << " .. " << g.maxValue
                  << "; its samples searched by the redundant octree\n"
                  << "length unit:  " << g.unit() << " world units (smallest spacing)\n"
                  << "supports:     balls of " << v.supports.meanRadius << " world units ("
                  << p.scene.reconstruction.support << " x the smallest spacing)\n"
                  << "octree:       depth " << o.depth << ", " << o.nodes << " nodes, "
                  << o.leaves << " leaves, leaf list mean " << o.meanLeafList << " max "
                  << o.maxLeafList << ", " << o.referencesPerSample << " references per sample, "
                  << o.bytes << " bytes, built in " << o.buildMs << " ms\n";
        return;
    }
    std::cout << "volume:       " << v.mesh.file.string() << " (" << v.mesh.format << "): "
              << v.points.size() << " " << (v.mesh.scattered() ? "scattered points" : "vertices")
              << ", " << v.mesh.tets.size() << " tets, values '" << v.mesh.valueName << "' "
              << p.grid.minValue << " .. " << p.grid.maxValue << "\n";
    if (v.curvilinear) {
        const auto& c = *v.curvilinear;
        std::cout << "curvilinear:  " << c.dims.x << " x " << c.dims.y << " x " << c.dims.z
                  << " grid, solution " << p.scene.volume.solution.string() << " (Mach " << c.mach
                  << ", Re " << c.reynolds << "); " << c.cells << " cells as 5 tets each, "
                  << c.weldedPoints << " coincident points welded, " << c.droppedTets
                  << " degenerate tets dropped, " << c.blankedPoints << " points blanked\n";
    }
    const double c = rec.meshSupport();
    std::cout << "box:          [" << v.box.lo.x << ", " << v.box.lo.y << ", " << v.box.lo.z
              << "] .. [" << v.box.hi.x << ", " << v.box.hi.y << ", " << v.box.hi.z << "]\n"
              << "length unit:  " << v.points.unit
              << " world units (median nearest-neighbour distance)\n";
    if (v.points.ellipsoidal())
        std::cout << "supports:     ellipsoids from the one-ring covariance, scaled to " << c
                  << " x the " << rec.neighbours << "th nearest sample in their metric: "
                  << "semi-axes mean " << v.supports.meanRadius << " (longest) / "
                  << v.supports.meanMinorAxis << " (shortest) world units, aspect mean "
                  << v.supports.meanAspect << " max " << v.supports.maxAspect << " ("
                  << v.supports.aspectClamped << " limited to " << rec.anisotropyLimit << ")\n";
    else
        std::cout << "supports:     balls, h_i = " << c << " x distance to the " << rec.neighbours
                  << "th nearest sample: " << v.supports.minRadius << " .. "
                  << v.supports.maxRadius << ", mean " << v.supports.meanRadius
                  << " world units\n";
    std::cout << "octree:       depth " << o.depth << ", " << o.nodes << " nodes, " << o.leaves
              << " leaves, leaf list mean " << o.meanLeafList << " max " << o.maxLeafList << ", "
              << o.referencesPerSample << " references per sample, " << o.bytes << " bytes, built in "
              << o.buildMs << " ms\n";
    if (v.hull)
        std::cout << "hull:         " << v.boundaryFaces << " boundary faces, BVH of "
                  << v.hull->nodes().size() << " nodes, " << v.hull->gpuData().bytes()
                  << " bytes, built in " << v.hullMs << " ms\n";
    else
        std::cout << "hull:         none (scattered points): rays integrate over the box\n";
}

void printWarnings(const Prepared& p) {
    for (const std::string& w : stabilityWarnings(p)) std::cerr << "vmls: warning: " << w << "\n";
}

int cmdInfo(const Args& args) {
    Prepared p = prepare(args);
    const ReconstructionParams& mls = p.scene.reconstruction;
    const LightingParams& lighting = p.scene.lighting;
    printWarnings(p);
    std::cout << "scene:        " << p.scene.file.string() << "\n";
    describeVolume(p);
    std::cout << "tf range:     " << p.range.x << " .. " << p.range.y << "\n"
              << "reconstruct:  " << describe(mls, p.irregular && !p.irregular->fromGrid)
              << (mls.method != Method::Mls ? ""
                  : p.irregular               ? ", neighbours by the redundant octree"
                                              : ", neighbours by index window")
              << "\n"
              << "lighting:     "
              << (lighting.enabled
                      ? cat("Blinn-Phong, ambient ", lighting.ambient, ", diffuse ",
                            lighting.diffuse, ", specular ", lighting.specular, ", shininess ",
                            lighting.shininess, lighting.headlight ? ", headlight" : "", ", ",
                            lighting.lights.size(), " directional lights")
                      : std::string("off"))
              << "\n"
              << "integration:  " << describeIntegration(p) << "\n"
              << "camera:       eye (" << p.scene.camera.eye->x << ", " << p.scene.camera.eye->y
              << ", " << p.scene.camera.eye->z << "), " << p.scene.camera.width << " x "
              << p.scene.camera.height << "\n"
              << "pass budget:  "
              << (p.irregular ? loopTripsPerEvaluation(mls, p.irregular->octree)
                              : loopTripsPerEvaluation(mls))
              << " loop trips per evaluation\n";
    return 0;
}

int cmdCompare(const Args& args) {
    if (args.inputs.size() != 2) fail("vmls compare needs two EXR images\n", kUsage);
    Image a = readExr(args.inputs[0]);
    Image b = readExr(args.inputs[1]);
    ImageDiff d = compareImages(a, b);
    std::cout << "rmse " << d.rmse << "\nmax_abs " << d.maxAbs << "\nalpha_rmse " << d.alphaRmse
              << "\npixels_over_1/255 " << d.pixelsOver << " of " << d.pixels << " ("
              << 100.0 * d.fractionOver << "%)\n";
    if (args.diff) {
        writePng(*args.diff, differenceImage(a, b, args.gain));
        std::cout << "diff " << args.diff->string() << " (|A - B| x " << args.gain << ")\n";
    }
    return 0;
}

int cmdRender(const Args& args) {
    Prepared p = prepare(args);
    printWarnings(p);
    fs::path out = args.output ? *args.output : fs::path("out") / (p.scene.file.stem().string() + ".exr");

    double tableMs = 0.0;
    PreintTables tables = buildTables(p, tableMs);
    CameraBasis camera = makeCameraBasis(p.scene.camera);
    Rendering rendering;
    if (args.reference) {
        rendering = renderReference(p.field(), tables, p.settings(), camera);
    } else {
        GpuContext ctx(args.gpu);
        SceneRenderer renderer(ctx, p.renderInputs(), tables);
        rendering = renderer.render(camera);
        const RenderStats& stats = rendering.stats;
        if (ctx.validation().errors + ctx.validation().warnings > 0)
            fail("the Vulkan validation layer reported ", ctx.validation().errors.load(),
                 " errors and ", ctx.validation().warnings.load(), " warnings");
        if (stats.unfinishedRays > 0)
            fail(stats.unfinishedRays, " rays did not finish within ", stats.passes,
                 " passes; this is a bug, please report it");
    }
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

int main(int argc, char** argv) {
    try {
        if (argc >= 2 && std::string(argv[1]) == "mesh") return runMeshCommand(argc, argv);
        if (argc >= 2 && std::string(argv[1]) == "view") return runViewCommand(argc, argv);
        Args args = parseArgs(argc, argv);
        if (args.command == "render") return cmdRender(args);
        if (args.command == "info") return cmdInfo(args);
        if (args.command == "compare") return cmdCompare(args);
        if (args.command == "devices") return cmdDevices();
        if (args.command == "bench") {
            if (args.inputs.size() > 1) fail("vmls bench takes at most one benchmark file\n", kUsage);
            BenchOptions options;
            options.file = args.inputs.empty() ? fs::path("bench/table1.toml") : args.inputs[0];
            options.out = args.output ? *args.output : fs::path("out/bench");
            options.quick = args.quick;
            options.charts = args.charts;
            options.gpu = args.gpu;
            if (isStudyFile(options.file)) {
                if (!args.output) options.out = fs::path("out/stability");
                return runStudy(options);
            }
            return runBench(options);
        }
        if (args.command == "-h" || args.command == "--help" || args.command == "help") {
            std::cout << kUsage;
            return 0;
        }
        fail("unknown command '", args.command, "'\n", kUsage);
    } catch (const Error& e) {
        std::cerr << "vmls: error: " << e.what() << "\n";
        return 1;
    } catch (const vk::SystemError& e) {
        std::cerr << "vmls: error: Vulkan call failed: " << e.what() << "\n";
        return 1;
    } catch (const std::exception& e) {
        std::cerr << "vmls: error: " << e.what() << "\n";
        return 1;
    }
}
