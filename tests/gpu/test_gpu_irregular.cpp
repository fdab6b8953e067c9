// Irregular data end to end: the redundant octree on three real meshes (the Utah torso, a bucky
// ball tetrahedralized by TetGen, a nonconvex torus), MLS reproducing a linear field on the torso
// mesh, and GPU renders of meshes against the CPU reference over the same hull spans.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>

#include "io/scene_file.h"
#include "reference/reconstruction.h"
#include "scene/grid_loading.h"
#include "scene/prepared_scene.h"
#include "scene/tables.h"
#include "support/error_measure.h"
#include "support/test_grids.h"
#include "gpu_fixture.h"
#include "io/image_compare.h"
#include "mesh/mesh_io.h"
#include "mesh/mesher.h"
#include "reference/tet_linear.h"
#include "reference/mls_reference.h"
#include "reference/reference_renderer.h"
#include "render/hull_gpu.h"
#include "render/renderer.h"

using namespace vmls;
using vmls::testing::GpuTest;
using vmls::testing::randomPoints;
using vmls::testing::relativeError;
using vmls::testing::WorstError;

namespace {

const std::filesystem::path kSource = VMLS_SOURCE_DIR;
const std::filesystem::path kTorso =
    kSource / "../shared/data/utah_torso_tet/utahtorso_lowres_voltage_tets.vtk";

TetMesh torsoMesh() {
    MeshReadOptions o;
    o.arrayName = "voltage";
    return readMesh(kTorso, o);
}

TetMesh buckyMesh(size_t tets) {
    Scene scene = loadScene(kSource / "scenes/bucky.toml");
    RegularGrid grid = loadRegularGrid(scene.volume, scene.file);
    MeshingOptions o;
    o.targetTets = tets;
    return meshBox(grid.box(), o, scene.file, trilinearValue(grid), "trilinear");
}

TetMesh torusMesh(size_t tets) {
    MeshingOptions o;
    o.targetTets = tets;
    TetMesh m = meshSurface(makeTorus(1.0, 0.4, 40), o);
    for (size_t i = 0; i < m.points.size(); ++i) m.values[i] = m.points[i].z + 0.5 * m.points[i].x;
    return m;
}

PointSet samplesOf(const TetMesh& mesh) {
    PointSet p;
    p.positions = mesh.points;
    for (double v : mesh.values) p.values.push_back(float(v));
    assignSupports(p, kMeshSupport, 12);
    return p;
}

/// A scene of `mesh`, written as TetGen files NAME.node/.ele beside NAME.toml in the temporary
/// directory `dir`: the camera and transfer sections of `sections`, integrated by the standard
/// scheme at step 0.5.
Prepared prepareMeshScene(const std::string& dir, const std::string& name, const TetMesh& mesh,
                          const std::string& sections) {
    const std::filesystem::path d = std::filesystem::temp_directory_path() / dir;
    std::filesystem::create_directories(d);
    writeTetGen(mesh, d / name);
    const std::filesystem::path scenePath = d / (name + ".toml");
    {
        std::ofstream f(scenePath);
        f << sections << "[volume]\nsource = \"mesh\"\nfile = \"" << name << ".node\"\n"
          << "[integration]\nscheme = \"standard\"\nstep = 0.5\n";
    }
    return prepare(scenePath, {}, false);
}

/// A prepared scene rendered on the GPU and by the CPU reference with the same tables.
struct RenderPair {
    Rendering gpu, cpu;
    ImageDiff diff;
};
RenderPair renderBoth(const GpuContext& ctx, const Prepared& p) {
    double ms = 0.0;
    PreintTables tables = buildTables(p, ms);
    CameraBasis camera = makeCameraBasis(p.scene.camera);
    SceneRenderer renderer(ctx, p.renderInputs(), tables);
    RenderPair r{renderer.render(camera), renderReference(p.field(), tables, p.settings(), camera), {}};
    r.diff = compareImages(r.gpu.image, r.cpu.image);
    return r;
}

}  // namespace

class GpuIrregular : public GpuTest {};

