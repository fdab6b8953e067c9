// The benchmark runner. Each configuration is rendered on the GPU (untimed warm-up renders, then
// `repeats` timed ones whose median GPU time is reported) and compared with the ground truth of
// the same reconstruction (the truth scheme at the scene's truth step) and, where the scene has
// one, with the analytic truth (the Marschner-Lobb function integrated the same way).
#include "app/bench.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <memory>
#include <optional>
#include <iostream>
#include <random>
#include <sstream>

#include "core/error.h"
#include "core/progress.h"
#include "io/bench_file.h"
#include "io/image_compare.h"
#include "io/image_io.h"
#include "render/scene_renderer.h"
#include "scene/auto_scheme.h"
#include "scene/prepared_scene.h"
#include "scene/grid_loading.h"
#include "scene/tables.h"

namespace fs = std::filesystem;

namespace vmls {
namespace {

/// One measured configuration: a row of bench.csv.
struct Row {
    std::string scene, grid, dims, reconstruction, scheme;
    std::string subdivision;  // adaptive: bisection or predicted
    double step = 0.0, lMin = 0.0, lMax = 0.0, epsilon = 0.0;
    uint64_t evaluations = 0, fallbacks = 0, rays = 0;
    double gpuMs = 0.0, gpuMsMin = 0.0, gpuMsMax = 0.0, tableMs = 0.0;
    double rmse = NAN, maxAbs = NAN;                  // against the reconstruction's ground truth
    double rmseAnalytic = NAN, maxAbsAnalytic = NAN;  // against the analytic truth
    std::string device;
    double autoTarget = NAN;                          // scheme = "auto": its target_rmse
    std::shared_ptr<const AutoChoice> autoChoice;     // and what it chose

    bool adaptive() const {
        return autoChoice ? autoChoice->chosen.scheme == Scheme::Adaptive
                          : scheme == toString(Scheme::Adaptive);
    }
};

std::string num(double v) {
    if (std::isnan(v)) return "";
    std::ostringstream s;
    s << std::setprecision(6) << v;
    return s.str();
}

std::string fixed(double v, int digits) {
    if (std::isnan(v)) return "-";
    std::ostringstream s;
    s << std::fixed << std::setprecision(digits) << v;
    return s.str();
}

std::string sci(double v) {
    if (std::isnan(v)) return "-";
    std::ostringstream s;
    s << std::scientific << std::setprecision(2) << v;
    return s.str();
}

/// A reconstruction of the quality study.
struct QualityConfig {
    std::string name;
    ReconstructionParams params;
};

/// Trilinear and B-spline, then MLS with each weight, basis and support of the study.
std::vector<QualityConfig> qualityConfigs(const BenchQuality& q) {
    std::vector<QualityConfig> configs;
    for (Method m : {Method::Trilinear, Method::Bspline}) {
        ReconstructionParams p;
        p.method = m;
        configs.push_back({std::string(toString(m)), p});
    }
    for (Weight w : q.weights)
        for (Basis b : q.bases)
            for (double h : q.supports) {
                ReconstructionParams p;
                p.basis = b;
                p.weight = w;
                p.support = h;
                configs.push_back({cat("mls ", toString(b), " ", toString(w)), p});
            }
    return configs;
}

/// The errors of a reconstruction at `points` against the analytic Marschner-Lobb function.
struct QualityErrors {
    double rms = 0.0;    // of the value
    double worst = 0.0;  // largest value error
    double angle = NAN;  // mean angle between the gradients, degrees
    double share = 0.0;  // of the points that fell back
};

QualityErrors qualityErrors(const RegularGrid& grid, const ReconstructionParams& params,
                            const std::vector<dvec3>& points) {
    double sum2 = 0.0, worst = 0.0, angles = 0.0;
    uint64_t angleCount = 0, fallbacks = 0;
    for (const dvec3& x : points) {
        FieldSample s = reconstruct(grid, params, x);
        double e = s.value - marschnerLobb(x);
        sum2 += e * e;
        worst = std::max(worst, std::abs(e));
        fallbacks += s.fallback ? 1 : 0;
        dvec3 g = marschnerLobbGradient(x);
        double lg = glm::length(g), ls = glm::length(s.gradient);
        if (lg > 1e-9 && ls > 1e-12) {
            double cosine = std::clamp(glm::dot(g, s.gradient) / (lg * ls), -1.0, 1.0);
            angles += std::acos(cosine) * 180.0 / 3.14159265358979323846;
            ++angleCount;
        }
    }
    return {std::sqrt(sum2 / double(points.size())), worst,
            angleCount ? angles / double(angleCount) : NAN,
            double(fallbacks) / double(points.size())};
}

/// A GPU render of one configuration with its timing.
struct Measured {
    Image image;
    RenderStats stats;
    double tableMs = 0.0;
    std::vector<double> ms;
};

class BenchRunner {
public:
    BenchRunner(const BenchOptions& options, const BenchFile& bench)
        : m_options(options), m_bench(bench), m_ctx(options.gpu) {}

