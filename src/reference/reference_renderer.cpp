// Row-parallel CPU rendering with std::thread.
#include "reference/reference_renderer.h"

#include <atomic>
#include <thread>
#include <vector>

#include "core/progress.h"

namespace vmls {

Image renderReference(const RegularGrid& grid, const MlsGridParams& mls, const PreintTables& tables,
                      const StandardSettings& settings, const CameraBasis& camera,
                      RenderStats& stats) {
    Image image;
    image.width = camera.width;
    image.height = camera.height;
    image.pixels.assign(size_t(camera.width) * camera.height, vec4(0.0f));
    std::vector<RayResult> results(image.pixels.size());
    std::atomic<uint32_t> nextRow{0}, rowsDone{0};
    double start = nowMs();
    Progress progress("reference render", camera.height);
    auto worker = [&] {
        for (uint32_t j = nextRow++; j < camera.height; j = nextRow++) {
            for (uint32_t i = 0; i < camera.width; ++i)
                results[size_t(j) * camera.width + i] =
                    integrateStandard(grid, mls, tables, settings, camera.eye,
                                      camera.rayDirection(i, j));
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

    stats = {};
    stats.width = camera.width;
    stats.height = camera.height;
    stats.rays = results.size();
    for (size_t p = 0; p < results.size(); ++p) {
        image.pixels[p] = vec4(results[p].color);
        stats.mlsEvaluations += results[p].evaluations;
        stats.fallbacks += results[p].fallbacks;
    }
    stats.renderMs = nowMs() - start;
    stats.device = "CPU reference (double precision)";
    return image;
}

}  // namespace vmls