TEST_F(GpuIrregular, OctreeQueriesEqualBruteForceOnThreeMeshes) {
    struct Case {
        const char* name;
        TetMesh mesh;
    };
    std::vector<Case> cases;
    cases.push_back({"Utah torso", torsoMesh()});
    cases.push_back({"bucky ball, TetGen", buckyMesh(100000)});
    cases.push_back({"torus, TetGen", torusMesh(30000)});
    for (const Case& c : cases) {
        PointSet p = samplesOf(c.mesh);
        RedundantOctree tree = RedundantOctree::build(p);
        std::vector<dvec3> queries = randomPoints(p.box(), 10000, 31);
        std::vector<std::vector<uint32_t>> gpu = probeOctree(ctx(), p, tree, queries);
        size_t cpuWrong = 0, gpuWrong = 0, ties = 0, neighbours = 0, candidates = 0;
        for (size_t q = 0; q < queries.size(); ++q) {
            std::vector<uint32_t> expected, ambiguous, cpu;
            for (uint32_t i = 0; i < p.size(); ++i) {
                const dvec3 d = p.positions[i] - queries[q];
                const double r2 = glm::dot(d, d), h2 = p.radii[i] * p.radii[i];
                if (r2 < h2) expected.push_back(i);
                if (std::abs(r2 - h2) < 1e-5 * h2) ambiguous.push_back(i);
            }
            tree.forEachCandidate(queries[q], [&](uint32_t i) {
                const dvec3 d = p.positions[i] - queries[q];
                if (glm::dot(d, d) < p.radii[i] * p.radii[i]) cpu.push_back(i);
                ++candidates;
            });
            std::sort(cpu.begin(), cpu.end());
            cpuWrong += cpu != expected;
            // GPU (float): exact except for samples within float rounding of their radius.
            std::vector<uint32_t> g = gpu[q], gClean, eClean;
            std::sort(g.begin(), g.end());
            std::set_difference(g.begin(), g.end(), ambiguous.begin(), ambiguous.end(),
                                std::back_inserter(gClean));
            std::set_difference(expected.begin(), expected.end(), ambiguous.begin(),
                                ambiguous.end(), std::back_inserter(eClean));
            gpuWrong += gClean != eClean;
            ties += !ambiguous.empty();
            neighbours += expected.size();
        }
        const OctreeStats& s = tree.stats;
        const double meanNeighbours = double(neighbours) / double(queries.size());
        const double meanCandidates = double(candidates) / double(queries.size());
        std::printf("%s: %zu samples, 10000 queries: CPU %zu and GPU %zu differ from brute force "
                    "(%zu with a radius tie); mean %.1f neighbours of %.1f candidates visited; "
                    "octree depth %u, %u leaves, leaf list mean %.1f max %u, %u^3 sub-cells, "
                    "%.1f refs/sample, %.2f MB, %.0f ms\n",
                    c.name, p.size(), cpuWrong, gpuWrong, ties, meanNeighbours, meanCandidates,
                    s.depth, s.leaves, s.meanLeafList, s.maxLeafList, tree.subcells,
                    s.referencesPerSample, double(s.bytes) / 1e6, s.buildMs);
        EXPECT_EQ(cpuWrong, 0u) << c.name;
        EXPECT_EQ(gpuWrong, 0u) << c.name;
        // The sub-cell masks keep the candidates close to the neighbours (whole leaf lists are
        // 2.1-2.8x of them on these meshes).
        EXPECT_TRUE(meanCandidates <= 1.8 * meanNeighbours) << c.name << ": " << meanCandidates;
    }
}

