// Study "lmax" (Sec. 6: "a too-large value for l_max can cause the adaptive integration scheme to
// entirely miss extrema"): l_max swept at a fixed l_min on data with thin features, for both
// gradients of the extremum test (Eq. 18); the error against the truth and the share of
// isosurface crossings the adaptive scheme misses.
#include <algorithm>
#include <cmath>
#include <map>

#include "core/error.h"
#include "io/scene_file.h"
#include "studies/study.h"
#include "studies/sweep.h"
#include "support/error_measure.h"

namespace vmls {

namespace {

struct LMaxPoint {
    double lMax = 0, rmse = 0, rmseRecon = 0, missed = 0, evaluations = 0;
};

}  // namespace

StudyResult studyLMax(const StudyContext& c) {
    const StudyParams& p = c.params;
    p.checkKnown({"scenes", "iso_sets", "l_max", "l_min", "epsilon", "gradients", "size",
                  "truth_step", "iso_alpha", "max_missed"});
    const std::vector<std::filesystem::path> scenes =
        sweepScenes(p, "scenes", {"../../scenes/marschner_lobb.toml"});
    const std::vector<std::string> isoSets = p.strings("iso_sets", {});
    if (isoSets.size() != scenes.size())
        fail(p.file.string(), ": [study] iso_sets needs one entry per scene (", scenes.size(),
             "), the overrides of a transfer function that is zero except the isosurfaces");
    std::vector<double> lMaxes = p.numbers("l_max", {1, 2, 4, 8, 16, 32});
    std::sort(lMaxes.begin(), lMaxes.end());
    const double lMin = p.number("l_min", 0.16);
    const double epsilon = p.number("epsilon", 0.03);
    const std::vector<std::string> gradients =
        p.strings("gradients", {"approximate", "analytic"});
    const uint32_t size = uint32_t(p.number("size", 128));
    const double truthStep = p.number("truth_step", 0.02);
    const double isoAlpha = p.number("iso_alpha", 0.1);
    const double maxMissed = p.number("max_missed", 0.001);
    if (lMaxes.front() < lMin)
        fail(p.file.string(), ": [study] l_max ", lMaxes.front(), " is below l_min ", lMin);

    StudyResult result;
    size_t renders = 0, unhealthy = 0;
    // [gradient][scene] -> the sweep, for the safe default.
    std::map<std::string, std::vector<std::vector<LMaxPoint>>> sweeps;
    for (size_t si = 0; si < scenes.size(); ++si) {
        const std::filesystem::path& scene = scenes[si];
        const std::string name = sceneName(scene);
        const std::vector<std::string> base =
            joined(imageSets(size), {cat("integration.truth_step=", truthStep)});
        // Only alpha of the isosurface renders is used, so they are unshaded (cheaper tables).
        const std::vector<std::string> iso =
            joined(splitSets(isoSets[si]), {"lighting.enabled=false"});
        const bool analytic = hasAnalyticTruth(scene);
        const bool lit = loadScene(scene, base).lighting.enabled;

        // The truths: the analytic function where there is one (the RMSE of the chart), the
        // same reconstruction (per gradient when it shades), and the isosurfaces alone. Missed
        // crossings are judged against the same reconstruction, so only integration counts.
        Image analyticTruth;
        if (analytic)
            analyticTruth =
                renderTruth(*c.gpu, scene, joined(base, {"reconstruction.method=analytic"}));
        std::map<std::string, Image> reconTruth;
        for (const std::string& g : gradients) {
            if (!lit && !reconTruth.empty()) {
                reconTruth[g] = reconTruth.begin()->second;
                continue;
            }
            reconTruth[g] =
                renderTruth(*c.gpu, scene, joined(base, {"reconstruction.gradient=" + g}));
        }
        const Image isoTruth = renderTruth(*c.gpu, scene, joined(base, iso));

        for (const std::string& g : gradients) sweeps[g].emplace_back();
        for (double lMax : lMaxes) {
            const std::vector<std::string> adaptive =
                joined(base, {"integration.scheme=adaptive", cat("integration.l_min=", lMin),
                              cat("integration.l_max=", lMax),
                              cat("integration.epsilon=", epsilon)});
            // The tables do not depend on the gradient: one build per transfer function.
            double ms = 0.0;
            const PreintTables fullTables = buildTables(prepare(scene, adaptive, false), ms);
            const PreintTables isoTables =
                buildTables(prepare(scene, joined(adaptive, iso), false), ms);
            for (const std::string& g : gradients) {
                const std::string gradient = "reconstruction.gradient=" + g;
                const Prepared full = prepare(scene, joined(adaptive, {gradient}), false);
                const Prepared isoOnly =
                    prepare(scene, joined(joined(adaptive, iso), {gradient}), false);
                const Rendering r = renderPrepared(*c.gpu, full, fullTables);
                const Rendering ri = renderPrepared(*c.gpu, isoOnly, isoTables);
                if (lMax == lMaxes.back() && g == gradients.front()) {
                    std::filesystem::create_directories(c.out);
                    writePng(c.out / cat("lmax_crossings_", name, ".png"),
                             crossingMap(ri.image, isoTruth, isoAlpha));
                }
                renders += 2;
                const Crossings crossings = missedCrossings(ri.image, isoTruth, isoAlpha);
                StudyTable::Row& row = result.table.add();
                row.labels = {{"scene", name}, {"gradient", g}};
                const double rmseRecon = rmseAgainst(r.image, reconTruth[g]);
                const double rmse = analytic ? rmseAgainst(r.image, analyticTruth) : rmseRecon;
                row.values = {{"l_max", lMax},
                              {"l_min", lMin},
                              {"epsilon", epsilon},
                              {"shortest_length", tableLengths(full.scene.integration).back()},
                              {"rmse", rmse},
                              {"rmse_reconstruction", rmseRecon},
                              {"missed_percent", 100.0 * crossings.missedShare()},
                              {"iso_pixels", double(crossings.shown)}};
                addHealth(row, r, &ri);
                unhealthy += row.value("nonfinite_pixels") > 0 || row.value("unfinished_rays") > 0;
                sweeps[g].back().push_back({lMax, rmse, rmseRecon, crossings.missedShare(),
                                            double(r.stats.mlsEvaluations)});
            }
        }

        for (const std::string& g : gradients) {
            const std::vector<LMaxPoint>& s = sweeps[g].back();
            std::string firstBad = "none", list;
            for (const LMaxPoint& q : s) {
                if (q.missed > maxMissed && firstBad == "none") firstBad = fmt(q.lMax);
                list += cat(list.empty() ? "" : "; ", fmt(q.lMax), ": ", fmt(100.0 * q.missed),
                            "% missed, RMSE ", fmt(q.rmseRecon),
                            analytic ? cat(" (", fmt(q.rmse), " analytic)") : std::string(), ", ",
                            fmt(q.evaluations), " evaluations");
            }
            // A longer l_max should never cost more; where it does, Eq. 17 split for another
            // reason than the field (docs/stability/tables.md: tiny |C1| over table error).
            for (size_t i = 1; i < s.size(); ++i)
                if (s[i].evaluations > 1.1 * s[i - 1].evaluations)
                    result.findings.push_back(cat(
                        name, ", ", g, " gradient: l_max ", fmt(s[i].lMax), " costs ",
                        fmt(s[i].evaluations / s[i - 1].evaluations), "x the evaluations of l_max ",
                        fmt(s[i - 1].lMax), " (", fmt(s[i].evaluations), " against ",
                        fmt(s[i - 1].evaluations), ")."));
            result.findings.push_back(cat(
                name, ", ", g, " gradient (l_min ", fmt(lMin), ", epsilon ", fmt(epsilon),
                "), by l_max: ", list, ". First l_max missing more than ",
                fmt(100.0 * maxMissed), "% of the crossings: ", firstBad,
                ". RMSE against the same reconstruction's truth",
                analytic ? " (and against the analytic truth)" : "", "."));
        }
        // Charts: RMSE against the truth (the analytic one where there is one), against the same
        // reconstruction's truth (the integration error alone) and the crossings missed.
        std::vector<std::pair<std::string, std::string>> charts = {
            {"rmse_reconstruction", "RMSE against the same reconstruction's truth"},
            {"missed_percent", "isosurface crossings missed (%)"}};
        if (analytic) charts.insert(charts.begin(), {"rmse", "RMSE against the analytic truth"});
        for (const auto& [what, title] : charts) {
            StudyChart chart;
            const bool isRmse = what != "missed_percent";
            chart.file =
                cat("lmax_", what == "missed_percent" ? "missed" : what, "_", name, ".png");
            chart.title = cat(name, ": ", title, " vs l_max (l_min ", fmt(lMin), ", epsilon ",
                              fmt(epsilon), ")");
            chart.x = "l_max";
            chart.y = what;
            chart.series = "gradient";
            chart.filterColumn = "scene";
            chart.filterValue = name;
            chart.logX = true;
            chart.logY = isRmse;
            result.charts.push_back(chart);
        }
    }

    // The safe default: the largest l_max whose every smaller swept value misses at most
    // max_missed of the crossings in every scene.
    for (const std::string& g : gradients) {
        double safe = NAN;
        bool ok = true;
        std::string worst;  // the largest share over the scenes, by l_max
        for (size_t i = 0; i < lMaxes.size(); ++i) {
            testing::WorstError missed;
            for (const std::vector<LMaxPoint>& s : sweeps[g]) missed.add(s[i].missed);
            const double w = missed.value();
            worst += cat(worst.empty() ? "" : ", ", fmt(lMaxes[i]), ": ", fmt(100.0 * w), "%");
            ok = ok && w <= maxMissed;
            if (ok) safe = lMaxes[i];
        }
        result.findings.push_back(
            std::isnan(safe)
                ? cat("With ", g, " gradients even l_max ", fmt(lMaxes.front()),
                      " misses more than ", fmt(100.0 * maxMissed),
                      "% of the isosurface crossings.")
                : cat("With ", g, " gradients the largest swept l_max missing at most ",
                      fmt(100.0 * maxMissed), "% of the isosurface crossings in every scene is ",
                      fmt(safe), " (l_min ", fmt(lMin), ")."));
        result.findings.push_back(cat("With ", g, " gradients the most missed in any scene, by "
                                      "l_max: ", worst, "."));
    }
    result.findings.push_back(cat(renders, " adaptive renders, ", unhealthy,
                                  " rows with a non-finite pixel or an unfinished ray."));
    return result;
}

}  // namespace vmls
