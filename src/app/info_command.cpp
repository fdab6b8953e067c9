// vmls info: what a scene resolves to (volume, units, supports, octree, hull, camera, tables),
// without rendering.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "app/commands.h"
#include "core/error.h"
#include "io/scene_file.h"
#include "mesh/cells.h"
#include "reference/reconstruction.h"
#include "scene/auto_scheme.h"
#include "scene/prepared_scene.h"
#include "scene/stability_warnings.h"
#include "scene/tables.h"

namespace vmls {
namespace {

struct InfoArgs {
    std::vector<std::string> inputs;
    std::vector<std::string> overrides;
    bool truth = false;
};

std::string describeIntegration(const Prepared& p) {
    const IntegrationParams& s = p.scene.integration;
    if (s.scheme == Scheme::Auto)
        return cat("auto, target RMSE ", s.targetRmse, " (a ", kAutoPilotSize,
                   "-pixel pilot chooses the scheme and its lengths when rendering)");
    std::vector<double> lengths = tableLengths(s);
    std::string tables = cat("tables ", s.tableSize, "^2 x ", lengths.size(), " lengths ",
                             lengths.front(), " .. ", lengths.back(), ", quadrature step ",
                             tableQuadratureStep(s, lengths));
    if (s.scheme == Scheme::Adaptive)
        return cat("adaptive, l_min ", s.lMin, ", l_max ", s.lMax, ", epsilon ", s.epsilon,
                   ", extrema test ", s.extrema ? "on" : "off", ", ", toString(s.subdivision),
                   " subdivision, ", tables);
    return cat(toString(s.scheme), ", step ", s.standardStep(), " units, ", tables);
}

void printOctree(std::ostream& out, const OctreeStats& o) {
    out << "octree:       depth " << o.depth << ", " << o.nodes << " nodes, " << o.leaves
        << " leaves, leaf list mean " << o.meanLeafList << " max " << o.maxLeafList << ", "
        << o.referencesPerSample << " references per sample, " << o.bytes << " bytes, built in "
        << o.buildMs << " ms\n";
}

// A regular grid, rendered directly or (fromGrid) its samples searched by the octree.
void printGrid(std::ostream& out, const Prepared& p) {
    const RegularGrid& g = p.grid;
    out << "volume:       " << g.dims.x << " x " << g.dims.y << " x " << g.dims.z
        << " regular grid, values " << g.minValue << " .. " << g.maxValue;
    if (!p.irregular) {
        Box box = g.box();
        out << "\n"
            << "box:          [" << box.lo.x << ", " << box.lo.y << ", " << box.lo.z << "] .. ["
            << box.hi.x << ", " << box.hi.y << ", " << box.hi.z << "]\n"
            << "length unit:  " << g.unit() << " world units (smallest spacing)\n";
        return;
    }
    const IrregularVolume& v = *p.irregular;
    out << "; its samples searched by the redundant octree\n"
        << "length unit:  " << g.unit() << " world units (smallest spacing)\n"
        << "supports:     balls of " << v.supports.meanRadius << " world units ("
        << p.scene.reconstruction.support << " x the smallest spacing)\n";
    printOctree(out, v.octree.stats);
}

void printSupports(std::ostream& out, const IrregularVolume& v, const ReconstructionParams& rec) {
    const double c = rec.meshSupport();
    if (v.points.ellipsoidal())
        out << "supports:     ellipsoids from the one-ring covariance, scaled to " << c << " x the "
            << rec.neighbours << "th nearest sample in their metric: "
            << "semi-axes mean " << v.supports.meanRadius << " (longest) / "
            << v.supports.meanMinorAxis << " (shortest) world units, aspect mean "
            << v.supports.meanAspect << " max " << v.supports.maxAspect << " ("
            << v.supports.aspectClamped << " limited to " << rec.anisotropyLimit << ")\n";
    else
        out << "supports:     balls, h_i = " << c << " x distance to the " << rec.neighbours
            << "th nearest sample: " << v.supports.minRadius << " .. " << v.supports.maxRadius
            << ", mean " << v.supports.meanRadius << " world units\n";
}

// A mesh, scattered points or a curvilinear grid: samples, supports, octree and hull.
void printIrregular(std::ostream& out, const Prepared& p) {
    const IrregularVolume& v = *p.irregular;
    out << "volume:       " << v.mesh.file.string() << " (" << v.mesh.format << "): "
        << v.points.size() << " " << (v.mesh.scattered() ? "scattered points" : "vertices") << ", "
        << v.mesh.tets.size() << " tets, values '" << v.mesh.valueName << "' " << p.grid.minValue
        << " .. " << p.grid.maxValue << "\n";
    if (!v.mesh.cellCounts.empty())
        out << "cells:        " << describeCells(v.mesh.cellCounts) << "\n";
    if (v.curvilinear) {
        const auto& c = *v.curvilinear;
        out << "curvilinear:  " << c.dims.x << " x " << c.dims.y << " x " << c.dims.z
            << " grid, solution " << p.scene.volume.solution.string() << " (Mach " << c.mach
            << ", Re " << c.reynolds << "); " << c.cells << " cells as 5 tets each, "
            << c.weldedPoints << " coincident points welded, " << c.droppedTets
            << " degenerate tets dropped, " << c.blankedPoints << " points blanked"
            << (c.blocks > 1 ? cat("; ", c.blocks, " blocks (the first's dims above), ",
                                   c.duplicateCells, " cells shared by two blocks left out")
                             : std::string())
            << (c.foldedCells > 0 ? cat("; ", c.foldedCells, " folded cells left out")
                                  : std::string())
            << "\n";
    }
    out << "box:          [" << v.box.lo.x << ", " << v.box.lo.y << ", " << v.box.lo.z << "] .. ["
        << v.box.hi.x << ", " << v.box.hi.y << ", " << v.box.hi.z << "]\n"
        << "length unit:  " << v.points.unit
        << " world units (median nearest-neighbour distance)\n";
    printSupports(out, v, p.scene.reconstruction);
    printOctree(out, v.octree.stats);
    if (v.hull)
        out << "hull:         " << v.boundaryFaces << " boundary faces, BVH of "
            << v.hull->nodes().size() << " nodes, " << v.hull->gpuData().bytes()
            << " bytes, built in " << v.hullMs << " ms\n";
    else if (v.hullIsBox)
        out << "hull:         the box (" << v.boundaryFaces << " boundary faces, all on its faces): "
            << "rays integrate over the box, without a hull pass\n";
    else
        out << "hull:         none (scattered points): rays integrate over the box\n";
}

std::string describeLighting(const LightingParams& lighting) {
    if (!lighting.enabled) return "off";
    return cat("Blinn-Phong, ambient ", lighting.ambient, ", diffuse ", lighting.diffuse,
               ", specular ", lighting.specular, ", shininess ", lighting.shininess,
               lighting.headlight ? ", headlight" : "", ", ", lighting.lights.size(),
               " directional lights");
}

// The text of vmls info, printed here and nowhere else: one "name:  value" line per property.
void printInfo(std::ostream& out, const Prepared& p) {
    const ReconstructionParams& mls = p.scene.reconstruction;
    out << "scene:        " << p.scene.file.string() << "\n";
    if (p.irregular && !p.irregular->fromGrid)
        printIrregular(out, p);
    else
        printGrid(out, p);
    out << "tf range:     " << p.range.x << " .. " << p.range.y << "\n"
        << "reconstruct:  " << describe(mls, p.irregular && !p.irregular->fromGrid)
        << (mls.method != Method::Mls ? ""
            : p.irregular             ? ", neighbours by the redundant octree"
                                      : ", neighbours by index window")
        << "\n"
        << "lighting:     " << describeLighting(p.scene.lighting) << "\n"
        << "integration:  " << describeIntegration(p) << "\n"
        << "camera:       eye (" << p.scene.camera.eye->x << ", " << p.scene.camera.eye->y << ", "
        << p.scene.camera.eye->z << "), " << p.scene.camera.width << " x "
        << p.scene.camera.height << "\n"
        << "pass budget:  "
        << (p.irregular ? loopTripsPerEvaluation(mls, p.irregular->octree)
                        : loopTripsPerEvaluation(mls))
        << " loop trips per evaluation\n"
        << "settings:     every key as the scene resolves it (scenes/README.md documents them)\n"
        << sceneSettingsText(p.scene);
}

/// A scene file (.toml), or a data file as a scene of it alone with every other key at its
/// default: what vmls sees in the file.
Prepared prepareInput(const std::filesystem::path& input, const InfoArgs& args) {
    std::string ext = input.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    if (ext == ".toml") return prepare(input, args.overrides, args.truth);
    std::error_code ec;
    if (!std::filesystem::is_regular_file(input, ec))
        fail("vmls info: cannot open ", input.string(), " (no such file)");
    std::string quoted;  // a TOML basic string
    for (char c : std::filesystem::absolute(input).string()) {
        if (c == '"' || c == '\\') quoted += '\\';
        quoted += c;
    }
    return prepareScene(parseScene(cat("[volume]\nfile = \"", quoted, "\"\n"), input,
                                   args.overrides),
                        args.truth);
}

int runInfo(const CLI::App& app, const InfoArgs& args) {
    rejectUnknown(app);
    Prepared p = prepareInput(oneInput(app, args.inputs, "scene or data file"), args);
    for (const std::string& w : stabilityWarnings(p)) std::cerr << "vmls: warning: " << w << "\n";
    printInfo(std::cout, p);
    return 0;
}

}  // namespace

Command addInfoCommand(CLI::App& vmls) {
    auto args = std::make_shared<InfoArgs>();
    CLI::App* app = vmls.add_subcommand("info", "prints what a scene resolves to");
    setUsage(*app, "vmls info SCENE|FILE [--set TABLE.KEY=VALUE ...] [--truth]");
    app->footer(
        "Prints what SCENE resolves to (volume, units, camera, tables), without rendering. Given "
        "a data file (.vtk, .vti, .vtu, .nrrd, ...) instead, prints what vmls sees in it, as a "
        "scene of that file alone renders it.");
    addInputs(*app, "SCENE", "the scene file (TOML) or a data file", args->inputs);
    addOverrides(*app, args->overrides);
    app->add_flag("--truth", args->truth, "describes the scene as vmls render --truth renders it");
    return {app, [app, args] { return runInfo(*app, *args); }};
}

}  // namespace vmls
