// Image differences accumulated in double so that the RMSE of large images stays exact to the
// float inputs.
#include "io/image_compare.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace vmls {
namespace {

void checkSameSize(const Image& a, const Image& b, const char* what) {
    if (a.width != b.width || a.height != b.height)
        fail("cannot ", what, " images of different sizes: ", a.width, " x ", a.height, " and ",
             b.width, " x ", b.height);
    for (const Image* image : {&a, &b})
        if (image->pixels.size() != size_t(image->width) * image->height)
            fail("cannot ", what, " images: one has ", image->pixels.size(), " pixels for ",
                 image->width, " x ", image->height);
}

void checkFinite(const Image& image, const char* name) {
    for (size_t n = 0; n < image.pixels.size(); ++n)
        for (int c = 0; c < 4; ++c)
            if (!std::isfinite(image.pixels[n][c]))
                fail("cannot compare images: image ", name, " has ", image.pixels[n][c],
                     " in channel ", "RGBA"[c], " of pixel (", n % image.width, ", ",
                     n / image.width, ") (x from the left, y from the top)");
}

}  // namespace

ImageDiff compareImages(const Image& a, const Image& b, double threshold) {
    checkSameSize(a, b, "compare");
    checkFinite(a, "a");
    checkFinite(b, "b");
    ImageDiff diff;
    diff.pixels = a.pixels.size();
    double sumSquared = 0.0;
    double alphaSumSquared = 0.0;
    for (size_t n = 0; n < a.pixels.size(); ++n) {
        bool over = false;
        for (int c = 0; c < 3; ++c) {
            const double d = std::abs(double(a.pixels[n][c]) - double(b.pixels[n][c]));
            sumSquared += d * d;
            diff.maxAbs = std::max(diff.maxAbs, d);
            over = over || d > threshold;
        }
        const double alpha = double(a.pixels[n].a) - double(b.pixels[n].a);
        alphaSumSquared += alpha * alpha;
        if (over) ++diff.pixelsOver;
    }
    if (diff.pixels > 0) {
        const double count = double(diff.pixels);
        diff.rmse = std::sqrt(sumSquared / (3.0 * count));
        diff.alphaRmse = std::sqrt(alphaSumSquared / count);
        diff.fractionOver = double(diff.pixelsOver) / count;
    }
    return diff;
}

Image differenceImage(const Image& a, const Image& b, double gain) {
    checkSameSize(a, b, "take the difference of");
    Image out;
    out.width = a.width;
    out.height = a.height;
    out.pixels.resize(a.pixels.size());
    for (size_t n = 0; n < a.pixels.size(); ++n) {
        for (int c = 0; c < 3; ++c)
            out.pixels[n][c] =
                float(std::abs(double(a.pixels[n][c]) - double(b.pixels[n][c])) * gain);
        out.pixels[n].a = 1.0f;
    }
    return out;
}

}  // namespace vmls
