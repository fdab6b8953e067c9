// Study "tables" (Sec. 5: the adaptive scheme "is sensitive to numerical errors in the
// preintegration tables"): the table size N and the tables' quadrature step swept; the adaptive
// scheme's error against the truth and its MLS evaluations, since Eq. 17 compares table lookups
// (C1 against C2) and table error alone can ask for subdivisions.
#include <algorithm>
#include <cmath>
#include <map>

#include "core/error.h"
#include "studies/study.h"
#include "studies/sweep.h"
#include "support/error_measure.h"

namespace vmls {

namespace {

/// Largest |a - b| over the texels of two tables of the same size and lengths.
double maxTexelDifference(const PreintTables& a, const PreintTables& b) {
    if (a.texels.size() != b.texels.size()) fail("maxTexelDifference: tables of different sizes");
    testing::WorstError m;
    for (size_t i = 0; i < a.texels.size(); ++i) {
        const vec4 d = glm::abs(a.texels[i] - b.texels[i]);
        m.add(testing::worstOf({double(d.x), double(d.y), double(d.z), double(d.w)}));
    }
    return m.value();
}

std::string stepLabel(double fraction) { return cat("step ", fmt(fraction), " x shortest"); }

struct Measured {
    double rmse = 0, evaluations = 0, texelError = 0, tableMs = 0;
};

}  // namespace

StudyResult studyTables(const StudyContext& c) {
    const StudyParams& p = c.params;
    p.checkKnown({"scenes", "scene_sets", "labels", "table_size", "step_fraction",
                  "default_fraction", "truth_table_size", "size", "truth_step"});
    const std::vector<std::filesystem::path> scenes =
        sweepScenes(p, "scenes", {"../../scenes/marschner_lobb.toml"});
    const std::vector<std::string> sceneSets =
        p.strings("scene_sets", std::vector<std::string>(scenes.size(), ""));
    if (sceneSets.size() != scenes.size())
        fail(p.file.string(), ": [study] scene_sets needs one entry per scene (", scenes.size(),
             "), each a ';'-separated list of overrides (may be empty)");
    std::vector<std::string> labels;
    for (const std::filesystem::path& s : scenes) labels.push_back(sceneName(s));
    labels = p.strings("labels", labels);
    if (labels.size() != scenes.size())
        fail(p.file.string(), ": [study] labels needs one name per scene (", scenes.size(), ")");
    std::vector<double> sizes = p.numbers("table_size", {64, 128, 256, 512, 1024});
    std::vector<double> fractions = p.numbers("step_fraction", {0.0625, 0.25, 1, 4, 16});
    std::sort(sizes.begin(), sizes.end());
    std::sort(fractions.begin(), fractions.end());
    const double defaultFraction = p.number("default_fraction", 0.25);
    if (std::find(fractions.begin(), fractions.end(), defaultFraction) == fractions.end())
        fail(p.file.string(), ": [study] default_fraction ", defaultFraction,
             " must be one of step_fraction (the current quadrature step: shortest length / 4)");
    const double truthTableSize = p.number("truth_table_size", 1024);
    const uint32_t size = uint32_t(p.number("size", 128));
    const double truthStep = p.number("truth_step", 0.02);

    StudyResult result;
    size_t renders = 0, unhealthy = 0;
    for (size_t si = 0; si < scenes.size(); ++si) {
        const std::filesystem::path& scene = scenes[si];
        const std::string& name = labels[si];
        const std::vector<std::string> base =
            joined(joined(imageSets(size), splitSets(sceneSets[si])),
                   {cat("integration.truth_step=", truthStep)});
        // The truth's own tables are the finest swept, so that its table error stays below
        // every configuration's.
        const Image truth =
            renderTruth(*c.gpu, scene,
                        joined(base, {cat("integration.table_size=", truthTableSize)}));
        const std::vector<std::string> adaptive = joined(base, {"integration.scheme=adaptive"});
        const Prepared plain = prepare(scene, adaptive, false);
        const double shortest = tableLengths(plain.scene.integration).back();

        std::map<std::pair<double, double>, Measured> m;  // (size, fraction)
        for (double n : sizes) {
            PreintTables reference;  // this size at the finest step: the texel error's reference
            for (double f : fractions) {
                const Prepared prepared =
                    prepare(scene, joined(adaptive, {cat("integration.table_size=", n),
                                                     cat("integration.table_step=", f * shortest)}),
                            false);
                double tableMs = 0.0;
                PreintTables tables = buildTables(prepared, tableMs);
                const Rendering r = renderPrepared(*c.gpu, prepared, tables);
                ++renders;
                const double texelError =
                    f == fractions.front() ? 0.0 : maxTexelDifference(tables, reference);
                const double rmse = rmseAgainst(r.image, truth);
                StudyTable::Row& row = result.table.add();
                row.labels = {{"scene", name}, {"step_label", stepLabel(f)}};
                row.values = {{"table_size", n},
                              {"step_fraction", f},
                              {"table_step", f * shortest},
                              {"shortest_length", shortest},
                              {"rmse", rmse},
                              {"texel_error", texelError},
                              {"table_ms", tableMs}};
                addHealth(row, r);
                unhealthy += row.value("nonfinite_pixels") > 0 || row.value("unfinished_rays") > 0;
                m[{n, f}] = {rmse, double(r.stats.mlsEvaluations), texelError, tableMs};
                if (f == fractions.front()) reference = std::move(tables);
            }
        }

        // Findings: the size at the reference step, then what the step changes.
        std::string sizeText;
        for (double n : sizes) {
            const Measured& q = m.at({n, defaultFraction});
            sizeText += cat(sizeText.empty() ? "" : ", ", fmt(n), ": RMSE ", fmt(q.rmse), ", ",
                            fmt(q.evaluations), " evaluations");
        }
        const Measured& best = m.at({sizes.back(), defaultFraction});
        double enough = sizes.back();
        for (double n : sizes)
            if (m.at({n, defaultFraction}).rmse <= 1.05 * best.rmse) {
                enough = n;
                break;
            }
        result.findings.push_back(cat(
            name, " (l_max ", fmt(plain.scene.integration.lMax), ", l_min ",
            fmt(plain.scene.integration.lMin), ", epsilon ", fmt(plain.scene.integration.epsilon),
            "), table size at the reference step (", fmt(defaultFraction), " x the shortest length ",
            fmt(shortest), "): ", sizeText, ". The smallest size within 5% of the RMSE at ",
            fmt(sizes.back()), " is ", fmt(enough), "."));
        testing::WorstError stepRmse, stepEvals, stepTexels;
        for (double n : sizes)
            for (double f : fractions) {
                const Measured& q = m.at({n, f});
                const Measured& d = m.at({n, defaultFraction});
                stepRmse.add(testing::relativeError(q.rmse, d.rmse));
                stepEvals.add(testing::relativeError(q.evaluations, d.evaluations));
                stepTexels.add(q.texelError);
            }
        result.findings.push_back(cat(
            name, ", quadrature step from ", fmt(fractions.front()), " to ", fmt(fractions.back()),
            " x the shortest length: RMSE within ", fmt(100.0 * stepRmse.value()),
            "% and evaluations within ", fmt(100.0 * stepEvals.value()),
            "% of the reference step's at every size; texels differ by at most ",
            fmt(stepTexels.value()),
            " from the finest step's; the build takes ",
            fmt(m.at({sizes.back(), fractions.front()}).tableMs), " ms at ", fmt(sizes.back()),
            " and the finest step, ", fmt(m.at({sizes.back(), fractions.back()}).tableMs),
            " ms at the coarsest."));

        StudyChart chart;
        chart.filterColumn = "scene";
        chart.filterValue = name;
        chart.file = cat("tables_rmse_", name, ".png");
        chart.title = cat(name, ": RMSE of the adaptive scheme against the truth vs table size");
        chart.x = "table_size";
        chart.y = "rmse";
        chart.series = "step_label";
        chart.logX = chart.logY = true;
        result.charts.push_back(chart);
        chart.file = cat("tables_evaluations_", name, ".png");
        chart.title = cat(name, ": MLS evaluations of the adaptive scheme vs table size");
        chart.y = "evaluations";
        chart.logY = false;
        result.charts.push_back(chart);
    }
    result.findings.push_back(cat(renders, " adaptive renders, ", unhealthy,
                                  " with a non-finite pixel or an unfinished ray."));
    return result;
}

}  // namespace vmls