TEST_F(GpuIrregular, LinearMlsOnTheTorsoMeshReproducesLinearFields) {
    TetMesh mesh = torsoMesh();
    const dvec3 a(0.5, -0.25, 0.125);
    const double b = 20.0;
    for (size_t i = 0; i < mesh.points.size(); ++i) mesh.values[i] = b + glm::dot(a, mesh.points[i]);
    PointSet p = samplesOf(mesh);
    RedundantOctree tree = RedundantOctree::build(p);
    std::vector<dvec3> queries = pointsInTets(mesh, 5000, 3);
    ReconstructionParams params;
    auto gpu = probeMlsPoints(ctx(), p, tree, params, queries);
    WorstError cpuWorst, gpuWorst, gpuGrad;
    size_t fallbacks = 0;
    for (size_t i = 0; i < queries.size(); ++i) {
        FieldSample s = mlsPoints(p, tree, params, queries[i]);
        if (s.fallback) {
            ++fallbacks;
            continue;
        }
        const double truth = b + glm::dot(a, queries[i]);
        cpuWorst.add(relativeError(s.value, truth, 1.0));
        gpuWorst.add(relativeError(gpu[i].valueGradient.x, truth, 1.0));
        dvec3 g(gpu[i].valueGradient.y, gpu[i].valueGradient.z, gpu[i].valueGradient.w);
        gpuGrad.add(relativeError(g, a));
    }
    std::printf("torso mesh, linear field, 5000 points in tets: CPU max rel error %.3g, GPU %.3g "
                "(gradient %.3g), %zu fallbacks\n", cpuWorst.value(), gpuWorst.value(),
                gpuGrad.value(), fallbacks);
    EXPECT_LE(cpuWorst.value(), 1e-6);  // float samples
    EXPECT_LE(gpuWorst.value(), 3e-5);  // float; 2e-5 at the default c = 1.4 (1e-5 at 1.2)
    EXPECT_LE(gpuGrad.value(), 1e-3);
    EXPECT_LE(fallbacks, queries.size() / 20);
}

TEST_F(GpuIrregular, TorsoRenderMatchesCpuReference) {
    const struct {
        const char* scheme;
        const char* method;
        const char* subdivision;
    } cases[] = {{"adaptive", "mls", "bisection"},
                 {"adaptive", "mls", "predicted"},
                 {"standard", "mls", "bisection"},
                 {"adaptive", "tet_linear", "bisection"}};
    for (auto [scheme, method, subdivision] : cases) {
        Prepared p = prepare(kSource / "scenes/torso.toml",
                             {"camera.width=64", "camera.height=64",
                              std::string("integration.scheme=") + scheme, "integration.step=1.0",
                              std::string("reconstruction.method=") + method,
                              std::string("integration.subdivision=") + subdivision},
                             false);
        const auto [gpu, cpu, d] = renderBoth(ctx(), p);
        std::printf("torso 64x64, %s (%s), %s: GPU vs CPU RMSE %.3g (max %.3g), evaluations %llu "
                    "vs %llu\n", scheme, subdivision, method, d.rmse, d.maxAbs, (unsigned long long)gpu.stats.mlsEvaluations,
                    (unsigned long long)cpu.stats.mlsEvaluations);
        EXPECT_LE(d.rmse, 1e-3);
        EXPECT_GT(cpu.stats.mlsEvaluations, 4096u);
        EXPECT_EQ(gpu.stats.unfinishedRays, 0u);
    }
}

