// Study 1 (Sec. 3.1): MLS support too small. Below some radius a point sees too few samples to
// determine the basis (4 not coplanar for linear, 10 not on one quadric for quadratic), and no
// sample at all below half a cell's diagonal. vmls falls back quadratic -> linear -> constant
// (counted), and to 0 with no sample in reach, never NaN. The sweep measures, per basis, the
// share of fallbacks and the error against the analytic function on the Marschner-Lobb grid
// (CPU double, GPU probe in float) and on a tet mesh's vertices (the torso with an analytic field),
// and renders each configuration on the GPU to check that no pixel is NaN or infinite.
#include <algorithm>
#include <cmath>
#include <random>

#include "scene/prepared_scene.h"
#include "scene/tables.h"
#include "core/error.h"
#include "reference/mls_reference.h"
#include "render/renderer.h"
#include "studies/study.h"

namespace vmls {

namespace {

struct Measure {
    double fallbackShare = 0.0, rms = 0.0, gpuFallbackShare = 0.0, gpuRms = 0.0;
    size_t nonFinite = 0, gpuNonFinite = 0;
};

// A smooth field over the torso (world units: mm, the torso is ~300 mm across).
double torsoField(const dvec3& x) {
    return std::sin(x.x / 60.0) * std::cos(x.y / 45.0) + 0.5 * std::sin(x.z / 70.0);
}

template <class Cpu, class Truth>
Measure measure(const std::vector<dvec3>& queries, Cpu&& cpu, Truth&& truth,
                const std::vector<shared::ProbeResult>& gpu) {
    Measure m;
    double sq = 0.0, gpuSq = 0.0;
    size_t fallbacks = 0, gpuFallbacks = 0;
    for (size_t i = 0; i < queries.size(); ++i) {
        const FieldSample s = cpu(queries[i]);
        const double t = truth(queries[i]);
        const bool finite = std::isfinite(s.value) && std::isfinite(s.gradient.x) &&
                            std::isfinite(s.gradient.y) && std::isfinite(s.gradient.z);
        m.nonFinite += !finite;
        fallbacks += s.fallback;
        sq += (s.value - t) * (s.value - t);
        const vec4& g = gpu[i].valueGradient;
        m.gpuNonFinite += !(std::isfinite(g.x) && std::isfinite(g.y) && std::isfinite(g.z) &&
                            std::isfinite(g.w));
        gpuFallbacks += gpu[i].flags.x != 0u;
        gpuSq += (double(g.x) - t) * (double(g.x) - t);
    }
    const double n = double(queries.size());
    m.fallbackShare = double(fallbacks) / n;
    m.gpuFallbackShare = double(gpuFallbacks) / n;
    m.rms = std::sqrt(sq / n);
    m.gpuRms = std::sqrt(gpuSq / n);
    return m;
}

}  // namespace

StudyResult studySupport(const StudyContext& c) {
    const StudyParams& p = c.params;
    p.checkKnown({"grid_scene", "mesh_scene", "grid_supports", "mesh_supports", "bases", "points",
                  "size", "neighbours"});
    const auto gridScene = p.path("grid_scene", "../../scenes/marschner_lobb.toml");
    const auto meshScene = p.path("mesh_scene", "../../scenes/torso.toml");
    const std::vector<double> gridSupports =
        p.numbers("grid_supports", {0.5, 0.8, 0.9, 1.0, 1.2, 1.5, 2.0, 2.4, 3.0, 4.0, 5.0});
    const std::vector<double> meshSupports =
        p.numbers("mesh_supports", {0.5, 0.7, 0.9, 1.0, 1.2, 1.5, 2.0, 3.0, 5.0});
    const std::vector<std::string> bases = p.strings("bases", {"constant", "linear", "quadratic"});
    const size_t n = size_t(p.number("points", 20000));
    const uint32_t size = uint32_t(p.number("size", 64));
    const uint32_t k = uint32_t(p.number("neighbours", 12));
    const std::vector<std::string> image = {cat("camera.width=", size), cat("camera.height=", size),
                                            "integration.scheme=standard", "integration.step=0.5"};
    StudyResult r;

    // Marschner-Lobb: random points in the grid's box, one spacing in from the faces.
    Prepared grid = prepare(gridScene, {}, false);
    Box inner = grid.grid.box();
    inner.lo += grid.grid.spacing;
    inner.hi -= grid.grid.spacing;
    std::mt19937 rng(11);
    std::vector<dvec3> gridQueries(n);
    for (dvec3& q : gridQueries)
        for (int a = 0; a < 3; ++a)
            q[a] = std::uniform_real_distribution<double>(inner.lo[a], inner.hi[a])(rng);

    // The torso's vertices with an analytic field, supports h_i = c x the k-th neighbour.
    Prepared torso = prepare(meshScene, {}, false);
    const TetMesh& mesh = torso.irregular->mesh;
    PointSet samples;
    samples.positions = mesh.points;
    for (const dvec3& x : mesh.points) samples.values.push_back(float(torsoField(x)));
    const std::vector<dvec3> meshQueries = pointsInTets(mesh, n, 12);

    for (const std::string& basisName : bases) {
        const Basis basis = optionFromString<Basis>(basisName).value_or(Basis::Linear);
        std::vector<std::pair<std::string, double>> safe;  // data set, smallest safe support
        for (const bool onMesh : {false, true}) {
            const std::string data = onMesh ? "torso mesh" : "Marschner-Lobb grid";
            double smallestSafe = 0.0;
            for (double s : onMesh ? meshSupports : gridSupports) {
                ReconstructionParams params;
                params.basis = basis;
                params.support = s;
                Measure m;
                std::vector<std::string> sets = image;
                sets.push_back("reconstruction.basis=" + basisName);
                sets.push_back(cat("reconstruction.support=", s));
                if (onMesh) {
                    assignSupports(samples, s, k);
                    const RedundantOctree tree = RedundantOctree::build(samples);
                    auto gpu = probeMlsPoints(*c.gpu, samples, tree, params, meshQueries);
                    m = measure(meshQueries,
                                [&](const dvec3& x) { return mlsPoints(samples, tree, params, x); },
                                torsoField, gpu);
                    sets.push_back(cat("reconstruction.neighbours=", k));
                } else {
                    auto gpu = probeMls(*c.gpu, grid.grid, params, gridQueries);
                    m = measure(gridQueries,
                                [&](const dvec3& x) { return mlsGrid(grid.grid, params, x); },
                                marschnerLobb, gpu);
                }
                const Rendering img = renderScene(*c.gpu, onMesh ? meshScene : gridScene, sets);
                const size_t badPixels = nonFinitePixels(img.image);
                const double imageFallbacks =
                    double(img.stats.fallbacks) / std::max<double>(1.0, double(img.stats.mlsEvaluations));
                StudyTable::Row& row = r.table.add();
                row.labels = {{"data", onMesh ? "torso" : "marschner_lobb"},
                              {"basis", basisName},
                              {"series", basisName}};
                row.values = {{"support", s},
                              {"fallback_share", m.fallbackShare},
                              {"rms", m.rms},
                              {"gpu_fallback_share", m.gpuFallbackShare},
                              {"gpu_rms", m.gpuRms},
                              {"non_finite", double(m.nonFinite)},
                              {"gpu_non_finite", double(m.gpuNonFinite)},
                              {"image_fallback_share", imageFallbacks},
                              {"image_non_finite_pixels", double(badPixels)},
                              {"unfinished", double(img.stats.unfinishedRays)}};
                if (smallestSafe == 0.0 && m.fallbackShare == 0.0 && m.gpuFallbackShare == 0.0)
                    smallestSafe = s;
                if (m.fallbackShare > 0.0 || m.gpuFallbackShare > 0.0) smallestSafe = 0.0;
            }
            safe.emplace_back(data, smallestSafe);
        }
        r.findings.push_back(cat(
            basisName, " basis: no evaluation falls back from support ", fmt(safe[0].second),
            " spacings on the Marschner-Lobb grid and from c = ", fmt(safe[1].second),
            " (x the ", k, "th-neighbour distance) on the torso mesh (the smallest safe supports "
            "of the sweep; 0 = none was)."));
    }
    for (const char* data : {"marschner_lobb", "torso"}) {
        const std::string d = data;
        const std::string what = d == "torso" ? "c (x the k-th neighbour distance)" : "support (spacings)";
        r.charts.push_back({"support_fallbacks_" + d + ".png",
                            d + ": share of evaluations that fall back vs " + what, "support",
                            "fallback_share", "series", "data", d, true, false});
        r.charts.push_back({"support_rms_" + d + ".png",
                            d + ": RMS error against the analytic field vs " + what, "support",
                            "rms", "series", "data", d, true, true});
    }
    return r;
}

}  // namespace vmls
