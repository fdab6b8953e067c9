// Poor cells for the piecewise-linear baseline (issue 9): TetGen meshes of the Marschner-Lobb box
// at loose and tight radius-edge bounds, and a good mesh with jittered interior vertices for
// needles and slivers beyond what TetGen leaves (with the Delaunay mesh of the same moved vertices
// as the control). The vertices carry the analytic value, so the truth is analytic; tet_linear
// (its value and its normal from interpolated vertex gradients) is compared with linear MLS over
// the same vertices, overall and binned by the shape of the tet holding the point.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "core/error.h"
#include "core/progress.h"
#include "io/scene_file.h"
#include "mesh/mesher.h"
#include "reference/tet_linear.h"
#include "mesh/tet_mesh.h"
#include "points/octree.h"
#include "points/point_set.h"
#include "reference/mls_reference.h"
#include "studies/study.h"
#include "reference/reconstruction.h"
#include "scene/grid_loading.h"
#include "volume/regular_grid.h"

namespace vmls {
namespace {

constexpr double kDegrees = 180.0 / std::numbers::pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The reconstructions compared; tet_linear's value is shared by its two gradients, MLS's too.
enum MethodIndex { kTetLinear, kTetCell, kMls, kMlsAnalytic, kMethods };
// "mls" is the approximate gradient (Eq. 10), "mls analytic gradient" Eq. 9.
const char* const kMethodNames[kMethods] = {"tet_linear", "tet_linear cell gradient", "mls",
                                            "mls analytic gradient"};
bool ownsValue(int m) { return m == kTetLinear || m == kMls; }

/// One mesh of the sweep.
struct MeshCase {
    std::string name;
    double quality = kNaN;  // TetGen bound (0: none); NaN for the jittered meshes
    double jitter = kNaN;   // 0 for the mesh the jittered ones come from; NaN for the others
    bool delaunay = false;  // the Delaunay mesh of a jittered mesh's vertices (the control)
    TetMesh mesh;
};

/// The smallest dihedral angle of a tet, degrees (near 0 for slivers, needles and caps).
double minDihedral(const dvec3& a, const dvec3& b, const dvec3& c, const dvec3& d) {
    const dvec3 p[4] = {a, b, c, d};
    const int edges[6][4] = {{0, 1, 2, 3}, {0, 2, 1, 3}, {0, 3, 1, 2},
                             {1, 2, 0, 3}, {1, 3, 0, 2}, {2, 3, 0, 1}};
    double best = 180.0;
    for (const auto& e : edges) {
        // The angle between the two faces on edge (e0, e1), through e2 and e3.
        const dvec3 axis = p[e[1]] - p[e[0]];
        const dvec3 n1 = glm::cross(axis, p[e[2]] - p[e[0]]);
        const dvec3 n2 = glm::cross(axis, p[e[3]] - p[e[0]]);
        const double l = glm::length(n1) * glm::length(n2);
        if (!(l > 0.0)) return 0.0;
        best = std::min(best, std::acos(std::clamp(glm::dot(n1, n2) / l, -1.0, 1.0)) * kDegrees);
    }
    return best;
}

/// Moves each interior vertex of `mesh` (in random order) by `jitter` x its shortest edge in a
/// random direction, halving the step up to 3 times while a tet around it would keep less than
/// 1/1000 of its volume; returns the number moved. Connectivity is kept, so the moved vertices
/// make needles (a short edge) and slivers (four nearly coplanar vertices).
size_t jitterVertices(TetMesh& mesh, double jitter, uint32_t seed) {
    const size_t n = mesh.points.size();
    const Box box = boundingBox(mesh.points);
    const double eps = 1e-9 * glm::length(box.hi - box.lo);
    std::vector<std::vector<uint32_t>> around(n);
    for (uint32_t t = 0; t < mesh.tets.size(); ++t)
        for (uint32_t v : mesh.tets[t]) around[v].push_back(t);
    std::vector<double> original(mesh.tets.size());
    for (size_t t = 0; t < mesh.tets.size(); ++t) original[t] = tetVolume(mesh, mesh.tets[t]);
    std::vector<uint32_t> order(n);
    for (uint32_t i = 0; i < n; ++i) order[i] = i;
    std::mt19937 rng(seed);
    std::shuffle(order.begin(), order.end(), rng);
    std::normal_distribution<double> normal(0.0, 1.0);
    size_t moved = 0;
    for (uint32_t v : order) {
        const dvec3 p = mesh.points[v];
        bool boundary = false;
        for (int a = 0; a < 3; ++a)
            boundary = boundary || p[a] - box.lo[a] < eps || box.hi[a] - p[a] < eps;
        if (boundary) continue;
        double shortest = std::numeric_limits<double>::max();
        for (uint32_t t : around[v])
            for (uint32_t w : mesh.tets[t])
                if (w != v) shortest = std::min(shortest, glm::length(mesh.points[w] - p));
        dvec3 dir(normal(rng), normal(rng), normal(rng));
        dir /= std::max(glm::length(dir), 1e-300);
        for (double step = jitter * shortest; step > jitter * shortest / 9.0; step *= 0.5) {
            mesh.points[v] = p + step * dir;
            bool ok = true;
            for (uint32_t t : around[v])
                ok = ok && tetVolume(mesh, mesh.tets[t]) > 1e-3 * original[t];
            if (ok) {
                ++moved;
                break;
            }
            mesh.points[v] = p;
        }
    }
    return moved;
}

/// A grouping of the tets by a shape measure: bin i holds measures in [edges[i-1], edges[i]).
struct Binning {
    std::string name;    // "radius-edge", "min dihedral"
    std::string prefix;  // of the bin labels: "r/e", "dihedral"
    std::string column;  // of the bin's mean measure in the table
    std::vector<double> edges;
    bool highIsPoor;     // radius-edge: high is poor; dihedral: low is
    size_t bins() const { return edges.size() + 1; }
    size_t bin(double measure) const {
        size_t i = 0;
        while (i < edges.size() && measure >= edges[i]) ++i;
        return i;
    }
    std::string label(size_t i) const {
        if (i == 0) return prefix + " < " + fmt(edges[0]);
        if (i == edges.size()) return prefix + " > " + fmt(edges.back());
        return prefix + " " + fmt(edges[i - 1]) + "-" + fmt(edges[i]);
    }
};

/// Error sums of one method over a set of points.
struct Errors {
    double sumSq = 0.0;
    double sumAngle = 0.0;
    std::vector<double> angles;  // degrees
    size_t values = 0, fallbacks = 0, nonFinite = 0;
    double sumMeasure = 0.0;  // of the tets holding the points (the bin's mean measure)