// The torus mesh's hull: GPU spans equal the CPU's for every ray of a 128 x 128 image; rays
// through the hole get two spans; the render over those spans matches the CPU reference.
TEST_F(GpuIrregular, NonconvexTorusMesh) {
    Prepared p = prepareMeshScene("vmls_torus_test", "torus", torusMesh(20000),
                                  "[camera]\neye = [0.0, -3.4, 0.9]\ntarget = [0.0, 0.0, 0.0]\n"
                                  "fov = 40\nwidth = 128\nheight = 128\n"
                                  "[transfer]\npoints = [[-1.0, 0.2, 0.4, 1.0, 0.3], "
                                  "[1.0, 1.0, 0.5, 0.2, 0.3]]\n");
    ASSERT_TRUE(p.irregular && p.irregular->hull);
    CameraBasis camera = makeCameraBasis(p.scene.camera);
    HullGpu hullGpu(ctx(), *p.irregular->hull);
    HullGpuResult hull = hullGpu.intervals(camera);
    size_t mismatches = 0, two = 0;
    for (uint32_t j = 0; j < camera.height; ++j)
        for (uint32_t i = 0; i < camera.width; ++i) {
            std::vector<dvec2> cpu = p.irregular->spans(camera.eye, camera.rayDirection(i, j));
            const shared::HullRayIntervals& g = hull.rays[size_t(j) * camera.width + i];
            bool same = g.info.x == cpu.size();
            for (size_t k = 0; same && k < cpu.size(); ++k)
                same = std::abs(g.intervals[k].x - cpu[k].x) <= 1e-4 * cpu[k].x &&
                       std::abs(g.intervals[k].y - cpu[k].y) <= 1e-4 * cpu[k].y;
            mismatches += !same;
            two += cpu.size() == 2;
        }
    // Rays through the hole in the torus' plane cross the tube twice: two spans.
    size_t throughHole = 0;
    for (int k = 0; k < 16; ++k) {
        const double phi = 2.0 * 3.14159265358979 * k / 16.0;
        const dvec3 eye(3.0 * std::cos(phi), 3.0 * std::sin(phi), 0.1);
        const dvec3 target(-3.0 * std::cos(phi), -3.0 * std::sin(phi), -0.1);
        throughHole += p.irregular->spans(eye, glm::normalize(target - eye)).size() == 2;
    }
    std::printf("torus mesh (%zu boundary faces): %zu of %u rays differ between GPU and CPU "
                "spans, %zu rays with two spans; %zu of 16 rays through the hole get two\n",
                p.irregular->boundaryFaces, mismatches, camera.width * camera.height, two,
                throughHole);
    EXPECT_EQ(mismatches, 0u);
    EXPECT_GT(two, 500u);
    EXPECT_EQ(throughHole, 16u);
    double ms = 0.0;
    PreintTables tables = buildTables(p, ms);
    SceneRenderer renderer(ctx(), p.renderInputs(), tables);
    Rendering gpu = renderer.render(camera);
    Rendering cpu = renderReference(p.field(), tables, p.settings(), camera);
    ImageDiff d = compareImages(gpu.image, cpu.image);
    std::printf("torus mesh render 128x128: GPU vs CPU RMSE %.3g; hull pass %.3g of %.3g ms\n",
                d.rmse, gpu.stats.hullMs, gpu.stats.renderMs);
    EXPECT_LE(d.rmse, 1e-3);
    // The hull pass is timed, as a part of the render's GPU time.
    EXPECT_GT(gpu.stats.hullMs, 0.0);
    EXPECT_LT(gpu.stats.hullMs, gpu.stats.renderMs);
}

// A mesh of a box (the bucky ball's, as scenes/bucky_tets.toml) integrates over its box with no
// hull pass, as the hull of its boundary faces would give.
TEST_F(GpuIrregular, BoxMeshNeedsNoHullPass) {
    Prepared p = prepareMeshScene("vmls_box_mesh_test", "box", buckyMesh(20000),
                                  "[camera]\neye = [60.0, -38.0, 44.0]\ntarget = [15.5, 15.5, 15.5]\n"
                                  "up = [0, 0, 1]\nfov = 36\nwidth = 96\nheight = 96\n"
                                  "[transfer]\npoints = [[0.0, 0.0, 0.0, 0.0, 0.0], "
                                  "[255.0, 0.6, 0.6, 0.8, 0.05]]\n");
    ASSERT_TRUE(p.irregular);
    EXPECT_TRUE(p.irregular->hullIsBox);
    EXPECT_EQ(p.irregular->hull, nullptr);
    double ms = 0.0;
    PreintTables tables = buildTables(p, ms);
    CameraBasis camera = makeCameraBasis(p.scene.camera);
    SceneRenderer boxed(ctx(), p.renderInputs(), tables);
    Rendering box = boxed.render(camera);
    // The same mesh with the hull of its boundary faces, as before the box was recognized.
    Hull hull(meshBoundary(p.irregular->mesh), "box mesh");
    RenderInputs withHull = p.renderInputs();
    withHull.volume.hull = &hull;
    SceneRenderer hulled(ctx(), withHull, tables);
    Rendering viaHull = hulled.render(camera);
    Rendering cpu = renderReference(p.field(), tables, p.settings(), camera);
    ImageDiff d = compareImages(box.image, viaHull.image);
    ImageDiff dc = compareImages(box.image, cpu.image);
    std::printf("box mesh (%zu boundary faces) 96x96: box domain against the hull pass RMSE %.3g, "
                "against the CPU reference %.3g; hull pass %.3g ms, none with the box\n",
                p.irregular->boundaryFaces, d.rmse, dc.rmse, viaHull.stats.hullMs);
    EXPECT_LE(d.rmse, 1e-5);
    EXPECT_LE(dc.rmse, 1e-3);
    EXPECT_GT(viaHull.stats.hullMs, 0.0);
    EXPECT_EQ(box.stats.hullMs, 0.0);
}

