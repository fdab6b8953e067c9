#include "app/prepared.h"

#include "core/progress.h"
#include "preint/transfer_function.h"
#include "reference/lighting.h"

namespace vmls {

Prepared prepare(const std::filesystem::path& scene, const std::vector<std::string>& overrides,
                 bool truth) {
    Prepared p;
    p.scene = loadScene(scene, overrides);
    if (truth) p.scene.integration.scheme = Scheme::Truth;
    p.grid = loadRegularGrid(p.scene.volume, p.scene.file);
    resolveCamera(p.scene.camera, p.grid);
    p.range = transferRange(p.scene.volume, p.grid);
    p.mls = reconstructionParams(p.scene.reconstruction);
    p.settings = integratorSettings(p.scene.integration);
    p.settings.lighting = makeLighting(p.scene.lighting, p.range, p.grid.unit());
    return p;
}

PreintTables buildTables(const Prepared& p, double& ms) {
    TransferFunction tf(mergeIsoPeaks(p.scene.transfer.points, p.scene.transfer.isos, p.range),
                        p.range);
    std::vector<double> lengths = tableLengths(p.settings);
    double start = nowMs();
    Progress progress("preintegration tables", 1.0);
    PreintTables tables =
        buildPreintTables(tf, p.scene.integration.tableSize, lengths, lengths.back() / 4.0,
                          [&](double done, double total) { progress.update(done / total); },
                          p.settings.lighting.enabled);
    progress.finish();
    ms = nowMs() - start;
    return tables;
}

}  // namespace vmls
