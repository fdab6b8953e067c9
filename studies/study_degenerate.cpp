// Study 2: degenerate neighbourhoods. MLS over samples that do not determine the basis: coplanar
// and collinear sets, duplicated samples (equal or conflicting values), a point with a single
// sample in reach, and values offset by 1e6. For each: the fallbacks, the error against the
// field, and whether any CPU (double) or GPU (float) evaluation is not finite. Then the pivot
// threshold: a sweep over nearly coplanar sets of shrinking thickness shows the error of a too
// small threshold (ill-conditioned fits accepted, float loses the gradient) against a too large
// one (fits that were determined fall back to the constant basis).
#include <algorithm>
#include <cmath>
#include <random>

#include "scene/prepared_scene.h"
#include "scene/tables.h"
#include "core/error.h"
#include "points/octree.h"
#include "reference/mls_reference.h"
#include "render/renderer.h"
#include "studies/study.h"
#include "support/error_measure.h"

namespace vmls {

namespace {

const dvec3 kGradient(2.0, -1.0, 0.5);
double linear(const dvec3& x) { return 1.0 + glm::dot(kGradient, x); }

/// Samples of `field` on a jittered lattice of n^3 (or n^2, n^1 for planar and linear sets) in
/// the unit cube, each with support radius h.
struct Case {
    std::string name;
    PointSet points;
    std::vector<dvec3> queries;
    std::function<double(const dvec3&)> truth;
};

PointSet lattice(int nx, int ny, int nz, double jitter, double thickness, uint32_t seed,
                 double h, double offset) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    PointSet p;
    for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i) {
                dvec3 x(nx > 1 ? double(i) / (nx - 1) : 0.5, ny > 1 ? double(j) / (ny - 1) : 0.5,
                        nz > 1 ? double(k) / (nz - 1) : 0.5);
                const double s = 1.0 / std::max(nx, 1);
                if (nx > 1) x.x += jitter * s * u(rng);
                if (ny > 1) x.y += jitter * s * u(rng);
                if (nz > 1) x.z += jitter * s * u(rng);
                if (nz == 1) x.z += thickness * s * u(rng);
                p.positions.push_back(x);
                p.values.push_back(float(offset + linear(x)));
            }
    p.radii.assign(p.positions.size(), h);
    p.unit = 1.0 / std::max(nx, 1);
    return p;
}

std::vector<dvec3> queriesNear(const PointSet& p, size_t n, double spread, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_int_distribution<size_t> pick(0, p.size() - 1);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<dvec3> out;
    while (out.size() < n) {
        const dvec3 x = p.positions[pick(rng)] + spread * dvec3(u(rng), u(rng), u(rng));
        if (glm::all(glm::greaterThan(x, dvec3(0.15))) && glm::all(glm::lessThan(x, dvec3(0.85))))
            out.push_back(x);
    }
    return out;
}

struct Errors {
    double cpuRms = 0, cpuMax = 0, gpuRms = 0, gpuMax = 0, cpuGradRms = 0, gpuGradRms = 0;
    double cpuFallbacks = 0, gpuFallbacks = 0;
    size_t cpuNonFinite = 0, gpuNonFinite = 0;
};