    int run() {
        fs::create_directories(m_options.out);
        size_t total = 0;
        for (const auto& s : m_bench.scenes)
            total += s.reconstructions.size() * (1 + s.standardSteps.size() +
                                                 s.adaptive.size() * s.subdivisions.size() +
                                                 s.autoTargets.size()) +
                     (s.analytic ? 1 : 0);
        m_total = total;
        double start = nowMs();
        for (const auto& scene : m_bench.scenes) runScene(scene);
        if (!m_bench.scenes.empty()) {
            writeCsv();
            writeTable1();
            writeAuto();
        }
        if (m_bench.quality.enabled) runQuality();
        std::cout << "bench: " << m_done << " renders in " << fixed((nowMs() - start) / 1000.0, 1)
                  << " s on " << m_device << "; results in " << m_options.out.string() << "\n";
        if (m_options.charts) plot();
        if (m_ctx.validation().errors + m_ctx.validation().warnings > 0)
            fail("the Vulkan validation layer reported ", m_ctx.validation().errors.load(),
                 " errors and ", m_ctx.validation().warnings.load(), " warnings");
        return 0;
    }

private:
    const BenchOptions& m_options;
    const BenchFile& m_bench;
    GpuContext m_ctx;
    std::vector<Row> m_rows;
    size_t m_total = 0, m_done = 0;
    std::string m_device = "?";

    std::vector<std::string> sceneSets(const BenchScene& scene) const {
        std::vector<std::string> sets = scene.sets;
        sets.push_back(cat("camera.width=", m_bench.size));
        sets.push_back(cat("camera.height=", m_bench.size));
        return sets;
    }

    Measured measure(const BenchScene& scene, const std::vector<std::string>& sets, bool truth,
                     Prepared* preparedOut = nullptr) {
        Prepared p = prepare(scene.file, sets, truth);
        resolveAutoScheme(p, m_ctx, true);  // scheme = "auto": its pilot, not timed
        Measured m;
        PreintTables tables = buildTables(p, m.tableMs);
        CameraBasis camera = makeCameraBasis(p.scene.camera);
        SceneRenderer renderer(m_ctx, p.renderInputs(), tables);
        // The ground truth is rendered once: it is not timed.
        const uint32_t warmup = truth ? 0 : m_bench.warmup;
        const uint32_t repeats = truth ? 1 : m_bench.repeats;
        for (uint32_t i = 0; i < warmup; ++i) renderer.render(camera);
        Rendering last;
        for (uint32_t i = 0; i < repeats; ++i) {
            last = renderer.render(camera);
            if (last.stats.unfinishedRays > 0)
                fail(scene.name, ": ", last.stats.unfinishedRays, " rays did not finish");
            m.ms.push_back(last.stats.renderMs);
        }
        for (const vec4& v : last.image.pixels)
            if (!std::isfinite(v.x + v.y + v.z + v.w))
                fail(scene.name, ": a non-finite pixel; this is a bug, please report it");
        m.image = std::move(last.image);
        m.stats = last.stats;
        m_device = m.stats.device;
        if (preparedOut) *preparedOut = std::move(p);
        return m;
    }