// method = "tet_linear": exact barycentric interpolation (CPU), a linear field reproduced with its
// gradient, and the GPU equal to the CPU.
TEST_F(GpuIrregular, TetLinearInterpolatesExactlyAndGpuMatchesCpu) {
    TetMesh mesh = torsoMesh();
    TetLinear lin = TetLinear::build(mesh);
    // Inside a tet the value is the barycentric blend of its vertices' values.
    std::mt19937 rng(17);
    std::uniform_int_distribution<size_t> pick(0, mesh.tets.size() - 1);
    WorstError worstBlend;
    for (int n = 0; n < 2000; ++n) {
        const Tet& t = mesh.tets[pick(rng)];
        const dvec4 l(0.1, 0.2, 0.3, 0.4);
        dvec3 x(0.0);
        double f = 0.0;
        for (int k = 0; k < 4; ++k) {
            x += l[k] * mesh.points[t[size_t(k)]];
            f += l[k] * mesh.values[t[size_t(k)]];
        }
        worstBlend.add(std::abs(lin.evaluate(x).value - f) / 5000.0);
    }
    WorstError worstVertex;
    for (size_t i = 0; i < mesh.points.size(); i += 7)
        worstVertex.add(std::abs(lin.evaluate(mesh.points[i]).value - mesh.values[i]) / 5000.0);
    // A linear field: value and gradient exact everywhere inside.
    TetMesh linear = mesh;
    const dvec3 a(0.5, -0.25, 0.125);
    for (size_t i = 0; i < linear.points.size(); ++i)
        linear.values[i] = 20.0 + glm::dot(a, linear.points[i]);
    TetLinear linLinear = TetLinear::build(linear);
    std::vector<dvec3> queries = pointsInTets(linear, 10000, 19);
    WorstError worstLinear, worstGrad;
    for (const dvec3& x : queries) {
        FieldSample s = linLinear.evaluate(x);
        worstLinear.add(std::abs(s.value - (20.0 + glm::dot(a, x))));
        worstGrad.add(glm::length(s.gradient - a));
    }
    std::printf("tet_linear on the torso: barycentric blend rel error %.3g, at vertices %.3g, "
                "linear field %.3g (gradient %.3g)\n",
                worstBlend.value(), worstVertex.value(), worstLinear.value(), worstGrad.value());
    EXPECT_LE(worstBlend.value(), 1e-12);
    EXPECT_LE(worstVertex.value(), 1e-12);
    EXPECT_LE(worstLinear.value(), 1e-9);
    EXPECT_LE(worstGrad.value(), 1e-9);

    // GPU against CPU on the real voltage.
    PointSet p = samplesOf(mesh);
    TetTexels texels;
    for (const Tet& t : mesh.tets) texels.tets.emplace_back(t[0], t[1], t[2], t[3]);
    for (const dvec3& g : lin.vertexGradients) texels.vertexGradients.emplace_back(vec3(g), 0.0f);
    ReconstructionParams params;
    params.method = Method::TetLinear;
    std::vector<dvec3> inside = pointsInTets(mesh, 10000, 23);
    auto gpu = probeMlsPoints(ctx(), p, lin.octree, params, inside, &texels);
    WorstError worstValue, worstGpuGrad;
    for (size_t i = 0; i < inside.size(); ++i) {
        FieldSample s = lin.evaluate(inside[i]);
        dvec3 g(gpu[i].valueGradient.y, gpu[i].valueGradient.z, gpu[i].valueGradient.w);
        worstValue.add(relativeError(gpu[i].valueGradient.x, s.value, 100.0));
        worstGpuGrad.add(relativeError(g, s.gradient, 1.0));
    }
    std::printf("tet_linear, 10000 points: GPU vs CPU max rel value error %.3g, gradient %.3g\n",
                worstValue.value(), worstGpuGrad.value());
    EXPECT_LE(worstValue.value(), 1e-4);
    EXPECT_LE(worstGpuGrad.value(), 1e-3);
}