Errors evaluate(const GpuContext& gpu, const PointSet& p, const std::vector<dvec3>& queries,
                const std::function<double(const dvec3&)>& truth, const ReconstructionParams& params,
                double offset) {
    const RedundantOctree tree = RedundantOctree::build(p);
    const auto g = probeMlsPoints(gpu, p, tree, params, queries);
    Errors e;
    testing::WorstError cpuMax, gpuMax;
    for (size_t i = 0; i < queries.size(); ++i) {
        const FieldSample s = mlsPoints(p, tree, params, queries[i]);
        const double t = truth(queries[i]) + offset;
        const double ce = std::abs(s.value - t), ge = std::abs(double(g[i].valueGradient.x) - t);
        const dvec3 gg(g[i].valueGradient.y, g[i].valueGradient.z, g[i].valueGradient.w);
        e.cpuNonFinite += !(std::isfinite(s.value) && std::isfinite(glm::length(s.gradient)));
        e.gpuNonFinite += !(std::isfinite(ge) && std::isfinite(glm::length(gg)));
        e.cpuRms += ce * ce;
        e.gpuRms += ge * ge;
        cpuMax.add(ce);
        gpuMax.add(ge);
        e.cpuGradRms += glm::dot(s.gradient - kGradient, s.gradient - kGradient);
        e.gpuGradRms += glm::dot(gg - kGradient, gg - kGradient);
        e.cpuFallbacks += s.fallback;
        e.gpuFallbacks += g[i].flags.x != 0u;
    }
    const double n = double(queries.size());
    e.cpuMax = cpuMax.value();
    e.gpuMax = gpuMax.value();
    e.cpuRms = std::sqrt(e.cpuRms / n);
    e.gpuRms = std::sqrt(e.gpuRms / n);
    e.cpuGradRms = std::sqrt(e.cpuGradRms / n);
    e.gpuGradRms = std::sqrt(e.gpuGradRms / n);
    e.cpuFallbacks /= n;
    e.gpuFallbacks /= n;
    return e;
}

StudyTable::Row& addRow(StudyTable& t, const std::string& study, const std::string& name,
                        const std::string& basis, const std::string& series, double x,
                        const Errors& e) {
    StudyTable::Row& row = t.add();
    row.labels = {{"part", study}, {"case", name}, {"basis", basis}, {"series", series}};
    row.values = {{"x", x},
                  {"cpu_fallback_share", e.cpuFallbacks},
                  {"gpu_fallback_share", e.gpuFallbacks},
                  {"cpu_rms", e.cpuRms},
                  {"cpu_max", e.cpuMax},
                  {"gpu_rms", e.gpuRms},
                  {"gpu_max", e.gpuMax},
                  {"cpu_gradient_rms", e.cpuGradRms},
                  {"gpu_gradient_rms", e.gpuGradRms},
                  {"cpu_non_finite", double(e.cpuNonFinite)},
                  {"gpu_non_finite", double(e.gpuNonFinite)}};
    return row;
}

Basis basisOf(const std::string& s) {
    return optionFromString<Basis>(s).value_or(Basis::Linear);
}

}  // namespace