    Row rowOf(const BenchScene& scene, const Prepared& p, const std::string& reconstruction,
              const Measured& m) {
        Row r;
        r.scene = scene.name;
        if (p.irregular && !p.irregular->fromGrid) {
            const TetMesh& m = p.irregular->mesh;
            r.grid = m.scattered() ? "points" : "tetrahedral";
            r.dims = m.scattered() ? cat(m.points.size(), " points") : cat(m.tets.size(), " tets");
        } else {
            r.grid = "regular";
            r.dims = cat(p.grid.dims.x, "x", p.grid.dims.y, "x", p.grid.dims.z);
        }
        r.reconstruction = reconstruction;
        const IntegrationParams& integration = p.scene.integration;
        r.scheme = std::string(toString(integration.scheme));
        if (integration.scheme == Scheme::Adaptive) {
            r.lMin = integration.lMin;
            r.lMax = integration.lMax;
            r.epsilon = integration.epsilon;
            r.subdivision = std::string(toString(integration.subdivision));
        } else {
            r.step = integration.standardStep();
        }
        r.evaluations = m.stats.mlsEvaluations;
        r.fallbacks = m.stats.fallbacks;
        r.rays = m.stats.rays;
        std::vector<double> ms = m.ms;
        std::sort(ms.begin(), ms.end());
        r.gpuMs = ms[ms.size() / 2];
        r.gpuMsMin = ms.front();
        r.gpuMsMax = ms.back();
        r.tableMs = m.tableMs;
        r.device = m.stats.device;
        if (p.autoChoice) {
            r.scheme = std::string(toString(Scheme::Auto));
            r.autoTarget = p.autoChoice->targetRmse;
            r.autoChoice = p.autoChoice;
        }
        return r;
    }

    void report(const Row& r, const std::string& what) {
        ++m_done;
        std::cout << "[" << m_done << "/" << m_total << "] " << r.scene << ", " << r.reconstruction
                  << ", " << what << ": " << fixed(r.gpuMs, 1) << " ms, " << r.evaluations
                  << " evaluations, rmse " << sci(r.rmse)
                  << (std::isnan(r.rmseAnalytic) ? "" : cat(", vs analytic ", sci(r.rmseAnalytic)))
                  << std::endl;
    }

    void runScene(const BenchScene& scene) {
        const std::vector<std::string> base = sceneSets(scene);
        std::optional<Image> analytic;
        if (scene.analytic) analytic = runAnalytic(scene, base);
        for (const std::string& rec : scene.reconstructions)
            runReconstruction(scene, rec, base, analytic);
    }

    // The analytic truth of the scene at its truth step: a row of its own, and the image every
    // later configuration is also compared with.
    Image runAnalytic(const BenchScene& scene, const std::vector<std::string>& base) {
        std::vector<std::string> sets = base;
        sets.push_back("reconstruction.method=analytic");
        sets.push_back(cat("integration.truth_step=", scene.truthStep));
        Prepared p;
        Measured m = measure(scene, sets, true, &p);
        Row r = rowOf(scene, p, "analytic", m);
        r.rmse = r.rmseAnalytic = 0.0;
        r.maxAbs = r.maxAbsAnalytic = 0.0;
        m_rows.push_back(r);
        report(r, cat("analytic truth, step ", scene.truthStep));
        writeExr(m_options.out / cat(scene.name, "_analytic_truth.exr"), m.image);
        return std::move(m.image);
    }

    // One reconstruction of the scene: its ground truth, then each standard step and each
    // adaptive configuration of the sweep against it.
    void runReconstruction(const BenchScene& scene, const std::string& recName,
                           const std::vector<std::string>& base,
                           const std::optional<Image>& analytic) {
        const auto& rec = *std::find_if(m_bench.reconstructions.begin(),
                                        m_bench.reconstructions.end(),
                                        [&](auto& r) { return r.name == recName; });
        std::vector<std::string> sets = base;
        sets.insert(sets.end(), rec.sets.begin(), rec.sets.end());
        // The ground truth of this reconstruction.
        Image truth;
        {
            std::vector<std::string> t = sets;
            t.push_back(cat("integration.truth_step=", scene.truthStep));
            Prepared p;
            Measured m = measure(scene, t, true, &p);
            Row r = rowOf(scene, p, rec.name, m);
            r.rmse = r.maxAbs = 0.0;
            compareTo(analytic, m.image, r);
            m_rows.push_back(r);
            report(r, cat("ground truth, step ", scene.truthStep));
            writeExr(m_options.out / cat(scene.name, "_", rec.name, "_truth.exr"), m.image);
            truth = std::move(m.image);
        }
        // One timed configuration: the reconstruction's overrides plus `integration`.
        auto configuration = [&](std::vector<std::string> integration, const std::string& what) {
            std::vector<std::string> t = sets;
            t.insert(t.end(), integration.begin(), integration.end());
            Prepared p;
            Measured m = measure(scene, t, false, &p);
            Row r = rowOf(scene, p, rec.name, m);
            ImageDiff d = compareImages(m.image, truth);
            r.rmse = d.rmse;
            r.maxAbs = d.maxAbs;
            compareTo(analytic, m.image, r);
            m_rows.push_back(r);
            report(r, what);
        };
        for (double step : scene.standardSteps)
            configuration({"integration.scheme=standard", cat("integration.step=", step)},
                          cat("standard, step ", step));
        for (const BenchAdaptive& a : scene.adaptive)
            for (Subdivision sub : scene.subdivisions)
                configuration({"integration.scheme=adaptive", cat("integration.l_min=", a.lMin),
                               cat("integration.l_max=", a.lMax),
                               cat("integration.epsilon=", a.epsilon),
                               cat("integration.subdivision=", toString(sub))},
                              cat("adaptive (", toString(sub), "), l_min ", a.lMin, ", l_max ",
                                  a.lMax, ", eps ", a.epsilon));
        // The pilot's truth is the bench's: the same truth step.
        for (double target : scene.autoTargets)
            configuration({"integration.scheme=auto", cat("integration.target_rmse=", target),
                           cat("integration.truth_step=", scene.truthStep)},
                          cat("auto, target ", target));
    }

