// Writes the EXRs the image check's own tests feed it: a covered image, the same with one NaN or
// one +inf channel, and an empty one (alpha 0 everywhere).
// Usage: write_test_image OUT.exr WIDTHxHEIGHT ok|nan|inf|empty
#include <cstdio>
#include <cstring>
#include <exception>
#include <limits>
#include <string>

#include "io/image_io.h"

using namespace vmls;

int main(int argc, char** argv) {
    unsigned w = 0, h = 0;
    const std::string kind = argc == 4 ? argv[3] : "";
    if (argc != 4 || std::sscanf(argv[2], "%ux%u", &w, &h) != 2 || w < 2 || h < 2 ||
        (kind != "ok" && kind != "nan" && kind != "inf" && kind != "empty")) {
        std::fprintf(stderr, "usage: write_test_image OUT.exr WIDTHxHEIGHT ok|nan|inf|empty\n");
        return 2;
    }
    Image image;
    image.width = w;
    image.height = h;
    image.pixels.assign(size_t(w) * h, vec4(0.0f));
    if (kind != "empty")
        for (uint32_t y = 0; y < h; ++y)
            for (uint32_t x = 0; x < w; ++x) {
                const float a = float(x + y) / float(w + h - 2);  // premultiplied grey ramp
                image.at(x, y) = vec4(0.5f * a, 0.5f * a, 0.5f * a, a);
            }
    // One bad channel in an otherwise valid image: the check must find it among finite pixels.
    if (kind == "nan") image.at(w / 2, h / 2).g = std::numeric_limits<float>::quiet_NaN();
    if (kind == "inf") image.at(w - 1, 0).a = std::numeric_limits<float>::infinity();
    try {
        writeExr(argv[1], image);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "write_test_image: %s\n", e.what());
        return 1;
    }
    std::printf("%s: %ux%u test image (%s)\n", argv[1], w, h, kind.c_str());
    return 0;
}
