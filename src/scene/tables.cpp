// Table builds with progress and timing.
#include "scene/tables.h"

#include <optional>

#include "core/error.h"
#include "core/progress.h"
#include "preint/transfer_function.h"
#include "scene/prepared_scene.h"

namespace vmls {

double tableQuadratureStep(const IntegrationParams& integration, const std::vector<double>& lengths) {
    return integration.tableStep.value_or(lengths.front());
}

PreintTables buildTables(const Prepared& p, double& ms) {
    return buildTables(p.scene, p.range, ms, false);
}

PreintTables buildTables(const Scene& scene, dvec2 range, double& ms, bool quiet) {
    if (scene.integration.scheme == Scheme::Auto)
        fail("internal: [integration] scheme = \"auto\" reached the table build unresolved "
             "(scene/auto_scheme.h resolves it); this is a bug, please report it");
    std::vector<double> lengths = tableLengths(scene.integration);
    return buildTables(scene, range, lengths, tableQuadratureStep(scene.integration, lengths), ms,
                       quiet);
}

PreintTables buildTables(const Scene& scene, dvec2 range, const std::vector<double>& lengths,
                         double maxStep, double& ms, bool quiet) {
    TransferFunction tf(mergeIsoPeaks(scene.transfer.points, scene.transfer.isos, range), range);
    double start = nowMs();
    std::optional<Progress> progress;
    if (!quiet) progress.emplace("preintegration tables", 1.0);
    PreintTables tables = buildPreintTables(
        tf, scene.integration.tableSize, lengths, maxStep,
        [&](double done, double total) {
            if (progress) progress->update(done / total);
        },
        scene.lighting.enabled);
    if (progress) progress->finish();
    ms = nowMs() - start;
    return tables;
}

}  // namespace vmls