    static void compareTo(const std::optional<Image>& analytic, const Image& image, Row& r) {
        if (!analytic) return;
        ImageDiff d = compareImages(image, *analytic);
        r.rmseAnalytic = d.rmse;
        r.maxAbsAnalytic = d.maxAbs;
    }

    void writeCsv() const {
        const fs::path path = m_options.out / "bench.csv";
        std::ofstream f(path);
        f << "scene,grid,dims,reconstruction,scheme,subdivision,step,l_min,l_max,epsilon,width,height,"
             "evaluations,evaluations_per_ray,fallbacks,gpu_ms,gpu_ms_min,gpu_ms_max,fps,table_ms,"
             "rmse,max_abs,rmse_analytic,max_abs_analytic,device\n";
        for (const Row& r : m_rows) {
            const bool adaptive = r.adaptive();
            f << r.scene << "," << r.grid << "," << r.dims << "," << r.reconstruction << ","
              << r.scheme << "," << r.subdivision << "," << (adaptive ? "" : num(r.step)) << ","
              << (adaptive ? num(r.lMin) : "") << "," << (adaptive ? num(r.lMax) : "") << ","
              << (adaptive ? num(r.epsilon) : "") << "," << m_bench.size << "," << m_bench.size
              << "," << r.evaluations << "," << num(double(r.evaluations) / double(r.rays)) << ","
              << r.fallbacks << "," << num(r.gpuMs) << "," << num(r.gpuMsMin) << ","
              << num(r.gpuMsMax) << "," << num(1000.0 / r.gpuMs) << "," << num(r.tableMs) << ","
              << num(r.rmse) << "," << num(r.maxAbs) << "," << num(r.rmseAnalytic) << ","
              << num(r.maxAbsAnalytic) << ",\"" << r.device << "\"\n";
        }
        std::cout << "wrote " << path.string() << "\n";
    }

    /// The standard scheme's cost at the given RMSE, interpolated log-log between the two steps
    /// of the sweep that bracket it; NaN outside the sweep.
    static double costAtRmse(std::vector<const Row*> standard, double rmse, bool time) {
        std::sort(standard.begin(), standard.end(),
                  [](auto* a, auto* b) { return a->step > b->step; });  // RMSE falling
        for (size_t i = 0; i + 1 < standard.size(); ++i) {
            const Row* a = standard[i];
            const Row* b = standard[i + 1];
            if (!(a->rmse >= rmse && rmse >= b->rmse && a->rmse > b->rmse)) continue;
            const double s = std::log(rmse / a->rmse) / std::log(b->rmse / a->rmse);
            const double ca = time ? a->gpuMs : double(a->evaluations);
            const double cb = time ? b->gpuMs : double(b->evaluations);
            return std::exp(std::log(ca) + s * (std::log(cb) - std::log(ca)));
        }
        return NAN;
    }

    /// "Device: ..., images ..., GPU time the median of ...": the start of a table's preamble.
    std::string devicePreamble() const {
        return cat("Device: ", m_device, ". Images ", m_bench.size, "x", m_bench.size,
                   ", GPU time the median of ", m_bench.repeats, " after ", m_bench.warmup,
                   " warm-up render(s)");
    }

