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

#include "core/error.h"
#include "core/progress.h"
#include "gpu/vulkan_context.h"
#include "io/image_io.h"
#include "io/scene.h"
#include "io/stats_json.h"
#include "preint/preint_table.h"
#include "reference/reference_renderer.h"
#include "render/renderer.h"
#include "volume/regular_grid.h"

namespace fs = std::filesystem;
using namespace vmls;

namespace {

constexpr const char* kUsage = R"(usage:
  vmls render SCENE [-o OUT.exr] [--reference] [--device N] [--validate]
      Renders SCENE (TOML) to OUT.exr (float RGBA), OUT.png (preview) and OUT.json (stats).
      Default OUT: out/<scene name>.exr. --reference uses the CPU reference renderer.
  vmls info SCENE        Prints what the scene resolves to (volume, units, camera, tables).
  vmls devices           Lists Vulkan devices and why any is rejected.
Options: --device N picks a device from 'vmls devices'; --validate enables the Vulkan validation
layer and fails on any message (also VMLS_VALIDATION=1).
)";

struct Args {
    std::string command;
    std::optional<fs::path> scene;
    std::optional<fs::path> output;
    bool reference = false;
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
        } else if (!a.scene) {
            a.scene = s;
        } else {
            fail("unexpected argument '", s, "'\n", kUsage);
        }
    }
    return a;
}

/// Everything a render needs, resolved from the scene file.
struct Prepared {
    Scene scene;
    RegularGrid grid;
    dvec2 range;
    MlsGridParams mls;
    StandardSettings settings;
};

Prepared prepare(const fs::path& path) {
    Prepared p;
    p.scene = loadScene(path);
    p.grid = loadRegularGrid(p.scene.volume, p.scene.file);
    resolveCamera(p.scene.camera, p.grid);
    p.range = transferRange(p.scene.volume, p.grid);
    p.mls.basis = p.scene.reconstruction.basis;
    p.mls.support = p.scene.reconstruction.support;
    p.settings.step = p.scene.integration.step;
    p.settings.opacityCutoff = p.scene.integration.opacityCutoff;
    return p;
}

PreintTables buildTables(const Prepared& p, double& ms) {
    TransferFunction tf(p.scene.transfer.points, p.range);
    std::vector<double> lengths = standardLengths(p.settings.step);
    double start = nowMs();
    Progress progress("preintegration tables", 1.0);
    PreintTables tables =
        buildPreintTables(tf, p.scene.integration.tableSize, lengths, lengths.back() / 4.0,
                          [&](double done, double total) { progress.update(done / total); });
    progress.finish();
    ms = nowMs() - start;
    return tables;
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

int cmdInfo(const Args& args) {
    if (!args.scene) fail("vmls info needs a scene file\n", kUsage);
    Prepared p = prepare(*args.scene);
    const auto& g = p.grid;
    Box box = g.box();
    std::cout << "scene:        " << p.scene.file.string() << "\n"
              << "volume:       " << g.dims.x << " x " << g.dims.y << " x " << g.dims.z
              << " regular grid, values " << g.minValue << " .. " << g.maxValue << "\n"
              << "box:          [" << box.lo.x << ", " << box.lo.y << ", " << box.lo.z << "] .. ["
              << box.hi.x << ", " << box.hi.y << ", " << box.hi.z << "]\n"
              << "length unit:  " << g.unit() << " world units (smallest spacing)\n"
              << "tf range:     " << p.range.x << " .. " << p.range.y << "\n"
              << "mls:          " << (p.mls.basis == Basis::Linear ? "linear" : "constant")
              << " basis, support " << p.mls.support << " spacings, neighbours by index window\n"
              << "integration:  standard, step " << p.settings.step << " units, tables "
              << p.scene.integration.tableSize << "^2 x " << kClipLevels << " lengths\n"
              << "camera:       eye (" << p.scene.camera.eye->x << ", " << p.scene.camera.eye->y
              << ", " << p.scene.camera.eye->z << "), " << p.scene.camera.width << " x "
              << p.scene.camera.height << "\n"
              << "pass budget:  " << loopTripsPerEvaluation(p.mls.support)
              << " loop trips per evaluation\n";
    return 0;
}

int cmdRender(const Args& args) {
    if (!args.scene) fail("vmls render needs a scene file\n", kUsage);
    Prepared p = prepare(*args.scene);
    fs::path out = args.output ? *args.output : fs::path("out") / (p.scene.file.stem().string() + ".exr");

    RenderStats stats;
    double tableMs = 0.0;
    PreintTables tables = buildTables(p, tableMs);
    CameraBasis camera = makeCameraBasis(p.scene.camera);
    Image image;
    if (args.reference) {
        image = renderReference(p.grid, p.mls, tables, p.settings, camera, stats);
    } else {
        GpuContext ctx(args.gpu);
        Renderer renderer(ctx, p.grid, p.mls, tables, p.settings);
        image = renderer.render(camera, stats);
        if (ctx.validation().errors + ctx.validation().warnings > 0)
            fail("the Vulkan validation layer reported ", ctx.validation().errors.load(),
                 " errors and ", ctx.validation().warnings.load(), " warnings");
        if (stats.unfinishedRays > 0)
            fail(stats.unfinishedRays, " rays did not finish within ", stats.passes,
                 " passes; this is a bug, please report it");
    }
    stats.tableMs = tableMs;
    for (size_t i = 0; i < image.pixels.size(); ++i) {
        const vec4& v = image.pixels[i];
        if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z) || !std::isfinite(v.w))
            fail(p.scene.file.string(), ": pixel (", i % image.width, ", ", i / image.width,
                 ") is not finite; this is a bug, please report it");
    }

    fs::path png = fs::path(out).replace_extension(".png");
    fs::path json = fs::path(out).replace_extension(".json");
    writeExr(out, image);
    writePng(png, image);
    JsonObject j;
    j.set("scene", p.scene.file.string());
    j.set("renderer", std::string(args.reference ? "cpu-reference" : "gpu"));
    j.set("width", uint64_t(stats.width));
    j.set("height", uint64_t(stats.height));
    j.set("rays", stats.rays);
    j.set("mls_evaluations", stats.mlsEvaluations);
    j.set("evaluations_per_ray", stats.rays ? double(stats.mlsEvaluations) / double(stats.rays) : 0.0);
    j.set("fallbacks", stats.fallbacks);
    j.set("table_ms", stats.tableMs);
    j.set("render_ms", stats.renderMs);
    j.set("evaluations_per_second",
          stats.renderMs > 0 ? double(stats.mlsEvaluations) / (stats.renderMs * 1e-3) : 0.0);
    j.set("passes", uint64_t(stats.passes));
    j.set("evaluations_per_pass", uint64_t(stats.evaluationsPerPass));
    j.set("unfinished_rays", stats.unfinishedRays);
    j.set("device", stats.device);
    j.write(json);
    std::cout << out.string() << ": " << stats.width << "x" << stats.height << ", "
              << stats.mlsEvaluations << " MLS evaluations, " << stats.fallbacks << " fallbacks, "
              << "tables " << stats.tableMs << " ms, render " << stats.renderMs << " ms on "
              << stats.device << "\n";
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        Args args = parseArgs(argc, argv);
        if (args.command == "render") return cmdRender(args);
        if (args.command == "info") return cmdInfo(args);
        if (args.command == "devices") return cmdDevices();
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
