#include "app/mesh_command.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/progress.h"
#include "io/scene_file.h"
#include "mesh/mesh_io.h"
#include "mesh/mesher.h"
#include "reference/reconstruction.h"
#include "scene/grid_loading.h"
#include "volume/regular_grid.h"

namespace fs = std::filesystem;

namespace vmls {

const char* const kMeshUsage = R"(  vmls mesh box SCENE -o OUT [--tets N | --max-volume V] [--quality Q]
              [--points N] [--seed S]
      Tetrahedralizes the box of SCENE's volume with TetGen (radius-edge bound Q, default 1.414;
      --quality 0 turns refinement off; --tets derives V for about N tets), optionally seeded with
      N random interior points, samples the volume trilinearly at the vertices and writes
      OUT.node / OUT.ele (the value is the node attribute).
  vmls mesh surface SURF.off|.stl|.poly -o OUT [--tets N | --max-volume V] [--quality Q]
              [--field x|y|z|radius|torus [--R R] | --scene SCENE]
      Tetrahedralizes the inside of a closed surface; values from a named field (default radius)
      or the trilinear samples of SCENE's volume.
  vmls mesh torus -o OUT [--R 1] [--r 0.4] [--segments 48] [--surface-only] [...as surface]
      Writes a closed torus surface OUT.off (a nonconvex domain with a tunnel) and, unless
      --surface-only, its tet mesh OUT.node / OUT.ele (default field: torus = distance to the core).
  vmls mesh info FILE [--array NAME]
      Statistics of a .vtk, .node/.ele or .xyzf/.txt file (NAME picks a VTK point array).
  vmls mesh convert FILE -o OUT [--array NAME]
      Reads any mesh format and writes OUT.node (/ OUT.ele).
)";

namespace {

struct MeshArgs {
    std::string sub;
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

double positiveNumber(const std::string& option, const std::string& v, bool allowZero = false) {
    char* end = nullptr;
    double x = std::strtod(v.c_str(), &end);
    if (v.empty() || *end != '\0' || !std::isfinite(x) || x < 0.0 || (!allowZero && x == 0.0))
        fail(option, " needs a ", allowZero ? "non-negative" : "positive", " number, got '", v,
             "'");
    return x;
}

size_t count(const std::string& option, const std::string& v) {
    double x = positiveNumber(option, v, true);
    if (x != std::floor(x) || x > 1e9) fail(option, " needs a whole number, got '", v, "'");
    return size_t(x);
}

MeshArgs parse(int argc, char** argv) {
    MeshArgs a;
    if (argc < 3) fail("vmls mesh needs a subcommand (box, surface, torus, info, convert)\n",
                       kMeshUsage);
    a.sub = argv[2];
    for (int i = 3; i < argc; ++i) {
        std::string s = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc) fail("option ", s, " needs a value");
            return argv[++i];
        };
        if (s == "-o" || s == "--output")
            a.output = value();
        else if (s == "--max-volume")
            a.meshing.maxVolume = positiveNumber(s, value());
        else if (s == "--tets")
            a.meshing.targetTets = count(s, value());
        else if (s == "--quality")
            a.meshing.quality = positiveNumber(s, value(), true);
        else if (s == "--points")
            a.meshing.seedPoints = count(s, value());
        else if (s == "--seed")
            a.meshing.seed = count(s, value());
        else if (s == "--field")
            a.field = value();
        else if (s == "--scene")
            a.scene = value();
        else if (s == "--array")
            a.arrayName = value();
        else if (s == "--R")
            a.R = positiveNumber(s, value());
        else if (s == "--r")
            a.r = positiveNumber(s, value());
        else if (s == "--segments")
            a.segments = uint32_t(count(s, value()));
        else if (s == "--surface-only")
            a.surfaceOnly = true;
        else if (!s.empty() && s[0] == '-')
            fail("unknown option '", s, "' for vmls mesh\n", kMeshUsage);
        else
            a.inputs.push_back(s);
    }
    a.meshing.verbose = true;
    return a;
}