    /// The paper's Table 1 per scene, reconstruction and subdivision: the first adaptive
    /// configuration (the paper's parameters) against the standard scheme at the same RMSE,
    /// interpolated between the steps of the sweep, and against the largest step of at most
    /// that RMSE; and the adaptive configuration of the sweep with the lowest time ratio at
    /// equal RMSE (the standard scheme too is a sweep, of which the best step is found).
    void writeTable1() const {
        const fs::path path = m_options.out / "table1.md";
        std::ofstream f(path);
        f << "# Adaptive vs standard preintegration at equal accuracy (Table 1)\n\n"
          << devicePreamble() << ". RMSE over premultiplied RGB against the ground truth of the "
             "same reconstruction (step in the `truth` rows of bench.csv). Lengths in units of "
             "the smallest grid spacing. *At equal RMSE*: the standard scheme's evaluations and "
             "time interpolated log-log between the two steps of the sweep whose RMSE brackets "
             "the adaptive one (ratios below 1: adaptive is cheaper). *Matched step*: the "
             "largest step of the sweep whose RMSE is at most the adaptive scheme's. *Best "
             "setting*: of the scene's adaptive configurations (bench.csv), the one with the "
             "lowest time ratio at equal RMSE, as the paper chose its parameters per data set.\n\n"
          << "| Data set | Grid | Size | Reconstruction | Subdivision | FPS std | FPS adapt | "
             "Evaluations std | Evaluations adapt | l_min/l_max | eps | RMSE adapt | Evaluations "
             "adapt/std at equal RMSE | Time adapt/std at equal RMSE | Matched step (RMSE) | "
             "Evaluations, time adapt/std at it | Best setting (RMSE) | Evaluations, time "
             "adapt/std at equal RMSE, best setting |\n"
          << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
        for (const BenchScene& scene : m_bench.scenes) {
            for (const std::string& rec : scene.reconstructions)
            for (Subdivision sub : scene.subdivisions) {
                std::vector<const Row*> standard, adaptives;
                for (const Row& r : m_rows) {
                    if (r.scene != scene.name || r.reconstruction != rec) continue;
                    if (r.scheme == toString(Scheme::Adaptive) && r.subdivision == toString(sub))
                        adaptives.push_back(&r);
                    if (r.scheme == toString(Scheme::Standard)) standard.push_back(&r);
                }
                if (adaptives.empty() || standard.empty()) continue;
                const Row* adaptive = adaptives.front();
                const Row* best = nullptr;
                double bestRatio = NAN;
                for (const Row* a : adaptives) {
                    const double ratio = a->gpuMs / costAtRmse(standard, a->rmse, true);
                    if (!std::isnan(ratio) && (!best || ratio < bestRatio)) {
                        best = a;
                        bestRatio = ratio;
                    }
                }
                const Row* match = nullptr;
                for (const Row* s : standard)
                    if (s->rmse <= adaptive->rmse && (!match || s->step > match->step)) match = s;
                const bool matched = match != nullptr;
                if (!match)
                    match = *std::min_element(standard.begin(), standard.end(),
                                              [](auto* a, auto* b) { return a->step < b->step; });
                const double evalsEqual = costAtRmse(standard, adaptive->rmse, false);
                const double msEqual = costAtRmse(standard, adaptive->rmse, true);
                f << "| " << scene.name << " | " << adaptive->grid << " | " << adaptive->dims
                  << " | " << rec << " | " << toString(sub) << " | "
                  << (std::isnan(msEqual) ? "-" : fixed(1000.0 / msEqual, 2)) << " | "
                  << fixed(1000.0 / adaptive->gpuMs, 2) << " | "
                  << (std::isnan(evalsEqual) ? "-" : fixed(evalsEqual, 0)) << " | "
                  << adaptive->evaluations << " | " << num(adaptive->lMin) << "/"
                  << num(adaptive->lMax) << " | " << num(adaptive->epsilon) << " | "
                  << sci(adaptive->rmse) << " | "
                  << fixed(double(adaptive->evaluations) / evalsEqual, 2) << " | "
                  << fixed(adaptive->gpuMs / msEqual, 2) << " | " << num(match->step) << " ("
                  << sci(match->rmse)
                  << (matched ? "" : ", none of the sweep reached the adaptive RMSE") << ") | "
                  << fixed(double(adaptive->evaluations) / double(match->evaluations), 2) << ", "
                  << fixed(adaptive->gpuMs / match->gpuMs, 2) << " | ";
                if (best)
                    f << num(best->lMin) << "/" << num(best->lMax) << "/" << num(best->epsilon)
                      << " (" << sci(best->rmse) << ") | "
                      << fixed(double(best->evaluations) /
                                   costAtRmse(standard, best->rmse, false), 2)
                      << ", " << fixed(bestRatio, 2) << " |\n";
                else
                    f << "- | - |\n";
            }
        }
        std::cout << "wrote " << path.string() << "\n";
    }

