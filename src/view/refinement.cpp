// The band cameras, the upscaled preview and the stats of a refined frame.
#include "view/refinement.h"

#include <algorithm>
#include <cmath>

namespace vmls {

// The vertical extent and centre of the image plane shift; forward need not be unit length, the
// ray direction is normalized after the sum.
CameraBasis bandCamera(const CameraBasis& full, uint32_t row0, uint32_t rows) {
    CameraBasis b = full;
    double share = double(rows) / double(full.height);
    b.height = rows;
    b.tanHalfFov = full.tanHalfFov * share;
    b.aspect = full.aspect / share;
    b.forward = full.forward +
                (1.0 - double(2 * row0 + rows) / double(full.height)) * full.tanHalfFov * full.up;
    return b;
}

Image upscaled(const Image& image, uint32_t width, uint32_t height) {
    Image out;
    out.width = width;
    out.height = height;
    out.pixels.resize(size_t(width) * height);
    for (uint32_t y = 0; y < height; ++y)
        for (uint32_t x = 0; x < width; ++x)
            out.at(x, y) = image.at(uint32_t(uint64_t(x) * image.width / width),
                                    uint32_t(uint64_t(y) * image.height / height));
    return out;
}

void accumulate(RenderStats& total, const RenderStats& band) {
    total.rays += band.rays;
    total.mlsEvaluations += band.mlsEvaluations;
    total.evaluationsMaxPerRay = std::max(total.evaluationsMaxPerRay, band.evaluationsMaxPerRay);
    total.fallbacks += band.fallbacks;
    total.unfinishedRays += band.unfinishedRays;
    total.passes += band.passes;
    total.renderMs += band.renderMs;
}

}  // namespace vmls
