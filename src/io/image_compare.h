// Differences between two rendered images: the error measures golden-image tests report (RMSE,
// max abs, fraction of pixels over a threshold) and a scaled difference picture.
#pragma once

#include <cstdint>

#include "io/image_io.h"

namespace vmls {

/// Error measures between two images of the same size, over premultiplied linear RGBA.
struct ImageDiff {
    double rmse = 0;          // sqrt(mean over pixels and R, G, B of (a - b)^2)
    double maxAbs = 0;        // max over pixels and R, G, B of |a - b|
    double alphaRmse = 0;     // sqrt(mean over pixels of (a.a - b.a)^2)
    uint64_t pixelsOver = 0;  // pixels where any of R, G, B differs by more than the threshold
    double fractionOver = 0;  // pixelsOver / pixels (0 for empty images)
    uint64_t pixels = 0;      // width * height
};

/// Compares a and b (same size, else Error naming both sizes); a pixel counts as over when some
/// |a - b| of R, G, B is strictly greater than threshold. A NaN or infinity in either image is an
/// Error naming the image and the pixel.
ImageDiff compareImages(const Image& a, const Image& b, double threshold = 1.0 / 255.0);

/// |a - b| per pixel in R, G, B, multiplied by gain, alpha 1: a picture of the difference for
/// writePng. Same size required, else Error naming both sizes.
Image differenceImage(const Image& a, const Image& b, double gain);

}  // namespace vmls