    /// scheme = "auto" per scene, reconstruction and target: its choice, RMSE and time against
    /// the cheapest configuration of the sweep that meets the target; and the pilot's RMSE of
    /// every candidate the sweep also rendered against the RMSE at full size.
    void writeAuto() const {
        if (std::none_of(m_rows.begin(), m_rows.end(), [](const Row& r) { return r.autoChoice; }))
            return;
        const fs::path path = m_options.out / "auto.md";
        std::ofstream f(path);
        auto describe = [](const Row& r) {
            return r.adaptive() ? cat("adaptive ", num(r.lMin), "/", num(r.lMax), "/", num(r.epsilon),
                                      r.subdivision == "predicted" ? " predicted" : "")
                                : cat("standard ", num(r.step));
        };
        auto same = [](const Row& r, const IntegrationParams& c) {
            if (r.autoChoice) return false;
            if (c.scheme == Scheme::Adaptive)
                return r.scheme == toString(Scheme::Adaptive) &&
                       r.subdivision == toString(c.subdivision) &&
                       std::abs(r.lMin - c.lMin) <= 1e-9 * c.lMin &&
                       std::abs(r.lMax - c.lMax) <= 1e-9 * c.lMax &&
                       std::abs(r.epsilon - c.epsilon) <= 1e-9 * c.epsilon;
            return r.scheme == toString(Scheme::Standard) && std::abs(r.step - c.step) <= 1e-9 * c.step;
        };
        f << "# scheme = \"auto\" against the bench sweep\n\n"
          << devicePreamble() << "; the pilot is not timed in it (its host time is the pilot "
             "column). RMSE over premultiplied RGB against the ground truth of the same "
             "reconstruction. Configurations as scheme l_min/l_max/epsilon or standard step, in "
             "units. *Cheapest of the sweep*: the configuration of the standard and adaptive "
             "sweep with the least GPU time whose RMSE is at most the target.\n\n"
          << "| Scene | Reconstruction | Target | Auto choice | Pilot | Pilot RMSE | RMSE | GPU ms | "
             "Cheapest of the sweep | its RMSE | its GPU ms | Time auto/cheapest | RMSE <= "
             "target | Time <= 1.5x |\n"
          << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
        for (const Row& a : m_rows) {
            if (!a.autoChoice) continue;
            const AutoChoice& c = *a.autoChoice;
            const Row* cheapest = nullptr;
            for (const Row& r : m_rows)
                if (!r.autoChoice && r.scene == a.scene && r.reconstruction == a.reconstruction &&
                    r.scheme != toString(Scheme::Truth) && r.rmse <= a.autoTarget &&
                    (!cheapest || r.gpuMs < cheapest->gpuMs))
                    cheapest = &r;
            const double ratio = cheapest ? a.gpuMs / cheapest->gpuMs : NAN;
            f << "| " << a.scene << " | " << a.reconstruction << " | " << num(a.autoTarget) << " | "
              << describe(a) << (c.met ? "" : " (none met)") << " | " << c.pilotWidth << "x"
              << c.pilotHeight << ", " << c.candidates.size() << " candidates, "
              << fixed(c.pilotMs, 0) << " ms | " << sci(c.pilotRmse) << " | " << sci(a.rmse)
              << " | " << fixed(a.gpuMs, 1) << " | "
              << (cheapest ? describe(*cheapest) : "none meets the target") << " | "
              << (cheapest ? sci(cheapest->rmse) : "-") << " | "
              << (cheapest ? fixed(cheapest->gpuMs, 1) : "-") << " | " << fixed(ratio, 2) << " | "
              << (a.rmse <= a.autoTarget ? "yes" : "**no**") << " | "
              << (std::isnan(ratio) ? "-" : ratio <= 1.5 ? "yes" : "**no**") << " |\n";
        }
        f << "\n## The pilot's RMSE against the full-size RMSE\n\n"
          << "Every candidate of the pilots that the sweep rendered too. A full/pilot ratio above "
             "1 means the pilot underestimated the error; candidates qualify at pilot RMSE <= "
          << kAutoMargin << " x the target.\n\n"
          << "| Scene | Reconstruction | Candidate | Pilot RMSE | Full-size RMSE | Full/pilot |\n"
          << "|---|---|---|---|---|---|\n";
        for (const Row& a : m_rows) {
            if (!a.autoChoice) continue;
            for (const AutoCandidate& c : a.autoChoice->candidates)
                for (const Row& r : m_rows)
                    if (r.scene == a.scene && r.reconstruction == a.reconstruction &&
                        same(r, c.integration)) {
                        f << "| " << a.scene << " | " << a.reconstruction << " | " << c.label()
                          << " | " << sci(c.rmse) << " | " << sci(r.rmse) << " | "
                          << fixed(r.rmse / c.rmse, 2) << " |\n";
                        break;
                    }
        }
        std::cout << "wrote " << path.string() << "\n";
    }