    void add(const FieldSample& s, double truth, const dvec3& gradient) {
        if (!std::isfinite(s.value) || !std::isfinite(s.gradient.x) ||
            !std::isfinite(s.gradient.y) || !std::isfinite(s.gradient.z)) {
            ++nonFinite;
            return;
        }
        ++values;
        sumSq += (s.value - truth) * (s.value - truth);
        fallbacks += s.fallback;
        const double lt = glm::length(gradient), ls = glm::length(s.gradient);
        if (lt < 1e-6) return;  // no direction to compare (a critical point of the field)
        // A zero reconstructed gradient has no direction: counted as 90 degrees.
        const double angle =
            ls > 0.0 ? std::acos(std::clamp(glm::dot(gradient, s.gradient) / (lt * ls), -1.0, 1.0)) *
                           kDegrees
                     : 90.0;
        sumAngle += angle;
        angles.push_back(angle);
    }
    void merge(const Errors& o) {
        sumSq += o.sumSq;
        sumAngle += o.sumAngle;
        angles.insert(angles.end(), o.angles.begin(), o.angles.end());
        values += o.values;
        fallbacks += o.fallbacks;
        nonFinite += o.nonFinite;
        sumMeasure += o.sumMeasure;
    }
    double rms() const { return values ? std::sqrt(sumSq / double(values)) : 0.0; }
    double meanAngle() const { return angles.empty() ? 0.0 : sumAngle / double(angles.size()); }
    double angleQuantile(double q) const {
        if (angles.empty()) return 0.0;
        std::vector<double> a = angles;
        const size_t i = std::min(a.size() - 1, size_t(q * double(a.size())));
        std::nth_element(a.begin(), a.begin() + long(i), a.end());
        return a[i];
    }
};

/// A random point in tet t, uniform over its volume (Dirichlet(1, 1, 1, 1) barycentrics).
dvec3 pointInTet(const TetMesh& mesh, const Tet& t, std::mt19937& rng) {
    std::exponential_distribution<double> e(1.0);
    double w[4], sum = 0.0;
    for (double& x : w) sum += (x = e(rng));
    dvec3 x(0.0);
    for (int k = 0; k < 4; ++k) x += (w[k] / sum) * mesh.points[t[size_t(k)]];
    return x;
}

/// The constant gradient of the linear interpolant in tet t (what tet_linear averages into its
/// vertex gradients).
dvec3 cellGradient(const TetMesh& mesh, const Tet& t) {
    const dvec3 &a = mesh.points[t[0]], &b = mesh.points[t[1]], &c = mesh.points[t[2]],
                &d = mesh.points[t[3]];
    const dvec3 e1 = b - a, e2 = c - a, e3 = d - a;
    const double det = glm::dot(e1, glm::cross(e2, e3));
    const double d1 = mesh.values[t[1]] - mesh.values[t[0]];
    const double d2 = mesh.values[t[2]] - mesh.values[t[0]];
    const double d3 = mesh.values[t[3]] - mesh.values[t[0]];
    return (d1 * glm::cross(e2, e3) + d2 * glm::cross(e3, e1) + d3 * glm::cross(e1, e2)) / det;
}

/// Everything measured on one mesh: overall (volume-uniform points) and per bin of each binning
/// (points in tets drawn uniformly by index, so that the rare poor tets get points too).
struct MeshErrors {
    Errors overall[kMethods];
    std::vector<std::vector<std::array<Errors, kMethods>>> binned;  // [binning][bin][method]
    std::vector<std::vector<size_t>> tetsInBin;                     // [binning][bin]
    double maxRadiusEdge = 0.0, minDihedral = 180.0;
    size_t vertices = 0, tets = 0;
};

/// Measures tet_linear and (when `withMls`) MLS on `mesh`; `binnings` are radius-edge, then
/// smallest dihedral angle.
MeshErrors measureMesh(const TetMesh& mesh, const std::vector<Binning>& binnings, double support,
                       uint32_t neighbours, size_t volumePoints, size_t tetPoints, uint32_t seed,
                       bool withMls) {
    MeshErrors r;
    r.vertices = mesh.points.size();
    r.tets = mesh.tets.size();
    const TetLinear linear = TetLinear::build(mesh);
    PointSet points;
    points.positions = mesh.points;
    for (double v : mesh.values) points.values.push_back(float(v));
    RedundantOctree octree;
    if (withMls) {
        assignSupports(points, support, neighbours);
        octree = RedundantOctree::build(points);
    }

    std::vector<std::array<double, 2>> measures(mesh.tets.size());
    std::vector<double> volumes(mesh.tets.size());
    r.tetsInBin.resize(binnings.size());
    for (size_t b = 0; b < binnings.size(); ++b) r.tetsInBin[b].assign(binnings[b].bins(), 0);
    for (size_t t = 0; t < mesh.tets.size(); ++t) {
        const Tet& tet = mesh.tets[t];
        const dvec3 &a = mesh.points[tet[0]], &b = mesh.points[tet[1]], &c = mesh.points[tet[2]],
                    &d = mesh.points[tet[3]];
        measures[t] = {radiusEdgeRatio(a, b, c, d), minDihedral(a, b, c, d)};
        volumes[t] = std::abs(tetVolume(mesh, tet));
        r.maxRadiusEdge = std::max(r.maxRadiusEdge, measures[t][0]);
        r.minDihedral = std::min(r.minDihedral, measures[t][1]);
        for (size_t bi = 0; bi < binnings.size(); ++bi)
            ++r.tetsInBin[bi][binnings[bi].bin(measures[t][bi])];
    }
    r.binned.resize(binnings.size());
    for (size_t b = 0; b < binnings.size(); ++b) r.binned[b].resize(binnings[b].bins());

    ReconstructionParams approximate;  // linear basis, Wendland weight
    ReconstructionParams analytic;
    analytic.gradient = Gradient::Analytic;
    // Evaluates every method at x in tet t into out[method].
    auto evaluate = [&](const dvec3& x, size_t t, Errors* out) {
        const double truth = marschnerLobb(x);
        const dvec3 gradient = marschnerLobbGradient(x);
        FieldSample s = linear.evaluate(x);
        out[kTetLinear].add(s, truth, gradient);
        s.gradient = cellGradient(mesh, mesh.tets[t]);
        out[kTetCell].add(s, truth, gradient);
        if (!withMls) return;
        out[kMls].add(mlsPoints(points, octree, approximate, x), truth, gradient);
        out[kMlsAnalytic].add(mlsPoints(points, octree, analytic, x), truth, gradient);
    };
    std::mt19937 rng(seed);
    std::discrete_distribution<size_t> byVolume(volumes.begin(), volumes.end());
    for (size_t q = 0; q < volumePoints; ++q) {
        const size_t t = byVolume(rng);
        evaluate(pointInTet(mesh, mesh.tets[t], rng), t, r.overall);
    }
    std::uniform_int_distribution<size_t> byIndex(0, mesh.tets.size() - 1);
    for (size_t q = 0; q < tetPoints; ++q) {
        const size_t t = byIndex(rng);
        Errors one[kMethods];
        evaluate(pointInTet(mesh, mesh.tets[t], rng), t, one);
        for (size_t b = 0; b < binnings.size(); ++b) {
            auto& bin = r.binned[b][binnings[b].bin(measures[t][b])];
            for (int m = 0; m < kMethods; ++m) {
                one[m].sumMeasure = double(one[m].values) * measures[t][b];
                bin[size_t(m)].merge(one[m]);
            }
        }
    }
    return r;
}

/// The error columns of one method's row.
void fillRow(StudyTable::Row& row, const Errors& e, int m) {
    if (ownsValue(m)) row.values.push_back({"value_rms", e.rms()});
    row.values.push_back({"angle_error_deg", e.meanAngle()});
    row.values.push_back({"angle_p90_deg", e.angleQuantile(0.9)});
    row.values.push_back({"points", double(e.values + e.nonFinite)});
    row.values.push_back({"fallback_share", e.values ? double(e.fallbacks) / double(e.values) : 0.0});
    row.values.push_back({"non_finite", double(e.nonFinite)});
}

/// A TetGen bound as text: "1.414", not fmt's 3 digits.
std::string boundText(double q) { return cat(q); }

/// The bins of binning b with the best and the poorest shapes that hold at least `least` points.
std::pair<size_t, size_t> goodAndPoorBins(const MeshErrors& e, const Binning& b, size_t bi,
                                          size_t least) {
    std::vector<size_t> populated;
    for (size_t i = 0; i < b.bins(); ++i)
        if (e.binned[bi][i][kTetLinear].values >= least) populated.push_back(i);
    if (populated.empty()) return {0, 0};
    return b.highIsPoor ? std::pair{populated.front(), populated.back()}
                        : std::pair{populated.back(), populated.front()};
}

}  // namespace

StudyResult studyPoorCells(const StudyContext& c) {
    const StudyParams& p = c.params;
    p.checkKnown({"scene", "qualities", "vertices", "jitters", "jitter_quality", "volume_points",
                  "tet_points", "support", "neighbours", "radius_edge_bins", "dihedral_bins",
                  "seed"});
    const std::filesystem::path sceneFile = p.path("scene", "../../scenes/marschner_lobb.toml");
    const std::vector<double> qualities = p.numbers("qualities", {0, 3, 2, 1.414});
    const double verticesIn = p.number("vertices", 0);
    const std::vector<double> jitters = p.numbers("jitters", {0.1, 0.2, 0.3, 0.5});
    const double jitterQuality = p.number("jitter_quality", 1.414);
    const size_t volumePoints = size_t(p.number("volume_points", 20000));
    const size_t tetPoints = size_t(p.number("tet_points", 20000));
    const double support = p.number("support", 1.2);
    const double neighbours = p.number("neighbours", 12);
    const uint32_t seed = uint32_t(p.number("seed", 9));
    const std::vector<Binning> binnings = {
        {"radius-edge", "r/e", "radius_edge", p.numbers("radius_edge_bins", {1.5, 3}), true},
        {"min dihedral", "dihedral", "min_dihedral_deg", p.numbers("dihedral_bins", {5, 15}),
         false}};
    if (!(verticesIn >= 0)) fail(p.file.string(), ": vertices must be >= 0 (0: the grid's samples)");
    if (!(neighbours >= 1)) fail(p.file.string(), ": neighbours must be >= 1");
    if (volumePoints == 0 || tetPoints == 0)
        fail(p.file.string(), ": volume_points and tet_points must be > 0");
    for (double q : qualities)
        if (q != 0.0 && !(q >= 1.0))
            fail(p.file.string(), ": qualities are TetGen radius-edge bounds >= 1 (0: none), not ", q);
    for (double j : jitters)
        if (!(j > 0.0 && j < 1.0)) fail(p.file.string(), ": jitters must be in (0, 1), not ", j);
    for (const Binning& b : binnings)
        for (size_t i = 1; i < b.edges.size(); ++i)
            if (!(b.edges[i] > b.edges[i - 1]))
                fail(p.file.string(), ": the ", b.name, " bins must ascend");

    const Scene scene = loadScene(sceneFile);
    if (scene.volume.source != VolumeSource::MarschnerLobb)
        fail(p.file.string(), ": scene ", sceneFile.string(),
             " must be the Marschner-Lobb volume (the truth is its analytic function)");
    const RegularGrid grid = loadRegularGrid(scene.volume, sceneFile);
    const size_t vertices = verticesIn > 0 ? size_t(verticesIn) : grid.samples().size();

    // The meshes. No bound: TetGen's Delaunay tetrahedralization of `vertices` random points
    // (TetGen refines only to a bound, and a volume bound alone implies q 2). A bound q: TetGen's
    // refinement of the box to q and to the volume bound that gives about `vertices` vertices
    // (kTetsPerVertex tets each, measured), so the meshes differ in shape, not in density. Then
    // per jitter the mesh at jitter_quality with moved vertices (same connectivity), and the
    // Delaunay mesh of those moved vertices: the same samples with good cells.
    constexpr double kTetsPerVertex = 5.2;
    const std::string where = p.file.string() + " (poor_cells mesh)";
    auto analyticValues = [](TetMesh& m) {
        for (size_t i = 0; i < m.points.size(); ++i) m.values[i] = marschnerLobb(m.points[i]);
        m.valueName = "marschner_lobb";
    };
    std::vector<MeshCase> meshes;
    Progress progress("poor cells", double(qualities.size() + 3 * jitters.size()));
    size_t done = 0;
    for (double q : qualities) {
        MeshingOptions o;
        o.quality = q;
        o.seed = seed;
        if (q > 0.0) o.targetTets = size_t(kTetsPerVertex * double(vertices));
        else o.seedPoints = vertices;
        MeshCase mc{q > 0.0 ? "q " + boundText(q) : "no bound", q,
                    std::abs(q - jitterQuality) < 1e-9 ? 0.0 : kNaN, false, meshBox(grid.box(), o, where, trilinearValue(grid), "trilinear")};
        analyticValues(mc.mesh);
        meshes.push_back(std::move(mc));
        progress.update(double(++done));
    }
    size_t base = meshes.size();
    for (size_t i = 0; i < meshes.size(); ++i)
        if (meshes[i].jitter == 0.0) base = i;
    if (!jitters.empty() && base == meshes.size())
        fail(p.file.string(), ": jitter_quality ", jitterQuality, " is not one of qualities");
    std::vector<size_t> moved;
    for (double j : jitters) {
        MeshCase mc{meshes[base].name + " jittered " + fmt(j), kNaN, j, false, meshes[base].mesh};
        moved.push_back(jitterVertices(mc.mesh, j, seed + 1));
        analyticValues(mc.mesh);
        MeshCase remeshed{mc.name + " re-meshed (Delaunay)", kNaN, j, true,
                          delaunayMesh(mc.mesh.points, where)};
        analyticValues(remeshed.mesh);
        meshes.push_back(std::move(mc));
        meshes.push_back(std::move(remeshed));
        progress.update(double(++done));
    }

    StudyResult out;
    std::vector<MeshErrors> errors;
    for (const MeshCase& mc : meshes) {
        // MLS uses the vertices only: on the control it would repeat the jittered mesh's numbers.
        MeshErrors e = measureMesh(mc.mesh, binnings, support, uint32_t(neighbours), volumePoints,
                                   tetPoints, seed + 2, !mc.delaunay);
        auto common = [&](StudyTable::Row& row, const std::string& bin, int m) {
            const std::string method = kMethodNames[m];
            row.labels = {{"mesh", mc.name},
                          {"bin", bin},
                          {"method", method},
                          {"line", mc.delaunay ? method + " (Delaunay cells)" : method}};
            if (!std::isnan(mc.quality)) row.values.push_back({"quality", mc.quality});
            if (!std::isnan(mc.jitter)) row.values.push_back({"jitter", mc.jitter});
            row.values.push_back({"vertices", double(e.vertices)});
            row.values.push_back({"tets", double(e.tets)});
        };
        for (int m = 0; m < kMethods; ++m) {
            if (e.overall[m].values + e.overall[m].nonFinite == 0) continue;
            StudyTable::Row& row = out.table.add();
            common(row, "all", m);
            fillRow(row, e.overall[m], m);
            row.values.push_back({"mesh_max_radius_edge", e.maxRadiusEdge});
            row.values.push_back({"mesh_min_dihedral_deg", e.minDihedral});
        }
        for (size_t b = 0; b < binnings.size(); ++b)
            for (size_t bin = 0; bin < binnings[b].bins(); ++bin)
                for (int m = 0; m < kMethods; ++m) {
                    const Errors& cell = e.binned[b][bin][size_t(m)];
                    if (cell.values + cell.nonFinite == 0) continue;
                    StudyTable::Row& row = out.table.add();
                    common(row, binnings[b].label(bin), m);
                    row.values.push_back(
                        {binnings[b].column, cell.values ? cell.sumMeasure / double(cell.values) : kNaN});
                    fillRow(row, cell, m);
                    row.values.push_back({"tet_share", double(e.tetsInBin[b][bin]) / double(e.tets)});
                }
        errors.push_back(std::move(e));
        progress.update(double(++done));
    }
    progress.finish();

    // Charts: by bin on the meshes with poor tets, and against the bound and the jitter.
    const MeshCase* unbounded = nullptr;
    const MeshCase* jittered = nullptr;  // the largest jitter, its own cells
    for (const MeshCase& m : meshes) {
        if (m.quality == 0.0) unbounded = &m;
        if (m.jitter > 0.0 && !m.delaunay && (!jittered || m.jitter > jittered->jitter)) jittered = &m;
    }
    if (unbounded)
        out.charts.push_back({"poor_cells_angle_by_radius_edge.png",
                              "Normal angle error by radius-edge ratio of the tet (" +
                                  unbounded->name + ": Delaunay of random points)",
                              "radius_edge", "angle_error_deg", "method", "mesh", unbounded->name,
                              true, false});
    if (jittered)
        out.charts.push_back({"poor_cells_angle_by_dihedral.png",
                              "Normal angle error by smallest dihedral angle of the tet (" +
                                  jittered->name + ")",
                              "min_dihedral_deg", "angle_error_deg", "method", "mesh",
                              jittered->name, true, false});
    out.charts.push_back({"poor_cells_value_rms.png",
                          "RMS value error vs TetGen radius-edge bound (0 = none)", "quality",
                          "value_rms", "method", "bin", "all", false, false});
    if (!jitters.empty())
        out.charts.push_back({"poor_cells_angle_by_jitter.png",
                              "Mean normal angle error vs vertex jitter (x shortest edge) of the " +
                                  meshes[base].name + " mesh",
                              "jitter", "angle_error_deg", "line", "bin", "all", false, false});

    // Findings.
    out.findings.push_back(
        "Meshes of the Marschner-Lobb box (" + std::to_string(grid.dims.x) + "^3 grid's), about " +
        std::to_string(vertices) + " vertices each with the analytic value; MLS: linear basis, "
        "balls c = " + fmt(support) + ", k = " + fmt(neighbours) + ". " +
        std::to_string(volumePoints) + " volume-uniform points per mesh for the overall errors, " +
        std::to_string(tetPoints) + " points in tets drawn by index for the bins.");
    auto shape = [&](size_t i) {
        const MeshErrors& e = errors[i];
        return meshes[i].name + ": " + std::to_string(e.vertices) + " vertices, max radius-edge " +
               fmt(e.maxRadiusEdge) + ", min dihedral " + fmt(e.minDihedral) + " deg, " +
               fmt(100.0 * double(e.tetsInBin[0].back()) / double(e.tets)) + "% of tets " +
               binnings[0].label(binnings[0].bins() - 1) + ", " +
               fmt(100.0 * double(e.tetsInBin[1].front()) / double(e.tets)) + "% " +
               binnings[1].label(0);
    };
    auto overall = [&](size_t i) {
        const Errors* o = errors[i].overall;
        std::string s = "tet_linear value RMS " + fmt(o[kTetLinear].rms()) + ", normal " +
                        fmt(o[kTetLinear].meanAngle()) + " deg";
        if (o[kMls].values)
            s += "; MLS " + fmt(o[kMls].rms()) + ", " + fmt(o[kMls].meanAngle()) + " deg (analytic "
                 "gradient " + fmt(o[kMlsAnalytic].meanAngle()) + ")";
        return s;
    };
    {
        std::string line = "TetGen meshes (overall errors):";
        for (size_t i = 0; i < qualities.size(); ++i)
            line += std::string(i ? ";" : "") + " " + shape(i) + " -> " + overall(i);
        out.findings.push_back(line + ".");
    }
    auto angles = [&](const MeshErrors& e, size_t b, size_t bin) {
        const auto& cell = e.binned[b][bin];
        return "tet_linear " + fmt(cell[kTetLinear].meanAngle()) + " deg (its cell gradient " +
               fmt(cell[kTetCell].meanAngle()) + "), MLS " + fmt(cell[kMls].meanAngle()) +
               " (analytic gradient " + fmt(cell[kMlsAnalytic].meanAngle()) + ")";
    };
    auto binFinding = [&](size_t mi, size_t b) {
        const MeshErrors& e = errors[mi];
        const auto [good, poor] = goodAndPoorBins(e, binnings[b], b, 50);
        if (good == poor) return;
        const auto& g = e.binned[b][good];
        const auto& q = e.binned[b][poor];
        out.findings.push_back(
            meshes[mi].name + " mesh, by " + binnings[b].name + " of the tet holding the point: "
            "in " + binnings[b].label(good) + " " + angles(e, b, good) + "; in " +
            binnings[b].label(poor) + " (" + std::to_string(q[kTetLinear].values) + " points) " +
            angles(e, b, poor) + ": poor cells add " +
            fmt(q[kTetLinear].meanAngle() - g[kTetLinear].meanAngle()) + " deg to tet_linear's "
            "normal, " + fmt(q[kTetCell].meanAngle() - g[kTetCell].meanAngle()) +
            " to its cell gradient, " + fmt(q[kMls].meanAngle() - g[kMls].meanAngle()) +
            " to MLS; value RMS tet_linear " + fmt(g[kTetLinear].rms()) + " -> " +
            fmt(q[kTetLinear].rms()) + ", MLS " + fmt(g[kMls].rms()) + " -> " + fmt(q[kMls].rms()) +
            ".");
    };
    for (size_t mi = 0; mi < meshes.size(); ++mi) {
        if (&meshes[mi] == unbounded) binFinding(mi, 0);
        if (&meshes[mi] == jittered) binFinding(mi, 1);
    }
    if (!jitters.empty()) {
        // Per jitter: the jittered cells against the Delaunay cells of the same vertices.
        const Errors* b = errors[base].overall;
        std::string line = "Jittering the " + meshes[base].name + " mesh (tet_linear " +
                           fmt(b[kTetLinear].meanAngle()) + " deg, MLS " +
                           fmt(b[kMls].meanAngle()) + " deg unjittered), normal angle error:";
        double firstWorse = kNaN;
        for (size_t k = 0; k < jitters.size(); ++k) {
            const size_t ji = qualities.size() + 2 * k;
            const Errors* jc = errors[ji].overall;
            const Errors* dc = errors[ji + 1].overall;
            const double penalty = jc[kTetLinear].meanAngle() - dc[kTetLinear].meanAngle();
            if (std::isnan(firstWorse) && penalty > 2.0) firstWorse = jitters[k];
            line += std::string(k ? ";" : "") + " jitter " + fmt(jitters[k]) + " (" +
                    std::to_string(moved[k]) + " vertices moved, " + fmt(100.0 * double(errors[ji].tetsInBin[1].front()) / double(errors[ji].tets)) +
                    "% of tets " + binnings[1].label(0) + "): tet_linear " +
                    fmt(jc[kTetLinear].meanAngle()) + " deg on the jittered cells vs " +
                    fmt(dc[kTetLinear].meanAngle()) + " on the Delaunay cells of the same vertices "
                    "(value RMS " + fmt(jc[kTetLinear].rms()) + " vs " + fmt(dc[kTetLinear].rms()) +
                    "), MLS " + fmt(jc[kMls].meanAngle()) + " deg (value RMS " +
                    fmt(jc[kMls].rms()) + ")";
        }
        line += ". ";
        line += std::isnan(firstWorse)
                    ? "The jittered cells never cost tet_linear more than 2 deg."
                    : "From jitter " + fmt(firstWorse) + " on the cells alone cost tet_linear's "
                      "normal more than 2 deg; MLS, which uses no cells, sees only the moved "
                      "vertices.";
        out.findings.push_back(line);
    }
    size_t nonFinite = 0, tetFallbacks = 0, mlsFallbacks = 0, evaluations = 0;
    for (const MeshErrors& e : errors) {
        for (int m = 0; m < kMethods; ++m) {
            nonFinite += e.overall[m].nonFinite;
            for (const auto& bins : e.binned)
                for (const auto& cell : bins) nonFinite += cell[size_t(m)].nonFinite;
        }
        tetFallbacks += e.overall[kTetLinear].fallbacks;
        mlsFallbacks += e.overall[kMls].fallbacks;
        evaluations += e.overall[kTetLinear].values;
    }
    out.findings.push_back(
        std::to_string(nonFinite) + " non-finite evaluations; tet_linear found no holding tet "
        "for " + std::to_string(tetFallbacks) + " and MLS fell back to a smaller basis for " +
        std::to_string(mlsFallbacks) + " of " + std::to_string(evaluations) +
        " volume-uniform points.");
    return out;
}

}  // namespace vmls
