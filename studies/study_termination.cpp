// Study "termination": early ray termination (opacity_cutoff, Sec. 5: the paper stops at 0.99)
// and the error threshold epsilon of Eq. 17, swept together on opaque isosurfaces (where
// termination matters) and on Marschner-Lobb: the adaptive scheme's error against the truth
// (which never terminates early) and its cost in MLS evaluations and GPU time.
#include <algorithm>
#include <cmath>
#include <map>

#include "core/error.h"
#include "studies/study.h"
#include "studies/sweep.h"

namespace vmls {

namespace {

struct Measured {
    double rmse = 0, evaluations = 0, ms = 0;
};

std::string cutoffLabel(double v) { return cat("cutoff ", fmt(v)); }
std::string epsilonLabel(double v) { return cat("epsilon ", fmt(v)); }

}  // namespace

StudyResult studyTermination(const StudyContext& c) {
    const StudyParams& p = c.params;
    p.checkKnown({"scenes", "opacity_cutoff", "epsilon", "default_cutoff", "default_epsilon",
                  "size", "truth_step", "repeats"});
    const std::vector<std::filesystem::path> scenes = sweepScenes(
        p, "scenes", {"../../scenes/bucky_shaded.toml", "../../scenes/marschner_lobb.toml"});
    std::vector<double> cutoffs =
        p.numbers("opacity_cutoff", {0.9, 0.95, 0.98, 0.99, 0.995, 0.999, 1.0});
    std::vector<double> epsilons = p.numbers("epsilon", {0.3, 0.1, 0.03, 0.01, 0.003});
    std::sort(cutoffs.begin(), cutoffs.end());
    std::sort(epsilons.begin(), epsilons.end(), std::greater<>());
    const double defaultCutoff = p.number("default_cutoff", 0.99);
    const double defaultEpsilon = p.number("default_epsilon", 0.03);
    const uint32_t size = uint32_t(p.number("size", 128));
    const double truthStep = p.number("truth_step", 0.02);
    const uint32_t repeats = uint32_t(p.number("repeats", 2));
    auto swept = [](const std::vector<double>& list, double v) {
        return std::find(list.begin(), list.end(), v) != list.end();
    };
    if (!swept(cutoffs, defaultCutoff) || !swept(epsilons, defaultEpsilon))
        fail(p.file.string(), ": [study] default_cutoff and default_epsilon must be among the "
             "swept opacity_cutoff and epsilon values");

    StudyResult result;
    size_t renders = 0, unhealthy = 0;
    // [scene][(cutoff, epsilon)]
    std::vector<std::map<std::pair<double, double>, Measured>> measured(scenes.size());
    for (size_t si = 0; si < scenes.size(); ++si) {
        const std::filesystem::path& scene = scenes[si];
        const std::string name = sceneName(scene);
        const std::vector<std::string> base =
            joined(imageSets(size), {cat("integration.truth_step=", truthStep)});
        // The truth integrates every ray to its end: it is what every cutoff approximates.
        const Image truth =
            renderTruth(*c.gpu, scene, joined(base, {"integration.opacity_cutoff=1"}));
        const std::vector<std::string> adaptive = joined(base, {"integration.scheme=adaptive"});
        // Neither the cutoff nor epsilon changes the tables: one build per scene.
        double tableMs = 0.0;
        const Prepared first = prepare(scene, adaptive, false);
        const PreintTables tables = buildTables(first, tableMs);
        for (double eps : epsilons)
            for (double cutoff : cutoffs) {
                const Prepared prepared = prepare(
                    scene, joined(adaptive, {cat("integration.epsilon=", eps),
                                             cat("integration.opacity_cutoff=", cutoff)}),
                    false);
                double ms = 0.0;
                const Rendering r = renderTimed(*c.gpu, prepared, tables, repeats, ms);
                ++renders;
                const double rmse = rmseAgainst(r.image, truth);
                StudyTable::Row& row = result.table.add();
                row.labels = {{"scene", name},
                              {"cutoff_label", cutoffLabel(cutoff)},
                              {"epsilon_label", epsilonLabel(eps)}};
                row.values = {{"opacity_cutoff", cutoff},
                              {"epsilon", eps},
                              {"l_min", prepared.scene.integration.lMin},
                              {"l_max", prepared.scene.integration.lMax},
                              {"rmse", rmse},
                              {"gpu_ms", ms}};
                addHealth(row, r);
                unhealthy += row.value("nonfinite_pixels") > 0 || row.value("unfinished_rays") > 0;
                measured[si][{cutoff, eps}] = {rmse, double(r.stats.mlsEvaluations), ms};
            }

        // Findings of this scene: the cutoff at the default epsilon, epsilon at the default cutoff.
        const auto& m = measured[si];
        const Measured& d = m.at({defaultCutoff, defaultEpsilon});
        std::string cutoffText, epsText;
        for (double cutoff : cutoffs) {
            const Measured& q = m.at({cutoff, defaultEpsilon});
            cutoffText += cat(cutoffText.empty() ? "" : ", ", fmt(cutoff), ": RMSE ", fmt(q.rmse),
                              ", ", fmt(q.evaluations), " evaluations, ", fmt(q.ms), " ms");
        }
        for (double eps : epsilons) {
            const Measured& q = m.at({defaultCutoff, eps});
            epsText += cat(epsText.empty() ? "" : ", ", fmt(eps), ": RMSE ", fmt(q.rmse), ", ",
                           fmt(q.evaluations), " evaluations, ", fmt(q.ms), " ms");
        }
        const Measured& full = m.at({cutoffs.back(), defaultEpsilon});
        result.findings.push_back(cat(
            name, ", opacity_cutoff at epsilon ", fmt(defaultEpsilon), " (", cutoffText,
            "). From the default ", fmt(defaultCutoff), " to ", fmt(cutoffs.back()), " the RMSE ",
            full.rmse <= d.rmse ? "falls" : "rises", " by ",
            fmt(100.0 * std::abs(full.rmse - d.rmse) / d.rmse), "% for ",
            fmt(100.0 * (full.evaluations - d.evaluations) / d.evaluations),
            "% more evaluations."));
        result.findings.push_back(cat(name, ", epsilon at opacity_cutoff ", fmt(defaultCutoff),
                                      " (", epsText, ")."));
        // The termination error does not shrink with epsilon, so it weighs more at small ones.
        std::string ratios;
        for (double eps : epsilons) {
            const double never = m.at({cutoffs.back(), eps}).rmse;
            ratios += cat(ratios.empty() ? "" : ", ", fmt(eps), ": ",
                          fmt(m.at({cutoffs.front(), eps}).rmse / never), " and ",
                          fmt(m.at({defaultCutoff, eps}).rmse / never));
        }
        result.findings.push_back(cat(
            name, ", RMSE at opacity_cutoff ", fmt(cutoffs.front()), " and at ", fmt(defaultCutoff),
            " over the RMSE at ", fmt(cutoffs.back()), ", by epsilon: ", ratios, "."));

        StudyChart chart;
        chart.filterColumn = "scene";
        chart.filterValue = name;
        chart.file = cat("termination_rmse_cutoff_", name, ".png");
        chart.title =
            cat(name, ": RMSE against the truth (no early termination) vs opacity_cutoff");
        chart.x = "opacity_cutoff";
        chart.y = "rmse";
        chart.series = "epsilon_label";
        chart.logY = true;
        result.charts.push_back(chart);
        chart.file = cat("termination_evaluations_cutoff_", name, ".png");
        chart.title = cat(name, ": MLS evaluations vs opacity_cutoff");
        chart.y = "evaluations";
        chart.logY = false;
        result.charts.push_back(chart);
        chart.file = cat("termination_rmse_evaluations_", name, ".png");
        chart.title = cat(name, ": RMSE vs MLS evaluations over epsilon, one line per cutoff");
        chart.x = "evaluations";
        chart.y = "rmse";
        chart.series = "cutoff_label";
        chart.logX = chart.logY = true;
        result.charts.push_back(chart);
    }

    // A better default: a setting no worse than the default in every scene, in both RMSE and
    // evaluations, and better by more than 5% in one of them somewhere.
    std::string better;
    for (double eps : epsilons)
        for (double cutoff : cutoffs) {
            if (cutoff == defaultCutoff && eps == defaultEpsilon) continue;
            bool noWorse = true, gain = false;
            std::string figures;
            for (size_t si = 0; si < scenes.size(); ++si) {
                const Measured& d = measured[si].at({defaultCutoff, defaultEpsilon});
                const Measured& q = measured[si].at({cutoff, eps});
                noWorse = noWorse && q.rmse <= d.rmse && q.evaluations <= d.evaluations;
                gain = gain || q.rmse < 0.95 * d.rmse || q.evaluations < 0.95 * d.evaluations;
                figures += cat(si ? "; " : "", sceneName(scenes[si]), " RMSE ", fmt(q.rmse), " vs ",
                               fmt(d.rmse), ", evaluations ", fmt(q.evaluations), " vs ",
                               fmt(d.evaluations));
            }
            if (noWorse && gain)
                better += cat(better.empty() ? "" : "; ", "cutoff ", fmt(cutoff), " with epsilon ",
                              fmt(eps), " (", figures, ")");
        }
    result.findings.push_back(
        better.empty()
            ? cat("No swept setting is at least as good as the default (cutoff ",
                  fmt(defaultCutoff), ", epsilon ", fmt(defaultEpsilon),
                  ") in both RMSE and evaluations in every scene and 5% better in one: each gain "
                  "in one costs in the other.")
            : cat("Settings at least as good as the default (cutoff ", fmt(defaultCutoff),
                  ", epsilon ", fmt(defaultEpsilon), ") in RMSE and evaluations in every scene "
                  "and 5% better in one: ", better, "."));
    result.findings.push_back(cat(renders, " adaptive configurations, ", unhealthy,
                                  " with a non-finite pixel or an unfinished ray."));
    return result;
}

}  // namespace vmls