    /// Value and gradient errors of each reconstruction against the analytic Marschner-Lobb
    /// function at random points of the 41^3 grid's box (CPU, double precision).
    void runQuality() const {
        const BenchQuality& q = m_bench.quality;
        VolumeParams desc;  // the default volume: Marschner-Lobb 41^3 on [-1, 1]^3
        RegularGrid grid = loadRegularGrid(desc, m_bench.file);
        std::mt19937 rng(q.seed);
        std::uniform_real_distribution<double> u(-1.0, 1.0);
        std::vector<dvec3> points(q.points);
        for (auto& x : points) x = dvec3(u(rng), u(rng), u(rng));

        const std::vector<QualityConfig> configs = qualityConfigs(q);
        const fs::path csv = m_options.out / "quality.csv";
        const fs::path md = m_options.out / "quality.md";
        std::ofstream c(csv), t(md);
        c << "method,basis,weight,support,points,rms_value_error,max_value_error,"
             "mean_gradient_angle_deg,fallback_share\n";
        t << "# Reconstruction quality on Marschner-Lobb 41^3\n\n"
          << q.points << " uniform random points in [-1, 1]^3, against the analytic function; "
          << "CPU reference in double precision, approximate MLS gradients (Eq. 10; the constant "
             "basis uses its analytic gradient).\n\n"
          << "| Reconstruction | Support | RMS value error | Max value error | Mean gradient "
             "angle error (deg) | Fallbacks |\n|---|---|---|---|---|---|\n";
        Progress progress("reconstruction quality", double(configs.size()));
        for (size_t ci = 0; ci < configs.size(); ++ci) {
            const QualityConfig& config = configs[ci];
            const bool mls = config.params.method == Method::Mls;
            const auto [rms, worst, angle, share] = qualityErrors(grid, config.params, points);
            c << toString(config.params.method) << ","
              << (mls ? std::string(toString(config.params.basis)) : "") << ","
              << (mls ? std::string(toString(config.params.weight)) : "") << ","
              << (mls ? num(config.params.support) : "") << "," << points.size() << ","
              << num(rms) << "," << num(worst) << "," << num(angle) << "," << num(share) << "\n";
            t << "| " << config.name << " | " << (mls ? num(config.params.support) : "-") << " | "
              << sci(rms) << " | " << sci(worst) << " | " << fixed(angle, 2) << " | "
              << fixed(100.0 * share, 2) << "% |\n";
            progress.update(double(ci + 1));
        }
        progress.finish();
        std::cout << "wrote " << csv.string() << " and " << md.string() << "\n";
    }

    void plot() const {
        const fs::path script = fs::path(VMLS_SOURCE_DIR) / "bench" / "plot_bench.py";
        // Run by its #!/usr/bin/python3 line: Debian's python3-matplotlib lives there.
        const std::string cmd = cat("\"", script.string(), "\" \"", m_options.out.string(), "\"");
        std::cout.flush();
        if (std::system(cmd.c_str()) != 0)
            std::cout << "bench: charts not drawn (" << cmd << " failed; it needs python3 with "
                      << "matplotlib: apt-get install python3-matplotlib)\n";
    }
};

}  // namespace

int runBench(const BenchOptions& options) {
    BenchFile bench = loadBenchFile(options.file, options.quick);
    return BenchRunner(options, bench).run();
}

}  // namespace vmls