void printStats(const TetMesh& mesh, double ms) {
    double t0 = nowMs();
    MeshStats s = computeStats(mesh);
    double statsMs = nowMs() - t0;
    std::cout << "file:          " << mesh.file.string() << " (" << mesh.format << ")\n"
              << "points:        " << s.points << "\n";
    if (s.tets > 0 || mesh.skippedCells > 0)
        std::cout << "tets:          " << s.tets << " (" << mesh.skippedCells
                  << " non-tet cells skipped)\n";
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

fs::path outputBase(const MeshArgs& a) {
    if (!a.output) fail("vmls mesh ", a.sub, " needs -o OUT (writes OUT.node and OUT.ele)");
    fs::path base = stripMeshExtension(*a.output);
    if (base.has_parent_path()) fs::create_directories(base.parent_path());
    return base;
}

void write(const TetMesh& mesh, const fs::path& base) {
    for (const fs::path& p : writeTetGen(mesh, base))
        std::cout << "wrote:         " << p.string() << "\n";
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

}  // namespace

int runMeshCommand(int argc, char** argv) {
    MeshArgs a = parse(argc, argv);
    double t0 = nowMs();
    if (a.sub == "info") {
        if (a.inputs.size() != 1) fail("vmls mesh info needs exactly one mesh file");
        MeshReadOptions o;
        o.arrayName = a.arrayName;
        TetMesh mesh = readMesh(a.inputs[0], o);
        printStats(mesh, nowMs() - t0);
        return 0;
    }
    if (a.sub == "convert") {
        if (a.inputs.size() != 1) fail("vmls mesh convert needs exactly one mesh file");
        MeshReadOptions o;
        o.arrayName = a.arrayName;
        TetMesh mesh = readMesh(a.inputs[0], o);
        write(mesh, outputBase(a));
        printStats(mesh, nowMs() - t0);
        return 0;
    }
    if (a.sub == "box") {
        if (a.inputs.size() != 1) fail("vmls mesh box needs exactly one scene file");
        fs::path base = outputBase(a);
        RegularGrid grid = sceneGrid(a.inputs[0]);
        std::cout << "volume:        " << grid.dims.x << " x " << grid.dims.y << " x "
                  << grid.dims.z
                  << " from " << a.inputs[0] << "\n";
        TetMesh mesh = meshBox(grid.box(), a.meshing, base, trilinearValue(grid), "trilinear");
        mesh.file = fs::path(base).concat(".ele");
        double ms = nowMs() - t0;
        write(mesh, base);
        printStats(mesh, ms);
        return 0;
    }
    if (a.sub == "surface") {
        if (a.inputs.size() != 1) fail("vmls mesh surface needs exactly one surface file");
        fs::path base = outputBase(a);
        TetMesh mesh = meshSurfaceFile(a.inputs[0], a.meshing);
        assignValues(mesh, a, "radius");
        mesh.file = fs::path(base).concat(".ele");
        double ms = nowMs() - t0;
        write(mesh, base);
        printStats(mesh, ms);
        return 0;
    }
    if (a.sub == "torus") {
        if (!a.inputs.empty()) fail("vmls mesh torus takes no input file (only -o OUT)");
        fs::path base = outputBase(a);
        Surface s = makeTorus(a.R, a.r, a.segments);
        fs::path off = fs::path(base).concat(".off");
        s.file = off;
        writeOff(s, off);
        std::cout << "wrote:         " << off.string() << " (" << s.points.size() << " vertices, "
                  << s.triangles.size() << " triangles)\n";
        if (a.surfaceOnly) return 0;
        TetMesh mesh = meshSurface(s, a.meshing);
        assignValues(mesh, a, "torus");
        mesh.file = fs::path(base).concat(".ele");
        double ms = nowMs() - t0;
        write(mesh, base);
        printStats(mesh, ms);
        const double pi = std::numbers::pi;
        std::cout << "torus volume:  2 pi^2 R r^2 = " << 2.0 * pi * pi * a.R * a.r * a.r << "\n";
        return 0;
    }
    fail("unknown mesh subcommand '", a.sub, "'\n", kMeshUsage);
}

}  // namespace vmls
