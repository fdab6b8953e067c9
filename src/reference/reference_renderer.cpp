// Row-parallel CPU rendering with std::thread.
#include "reference/reference_renderer.h"

#include <algorithm>
#include <atomic>
#include <optional>
#include <thread>

#include "core/progress.h"

namespace vmls {

Rendering renderReference(const RegularGrid& grid, const ReconstructionParams& mls,
                          const PreintTables& tables, const IntegratorSettings& settings,
                          const CameraBasis& camera) {
    return renderReference(gridField(grid, mls), tables, settings, camera);
}

Rendering renderReference(const Field& field, const PreintTables& tables,
                          const IntegratorSettings& settings, const CameraBasis& camera) {
    Rendering out;
    const size_t count = size_t(camera.width) * camera.height;
    out.image.width = camera.width;
    out.image.height = camera.height;
    out.image.pixels.assign(count, vec4(0.0f));
    out.evaluations.assign(count, 0);
    std::vector<uint64_t> fallbacks(count, 0);
    std::optional<SkipMask> skip;
    if (field.ranges && settings.integration.skipEmpty) {
        skip = classifyRanges(*field.ranges, tables);
        if (!skipPays(*skip)) skip.reset();  // as the GPU's
    }
    std::atomic<uint32_t> nextRow{0}, rowsDone{0};
    double start = nowMs();
    Progress progress("reference render", camera.height);
    auto worker = [&] {
        for (uint32_t j = nextRow++; j < camera.height; j = nextRow++) {
            for (uint32_t i = 0; i < camera.width; ++i) {
                size_t p = size_t(j) * camera.width + i;
                RayResult r = integrateRay(field, tables, settings, camera.eye,
                                           camera.rayDirection(i, j), skip ? &*skip : nullptr);
                out.image.pixels[p] = vec4(r.color);
                out.evaluations[p] = uint32_t(r.evaluations);
                fallbacks[p] = r.fallbacks;
            }
            rowsDone++;
        }
    };
    unsigned n = std::max(1u, std::thread::hardware_concurrency());
    std::vector<std::thread> threads;
    for (unsigned t = 0; t < n; ++t) threads.emplace_back(worker);
    while (rowsDone < camera.height) {
        progress.update(rowsDone);
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    for (auto& t : threads) t.join();
    progress.finish();

    out.stats.width = camera.width;
    out.stats.height = camera.height;
    summarizeEvaluations(out.evaluations, camera.width, out.stats);
    for (uint64_t f : fallbacks) out.stats.fallbacks += f;
    out.stats.renderMs = nowMs() - start;
    out.stats.device = "CPU reference (double precision)";
    return out;
}

}  // namespace vmls
