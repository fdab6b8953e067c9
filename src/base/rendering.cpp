// Totals of a rendering's per-pixel counts.
#include "base/rendering.h"

#include <algorithm>

namespace vmls {

void summarizeEvaluations(const std::vector<uint32_t>& evaluations, uint32_t width,
                          RenderStats& stats) {
    stats.rays = evaluations.size();
    stats.mlsEvaluations = 0;
    stats.evaluationsMaxPerRay = 0;
    for (uint32_t e : evaluations) {
        stats.mlsEvaluations += e;
        stats.evaluationsMaxPerRay = std::max(stats.evaluationsMaxPerRay, e);
    }
    constexpr uint32_t kLanes = 8;
    uint64_t lanes = 0;
    for (size_t row = 0; width > 0 && row < evaluations.size() / width; ++row)
        for (uint32_t x0 = 0; x0 < width; x0 += kLanes) {
            uint32_t most = 0;
            for (uint32_t x = x0; x < std::min(width, x0 + kLanes); ++x)
                most = std::max(most, evaluations[row * width + x]);
            lanes += uint64_t(kLanes) * most;
        }
    stats.laneOccupancy = lanes ? double(stats.mlsEvaluations) / double(lanes) : 1.0;
}

void addWork(RenderStats& into, const RenderStats& part) {
    into.renderMs += part.renderMs;
    into.hullMs += part.hullMs;
    into.enteredLength += part.enteredLength;
    into.skippedLength += part.skippedLength;
    into.fallbacks += part.fallbacks;
    into.candidatesVisited += part.candidatesVisited;
    into.neighboursUsed += part.neighboursUsed;
    into.passes += part.passes;
    into.tiles += part.tiles;
}

}  // namespace vmls
