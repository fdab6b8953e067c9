// vmls mesh box|surface|torus|info|convert: tetrahedral meshes with TetGen, and mesh file
// statistics.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "app/commands.h"
#include "core/error.h"
#include "core/progress.h"
#include "io/scene_file.h"
#include "mesh/cells.h"
#include "mesh/mesh_io.h"
#include "mesh/mesher.h"
#include "reference/reconstruction.h"
#include "scene/grid_loading.h"
#include "volume/regular_grid.h"

namespace fs = std::filesystem;

namespace vmls {
namespace {

constexpr const char* kSubcommands = "box, surface, torus, info, convert";

struct MeshArgs {
    std::vector<std::string> inputs;
    std::optional<fs::path> output;
    MeshingOptions meshing;
    std::string field;
    std::optional<fs::path> scene;
    std::string arrayName;
    double R = 1.0, r = 0.4;
    uint32_t segments = 48;
    bool surfaceOnly = false;
};

size_t count(const std::string& option, const std::string& v) {
    double x = positiveNumber(option, v, true);
    if (x != std::floor(x) || x > 1e9) fail(option, " needs a whole number, got '", v, "'");
    return size_t(x);
}

void printStats(const TetMesh& mesh, double ms) {
    double t0 = nowMs();
    MeshStats s = computeStats(mesh);
    double statsMs = nowMs() - t0;
    std::cout << "file:          " << mesh.file.string() << " (" << mesh.format << ")\n"
              << "points:        " << s.points << "\n";
    if (!mesh.cellCounts.empty())
        std::cout << "cells:         " << describeCells(mesh.cellCounts) << "\n";
    if (s.tets > 0 || mesh.skippedCells > 0)
        std::cout << "tets:          " << s.tets << " (" << mesh.skippedCells
                  << " cells skipped: not linear solids)\n";
    std::cout << "values:        '" << mesh.valueName << "' " << s.minValue << " .. " << s.maxValue
              << "\n"
              << "bbox:          [" << s.box.lo.x << ", " << s.box.lo.y << ", " << s.box.lo.z
              << "] .. [" << s.box.hi.x << ", " << s.box.hi.y << ", " << s.box.hi.z << "]\n";
    if (s.tets > 0)
        std::cout << "tet volume:    min " << s.minVolume << ", mean " << s.meanVolume << ", max "
                  << s.maxVolume << ", total " << s.totalVolume << "\n"
                  << "radius-edge:   min " << s.minRadiusEdge << ", mean " << s.meanRadiusEdge
                  << ", max " << s.maxRadiusEdge << "\n"
                  << "inverted:      " << mesh.invertedFixed << " fixed, " << s.negativeVolume
                  << " left; zero-volume: " << s.zeroVolume << "\n"
                  << "boundary:      " << s.boundaryFaces << " faces\n";
    std::cout << "median NN:     " << s.medianNN << " world units\n";
    if (ms >= 0) std::cout << "time:          " << ms / 1000.0 << " s";
    std::cout << (ms >= 0 ? cat(" (statistics ", statsMs / 1000.0, " s)\n") : std::string());
}

fs::path outputBase(const std::string& sub, const MeshArgs& a) {
    if (!a.output) fail("vmls mesh ", sub, " needs -o OUT (writes OUT.node and OUT.ele)");
    fs::path base = stripMeshExtension(*a.output);
    if (base.has_parent_path()) fs::create_directories(base.parent_path());
    return base;
}

void write(const TetMesh& mesh, const fs::path& base) {
    for (const fs::path& p : writeTetGen(mesh, base))
        std::cout << "wrote:         " << p.string() << "\n";
}

// Writes the mesh made from the start time t0 on, and its statistics.
void finish(TetMesh& mesh, const fs::path& base, double t0) {
    mesh.file = fs::path(base).concat(".ele");
    double ms = nowMs() - t0;
    write(mesh, base);
    printStats(mesh, ms);
}

RegularGrid sceneGrid(const fs::path& scene) {
    Scene sc = loadScene(scene);
    return loadRegularGrid(sc.volume, sc.file);
}

/// Values on a surface mesh: the scene's volume if given, else a named field.
void assignValues(TetMesh& mesh, const MeshArgs& a, const std::string& defaultField) {
    if (a.scene) {
        if (!a.field.empty()) fail("give either --field or --scene, not both");
        RegularGrid g = sceneGrid(*a.scene);
        Box b = g.box();
        for (size_t i = 0; i < mesh.points.size(); ++i)
            mesh.values[i] = trilinearGrid(g, glm::clamp(mesh.points[i], b.lo, b.hi)).value;
        mesh.valueName = "trilinear " + a.scene->filename().string();
        return;
    }
    std::string f = a.field.empty() ? defaultField : a.field;
    applyField(mesh, namedField(f, boundingBox(mesh.points), a.R), f);
}

TetMesh readMeshArgument(const CLI::App& app, const MeshArgs& a) {
    MeshReadOptions o;
    o.arrayName = a.arrayName;
    return readMesh(oneInput(app, a.inputs, "mesh file"), o);
}

int runInfo(const CLI::App& app, const MeshArgs& a) {
    double t0 = nowMs();
    TetMesh mesh = readMeshArgument(app, a);
    printStats(mesh, nowMs() - t0);
    return 0;
}

int runConvert(const CLI::App& app, const MeshArgs& a) {
    double t0 = nowMs();
    TetMesh mesh = readMeshArgument(app, a);
    write(mesh, outputBase("convert", a));
    printStats(mesh, nowMs() - t0);
    return 0;
}

int runBox(const CLI::App& app, const MeshArgs& a) {
    double t0 = nowMs();
    const std::string& scene = oneInput(app, a.inputs, "scene file");
    fs::path base = outputBase("box", a);
    RegularGrid grid = sceneGrid(scene);
    std::cout << "volume:        " << grid.dims.x << " x " << grid.dims.y << " x " << grid.dims.z
              << " from " << scene << "\n";
    TetMesh mesh = meshBox(grid.box(), a.meshing, base, trilinearValue(grid), "trilinear");
    finish(mesh, base, t0);
    return 0;
}

int runSurface(const CLI::App& app, const MeshArgs& a) {
    double t0 = nowMs();
    const std::string& surface = oneInput(app, a.inputs, "surface file");
    fs::path base = outputBase("surface", a);
    TetMesh mesh = meshSurfaceFile(surface, a.meshing);
    assignValues(mesh, a, "radius");
    finish(mesh, base, t0);
    return 0;
}

int runTorus(const CLI::App& app, const MeshArgs& a) {
    double t0 = nowMs();
    if (!a.inputs.empty())
        fail(withUsage("vmls mesh torus takes no input file (only -o OUT)", app));
    fs::path base = outputBase("torus", a);
    Surface s = makeTorus(a.R, a.r, a.segments);
    fs::path off = fs::path(base).concat(".off");
    s.file = off;
    writeOff(s, off);
    std::cout << "wrote:         " << off.string() << " (" << s.points.size() << " vertices, "
              << s.triangles.size() << " triangles)\n";
    if (a.surfaceOnly) return 0;
    TetMesh mesh = meshSurface(s, a.meshing);
    assignValues(mesh, a, "torus");
    finish(mesh, base, t0);
    const double pi = std::numbers::pi;
    std::cout << "torus volume:  2 pi^2 R r^2 = " << 2.0 * pi * pi * a.R * a.r * a.r << "\n";
    return 0;
}

void addOutput(CLI::App& app, MeshArgs& a) {
    addValue(app, "-o,--output", "a value", "OUT", "writes OUT.node and OUT.ele",
             [&a](const std::string& v) { a.output = v; });
}

void addArray(CLI::App& app, MeshArgs& a) {
    addText(app, "--array", "a value", "NAME", "the VTK point array of the values", a.arrayName);
}

// TetGen's options: the size of the tets, their quality and seed points.
void addMeshing(CLI::App& app, MeshArgs& a) {
    MeshingOptions& m = a.meshing;
    addValue(app, "--tets", "a value", "N", "about N tets (derives --max-volume)",
             [&m](const std::string& v) { m.targetTets = count("--tets", v); });
    addValue(app, "--max-volume", "a value", "V", "the largest tet volume",
             [&m](const std::string& v) { m.maxVolume = positiveNumber("--max-volume", v); });
    addValue(app, "--quality", "a value", "Q",
             "the radius-edge bound (default 1.414; 0 turns refinement off)",
             [&m](const std::string& v) { m.quality = positiveNumber("--quality", v, true); });
    addValue(app, "--points", "a value", "N", "seeds N random interior points",
             [&m](const std::string& v) { m.seedPoints = count("--points", v); });
    addValue(app, "--seed", "a value", "S", "the random seed of --points",
             [&m](const std::string& v) { m.seed = count("--seed", v); });
}

// The values of a meshed surface: a named field or a scene's volume.
void addValues(CLI::App& app, MeshArgs& a) {
    addText(app, "--field", "a value", "x|y|z|radius|torus", "the field the values are of",
            a.field);
    addValue(app, "--R", "a value", "R", "the torus' major radius (default 1; field torus too)",
             [&a](const std::string& v) { a.R = positiveNumber("--R", v); });
    addValue(app, "--scene", "a value", "SCENE", "the values from the trilinear samples of "
             "SCENE's volume", [&a](const std::string& v) { a.scene = v; });
}

void addTorus(CLI::App& app, MeshArgs& a) {
    addValue(app, "--r", "a value", "r", "the torus' minor radius (default 0.4)",
             [&a](const std::string& v) { a.r = positiveNumber("--r", v); });
    addValue(app, "--segments", "a value", "N", "segments around each circle (default 48)",
             [&a](const std::string& v) { a.segments = uint32_t(count("--segments", v)); });
    app.add_flag("--surface-only", a.surfaceOnly, "writes only the surface OUT.off");
}

/// A mesh subcommand and what runs it.
struct MeshCommand {
    CLI::App* app;
    int (*run)(const CLI::App&, const MeshArgs&);
};

std::vector<MeshCommand> addMeshCommands(CLI::App& mesh, MeshArgs& a) {
    CLI::App* box = mesh.add_subcommand("box", "tetrahedralizes the box of a scene's volume");
    setUsage(*box, "vmls mesh box SCENE -o OUT [--tets N | --max-volume V] [--quality Q]\n"
                   "              [--points N] [--seed S]");
    box->footer(
        "Tetrahedralizes the box of SCENE's volume with TetGen (radius-edge bound Q, default\n"
        "1.414; --quality 0 turns refinement off; --tets derives V for about N tets), optionally\n"
        "seeded with N random interior points, samples the volume trilinearly at the vertices and\n"
        "writes OUT.node / OUT.ele (the value is the node attribute).");
    addInputs(*box, "SCENE", "the scene file (TOML)", a.inputs);
    CLI::App* surface = mesh.add_subcommand("surface", "tetrahedralizes a closed surface");
    setUsage(*surface,
             "vmls mesh surface SURF.off|.stl|.poly -o OUT [--tets N | --max-volume V]\n"
             "                  [--quality Q]\n"
             "                  [--field x|y|z|radius|torus [--R R] | --scene SCENE]");
    surface->footer(
        "Tetrahedralizes the inside of a closed surface; values from a named field (default\n"
        "radius) or the trilinear samples of SCENE's volume.");
    addInputs(*surface, "SURF", "the surface (.off, .stl or .poly)", a.inputs);
    CLI::App* torus = mesh.add_subcommand("torus", "writes a torus surface and its tet mesh");
    setUsage(*torus, "vmls mesh torus -o OUT [--R 1] [--r 0.4] [--segments 48] [--surface-only]\n"
                     "                [...as surface]");
    torus->footer(
        "Writes a closed torus surface OUT.off (a nonconvex domain with a tunnel) and, unless\n"
        "--surface-only, its tet mesh OUT.node / OUT.ele (default field: torus = distance to the\n"
        "core).");
    // Hidden: a word is refused by runTorus, in its own sentence.
    addInputs(*torus, "INPUT", "", a.inputs);
    torus->get_option("INPUT")->group("");
    for (CLI::App* app : {box, surface, torus}) {
        addOutput(*app, a);
        addMeshing(*app, a);
    }
    for (CLI::App* app : {surface, torus}) addValues(*app, a);
    addTorus(*torus, a);
    CLI::App* info = mesh.add_subcommand("info", "prints the statistics of a mesh file");
    setUsage(*info, "vmls mesh info FILE [--array NAME]");
    info->footer("Statistics of a .vtk, .node/.ele or .xyzf/.txt file (NAME picks a VTK point "
                 "array).");
    addInputs(*info, "FILE", "the mesh file", a.inputs);
    addArray(*info, a);
    CLI::App* convert = mesh.add_subcommand("convert", "writes a mesh file as TetGen's");
    setUsage(*convert, "vmls mesh convert FILE -o OUT [--array NAME]");
    convert->footer("Reads any mesh format and writes OUT.node (/ OUT.ele).");
    addInputs(*convert, "FILE", "the mesh file", a.inputs);
    addOutput(*convert, a);
    addArray(*convert, a);
    return {{box, runBox}, {surface, runSurface}, {torus, runTorus}, {info, runInfo},
            {convert, runConvert}};
}

int runMesh(const CLI::App& mesh, const std::vector<MeshCommand>& commands, const MeshArgs& a) {
    for (const MeshCommand& c : commands) {
        if (!c.app->parsed()) continue;
        rejectUnknown(*c.app, " for vmls mesh");
        return c.run(*c.app, a);
    }
    const std::vector<std::string> unknown = mesh.remaining();
    if (unknown.empty())
        fail(withUsage(cat("vmls mesh needs a subcommand (", kSubcommands, ")"), mesh));
    fail(withUsage(cat("unknown mesh subcommand '", unknown.front(), "'"), mesh));
}

}  // namespace

Command addMeshCommand(CLI::App& vmls) {
    auto args = std::make_shared<MeshArgs>();
    args->meshing.verbose = true;
    CLI::App* mesh = vmls.add_subcommand("mesh", "makes tetrahedral meshes, reports on mesh files");
    setUsage(*mesh, "vmls mesh box|surface|torus|info|convert ...");
    mesh->footer("Tetrahedral meshes with TetGen, and mesh file statistics ('vmls mesh SUBCOMMAND "
                 "--help' prints its options).");
    mesh->require_subcommand(0, 1);
    auto commands = std::make_shared<std::vector<MeshCommand>>(addMeshCommands(*mesh, *args));
    return {mesh, [mesh, commands, args] { return runMesh(*mesh, *commands, *args); }};
}

}  // namespace vmls