StudyResult studyDegenerate(const StudyContext& c) {
    const StudyParams& p = c.params;
    p.checkKnown({"points", "n", "pivots", "thicknesses", "bases", "noises", "bluntfin_scene"});
    const size_t nq = size_t(p.number("points", 4000));
    const int n = int(p.number("n", 12));
    const std::vector<double> pivots = p.numbers("pivots", {1e-1, 3e-2, 1e-2, 3e-3, 1e-3, 1e-4, 1e-6});
    const std::vector<double> thicknesses = p.numbers("thicknesses", {1e-1, 1e-2, 1e-3, 1e-4});
    const std::vector<std::string> bases = p.strings("bases", {"constant", "linear", "quadratic"});
    const GpuContext& gpu = *c.gpu;
    StudyResult r;
    const double s = 1.0 / n, h = 2.4 * s;

    // 1. The degenerate sets, each basis, the default pivot.
    std::vector<Case> cases;
    {
        Case full{"lattice (control)", lattice(n, n, n, 0.3, 0.0, 1, h, 0.0), {}, linear};
        full.queries = queriesNear(full.points, nq, s, 2);
        cases.push_back(std::move(full));
        Case plane{"coplanar", lattice(n, n, 1, 0.3, 0.0, 3, h, 0.0), {}, linear};
        plane.queries = queriesNear(plane.points, nq, 0.5 * s, 4);
        cases.push_back(std::move(plane));
        Case line{"collinear", lattice(n * 4, 1, 1, 0.3, 0.0, 5, h, 0.0), {}, linear};
        line.queries = queriesNear(line.points, nq, 0.5 * s, 6);
        cases.push_back(std::move(line));
        Case dup{"duplicates", lattice(n, n, n, 0.3, 0.0, 7, h, 0.0), {}, linear};
        const size_t m = dup.points.size();
        for (size_t i = 0; i < m; ++i) {  // every sample twice, the copy 0.01 off in value
            dup.points.positions.push_back(dup.points.positions[i]);
            dup.points.values.push_back(dup.points.values[i] + 0.01f);
            dup.points.radii.push_back(h);
        }
        dup.truth = [](const dvec3& x) { return linear(x) + 0.005; };
        dup.queries = queriesNear(dup.points, nq, s, 8);
        cases.push_back(std::move(dup));
        // Samples 0.2 apart with supports of 0.06: every query (within 0.02 per axis of a
        // sample, so 0.035 away at most) has exactly one sample in reach.
        Case single{"single sample in reach", lattice(6, 6, 6, 0.0, 0.0, 9, 0.06, 0.0), {}, linear};
        single.queries = queriesNear(single.points, nq, 0.02, 10);
        cases.push_back(std::move(single));
        Case big{"values offset by 1e6", lattice(n, n, n, 0.3, 0.0, 11, h, 1e6), {}, linear};
        big.queries = queriesNear(big.points, nq, s, 12);
        cases.push_back(std::move(big));
    }
    for (size_t ci = 0; ci < cases.size(); ++ci) {
        const Case& cs = cases[ci];
        const double offset = cs.name == "values offset by 1e6" ? 1e6 : 0.0;
        for (const std::string& b : bases) {
            ReconstructionParams params;
            params.basis = basisOf(b);
            params.gradient = Gradient::Approximate;
            const Errors e = evaluate(gpu, cs.points, cs.queries, cs.truth, params, offset);
            addRow(r.table, "cases", cs.name, b, b, double(ci), e);
            if (b == "linear")
                r.findings.push_back(cat(
                    cs.name, ", linear basis: ", fmt(100.0 * e.cpuFallbacks), "% of evaluations fall back (GPU ",
                    fmt(100.0 * e.gpuFallbacks), "%), RMS error ", fmt(e.cpuRms), " (GPU ", fmt(e.gpuRms),
                    ", max ", fmt(e.gpuMax), "), gradient RMS error ", fmt(e.cpuGradRms), " (GPU ",
                    fmt(e.gpuGradRms), "); ", e.cpuNonFinite + e.gpuNonFinite, " non-finite."));
        }
    }

    // 2. The pivot threshold on nearly coplanar sets (linear basis). The relative pivot of Eq. 20
    // is scale-invariant per axis, so a thin layer along an axis stays well determined; a layer
    // across the axes, here the plane x + y + z = 1.5 of thickness t spacings, makes the third
    // column nearly a combination of the others (pivot ~ t^2). Values carry noise of relative
    // size `noise` (0: only their float rounding). Queries lie in the layer.
    const std::vector<double> noises = p.numbers("noises", {0.0, 1e-3});
    const dvec3 normal = glm::normalize(dvec3(1.0));
    const dvec3 e1 = glm::normalize(dvec3(1.0, -1.0, 0.0)), e2 = glm::cross(normal, e1);
    for (double noise : noises)
        for (double t : thicknesses) {
            std::mt19937 rng(13);
            std::uniform_real_distribution<double> u(-1.0, 1.0);
            PointSet layer;
            const int m = 2 * n;
            for (int j = 0; j < m; ++j)
                for (int i = 0; i < m; ++i) {
                    const dvec3 x = dvec3(0.5) + (double(i) / (m - 1) - 0.5 + 0.3 * s * u(rng)) * e1 +
                                    (double(j) / (m - 1) - 0.5 + 0.3 * s * u(rng)) * e2 +
                                    t * s * u(rng) * normal;
                    layer.positions.push_back(x);
                    layer.values.push_back(float(linear(x) + noise * u(rng)));
                }
            layer.radii.assign(layer.positions.size(), h);
            layer.unit = s;
            std::vector<dvec3> queries;
            std::uniform_real_distribution<double> a(-0.3, 0.3);
            for (size_t q = 0; q < nq; ++q) queries.push_back(dvec3(0.5) + a(rng) * e1 + a(rng) * e2);
            for (double pivot : pivots) {
                ReconstructionParams params;
                params.pivot = pivot;
                const Errors e = evaluate(gpu, layer, queries, linear, params, 0.0);
                StudyTable::Row& row = addRow(r.table, "pivot", cat("layer ", t, ", noise ", noise),
                                              "linear", cat("thickness ", fmt(t), " spacings"),
                                              pivot, e);
                row.labels.emplace_back("noise", cat(noise));
                row.values.insert(row.values.end(),
                                  {{"pivot", pivot}, {"thickness", t}});
            }
        }
    // 3. The pivot on real ill-shaped neighbourhoods: the blunt fin's samples with balls, whose
    // neighbourhoods in the 100:1 boundary-layer cells are nearly flat. GPU (float) against CPU
    // (double) over the same points: where a fit is accepted but ill-conditioned they part.
    const auto finScene = p.path("bluntfin_scene", "../../scenes/bluntfin_balls.toml");
    if (!finScene.empty() && std::filesystem::exists(finScene)) {
        Prepared fin = prepare(finScene, {}, false);
        const IrregularVolume& v = *fin.irregular;
        const double range = fin.grid.maxValue - fin.grid.minValue;
        const std::vector<dvec3> queries = pointsInTets(v.mesh, nq, 15);
        for (double pivot : pivots) {
            ReconstructionParams params = fin.scene.reconstruction;
            params.pivot = pivot;
            const auto g = probeMlsPoints(gpu, v.points, v.octree, params, queries);
            testing::WorstError worst;
            double sq = 0.0;
            size_t fallbacks = 0, nonFinite = 0;
            for (size_t i = 0; i < queries.size(); ++i) {
                const FieldSample ref = mlsPoints(v.points, v.octree, params, queries[i]);
                const double d = std::abs(double(g[i].valueGradient.x) - ref.value) / range;
                nonFinite += !std::isfinite(g[i].valueGradient.x) || !std::isfinite(ref.value);
                fallbacks += ref.fallback;
                worst.add(d);
                sq += d * d;
            }
            StudyTable::Row& row = r.table.add();
            row.labels = {{"part", "bluntfin"}, {"case", "blunt fin, balls"}, {"basis", "linear"},
                          {"series", "blunt fin with balls"}};
            row.values = {{"x", pivot},
                          {"pivot", pivot},
                          {"cpu_fallback_share", double(fallbacks) / double(queries.size())},
                          {"gpu_vs_cpu_max", worst.value()},
                          {"gpu_vs_cpu_rms", std::sqrt(sq / double(queries.size()))},
                          {"cpu_non_finite", double(nonFinite)},
                          {"gpu_non_finite", 0.0}};
            if (pivot == 1e-2 || pivot == 1e-3)
                r.findings.push_back(cat("blunt fin with balls, pivot ", fmt(pivot), ": ",
                                         fmt(100.0 * double(fallbacks) / double(queries.size())),
                                         "% fall back; GPU (float) vs CPU (double) max ",
                                         fmt(worst.value()), " of the range (RMS ",
                                         fmt(std::sqrt(sq / double(queries.size()))), ")."));
        }
        r.charts.push_back({"degenerate_pivot_bluntfin.png",
                            "Blunt fin with balls: GPU vs CPU max difference (share of the range) "
                            "vs the pivot", "pivot", "gpu_vs_cpu_max", "series", "part", "bluntfin",
                            true, true});
    }
    for (double noise : noises) {
        const std::string tag = noise == 0.0 ? "float rounding only" : cat("value noise ", fmt(noise));
        const std::string file = noise == 0.0 ? "exact" : "noisy";
        r.charts.push_back({"degenerate_pivot_gradient_" + file + ".png",
                            "Tilted thin layers (" + tag + "): GPU gradient RMS error vs the pivot",
                            "pivot", "gpu_gradient_rms", "series", "noise", cat(noise), true, true});
        r.charts.push_back({"degenerate_pivot_fallbacks_" + file + ".png",
                            "Tilted thin layers (" + tag + "): share of GPU fallbacks vs the pivot",
                            "pivot", "gpu_fallback_share", "series", "noise", cat(noise), true, false});
    }
    return r;
}

}  // namespace vmls