// neighbour_search = "octree" on a regular grid: the paper's GPU path over the grid's samples gives
// the image of the index window (isotropic spacing: the same neighbours and weights).
TEST_F(GpuIrregular, OctreeOverGridSamplesEqualsTheIndexWindow) {
    const std::vector<std::string> base{"camera.width=48", "camera.height=48",
                                        "integration.scheme=standard", "integration.step=0.5"};
    std::vector<std::string> octree = base;
    octree.push_back("reconstruction.neighbour_search=octree");
    Prepared grid = prepare(kSource / "scenes/marschner_lobb.toml", base, false);
    Prepared points = prepare(kSource / "scenes/marschner_lobb.toml", octree, false);
    ASSERT_TRUE(points.irregular && points.irregular->fromGrid);
    double ms = 0.0;
    PreintTables tables = buildTables(grid, ms);
    CameraBasis camera = makeCameraBasis(grid.scene.camera);
    SceneRenderer a(ctx(), grid.renderInputs(), tables), b(ctx(), points.renderInputs(), tables);
    Rendering ga = a.render(camera), gb = b.render(camera);
    Rendering cb = renderReference(points.field(), tables, points.settings(), camera);
    const double gpu = compareImages(ga.image, gb.image).rmse;
    const double cpu = compareImages(gb.image, cb.image).rmse;
    std::printf("Marschner-Lobb 48x48: index window vs octree on the GPU RMSE %.3g (%.1f vs %.1f "
                "ms); octree GPU vs CPU %.3g; evaluations %llu vs %llu\n",
                gpu, ga.stats.renderMs, gb.stats.renderMs, cpu,
                (unsigned long long)ga.stats.mlsEvaluations,
                (unsigned long long)gb.stats.mlsEvaluations);
    EXPECT_LE(gpu, 1e-5);
    EXPECT_LE(cpu, 1e-4);
    EXPECT_EQ(ga.stats.mlsEvaluations, gb.stats.mlsEvaluations);
}

// Scattered points (the torso's vertices without their tets): MLS through the octree over the
// points' box, GPU against the CPU reference.
TEST_F(GpuIrregular, ScatteredPointsRenderMatchesCpu) {
    TetMesh mesh = torsoMesh();
    mesh.tets.clear();
    const std::filesystem::path dir = std::filesystem::temp_directory_path() / "vmls_points_test";
    std::filesystem::create_directories(dir);
    writeTetGen(mesh, dir / "torso_points");
    const std::filesystem::path scenePath = dir / "points.toml";
    {
        std::ofstream f(scenePath);
        f << "[camera]\neye = [-900.0, -1300.0, 600.0]\ntarget = [-3.7, -5.0, 295.0]\n"
             "fov = 34\nwidth = 48\nheight = 48\n[volume]\nsource = \"mesh\"\n"
             "file = \"torso_points.node\"\nrange = [-300.0, 200.0]\n"
             "[transfer]\npoints = [[-300.0, 0.2, 0.4, 1.0, 0.05], [200.0, 1.0, 0.5, 0.2, 0.05]]\n"
             "[integration]\nscheme = \"adaptive\"\nl_min = 0.25\nl_max = 4.0\n";
    }
    Prepared p = prepare(scenePath, {}, false);
    ASSERT_TRUE(p.irregular && !p.irregular->hull);
    double ms = 0.0;
    PreintTables tables = buildTables(p, ms);
    CameraBasis camera = makeCameraBasis(p.scene.camera);
    SceneRenderer renderer(ctx(), p.renderInputs(), tables);
    Rendering gpu = renderer.render(camera);
    Rendering cpu = renderReference(p.field(), tables, p.settings(), camera);
    ImageDiff d = compareImages(gpu.image, cpu.image);
    std::printf("torso vertices as scattered points, 48x48 adaptive: GPU vs CPU RMSE %.3g, "
                "evaluations %llu vs %llu, fallbacks %llu\n", d.rmse,
                (unsigned long long)gpu.stats.mlsEvaluations,
                (unsigned long long)cpu.stats.mlsEvaluations,
                (unsigned long long)cpu.stats.fallbacks);
    EXPECT_LE(d.rmse, 1e-3);
    EXPECT_GT(cpu.stats.mlsEvaluations, 2304u);
}

// --- The blunt fin: a curvilinear PLOT3D grid with ellipsoidal supports (Eq. 7) ---

// GPU MLS with ellipsoids matches the CPU reference at random points of the blunt fin's cells
// (value relative to the density range, gradient relative to its magnitude).
TEST_F(GpuIrregular, BluntFinEllipsoidMlsMatchesCpu) {
    for (const char* shape : {"ellipsoid", "ball"}) {
        Prepared p = prepare(kSource / "scenes/bluntfin.toml",
                             {std::string("reconstruction.support_shape=") + shape}, false);
        const IrregularVolume& v = *p.irregular;
        ASSERT_EQ(v.points.ellipsoidal(), std::string(shape) == "ellipsoid");
        std::vector<dvec3> queries = pointsInTets(v.mesh, 10000, 41);
        for (Gradient gradient : {Gradient::Approximate, Gradient::Analytic}) {
            ReconstructionParams params = p.scene.reconstruction;
            params.gradient = gradient;
            auto gpu = probeMlsPoints(ctx(), v.points, v.octree, params, queries);
            const double range = p.grid.maxValue - p.grid.minValue;
            WorstError worstValue, worstGrad;
            size_t mismatch = 0, fallbacks = 0;
            for (size_t i = 0; i < queries.size(); ++i) {
                FieldSample ref = mlsPoints(v.points, v.octree, params, queries[i]);
                fallbacks += ref.fallback;
                mismatch += (gpu[i].flags.x != 0u) != ref.fallback;
                if (ref.fallback) continue;  // near-singular fits amplify float rounding
                dvec3 g(gpu[i].valueGradient.y, gpu[i].valueGradient.z, gpu[i].valueGradient.w);
                worstValue.add(std::abs(gpu[i].valueGradient.x - ref.value) / range);
                worstGrad.add(relativeError(g, ref.gradient, 1.0));
            }
            std::printf("blunt fin, %s supports, %s gradient, 10000 points in cells: GPU vs CPU max "
                        "|df| / range %.3g, gradient rel %.3g, %zu fallbacks (CPU), %zu "
                        "fallback mismatches\n", shape, std::string(toString(gradient)).c_str(),
                        worstValue.value(), worstGrad.value(), fallbacks, mismatch);
            EXPECT_LE(mismatch, queries.size() / 1000);  // pivots within float of the threshold
            if (std::string(shape) == "ellipsoid") {
                EXPECT_LE(worstValue.value(), 1e-5);
                EXPECT_LE(worstGrad.value(), 5e-3);
                EXPECT_LE(fallbacks, queries.size() / 200);
            } else {
                // Balls miss the long axis of the cells: most fits fall back, and those that pass
                // the pivot test are nearly singular, so float loses digits (the analytic
                // gradient, through z = A^-1 e0, most of them).
                EXPECT_GE(fallbacks, queries.size() / 10);
                EXPECT_LE(worstValue.value(), 1e-3);
                if (gradient == Gradient::Approximate) EXPECT_LE(worstGrad.value(), 5e-2);
            }
        }
    }
}

// The blunt fin renders on the GPU as the CPU reference does, with ellipsoids and with balls, and
// no ray is cut short.
TEST_F(GpuIrregular, BluntFinRenderMatchesCpuReference) {
    for (const char* shape : {"ellipsoid", "ball"}) {
        Prepared p = prepare(kSource / "scenes/bluntfin.toml",
                             {"camera.width=64", "camera.height=64",
                              std::string("reconstruction.support_shape=") + shape},
                             false);
        const auto [gpu, cpu, d] = renderBoth(ctx(), p);
        std::printf("blunt fin 64x64, %s supports: GPU vs CPU RMSE %.3g (max %.3g), evaluations "
                    "%llu vs %llu, fallbacks %llu vs %llu\n", shape, d.rmse, d.maxAbs,
                    (unsigned long long)gpu.stats.mlsEvaluations,
                    (unsigned long long)cpu.stats.mlsEvaluations,
                    (unsigned long long)gpu.stats.fallbacks, (unsigned long long)cpu.stats.fallbacks);
        EXPECT_LE(d.rmse, 2e-3);
        EXPECT_GT(cpu.stats.mlsEvaluations, 4096u);
        EXPECT_EQ(gpu.stats.unfinishedRays, 0u);
        EXPECT_TRUE(std::isfinite(d.rmse));
    }
}
