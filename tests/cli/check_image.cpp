// The CLI tests' image check: an EXR a render wrote has the expected size, every channel of every
// pixel finite, and some coverage (alpha > 0 somewhere), so that "renders ok" means an image.
// Usage: check_image IMAGE.exr WIDTHxHEIGHT [--may-be-empty]; exit 0 when it holds, else 1 with
// the reason on stderr.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "core/error.h"
#include "io/image_io.h"

using namespace vmls;

namespace {

// "48x40" as width and height; false when it is not two positive integers.
bool parseSize(const std::string& text, uint32_t& width, uint32_t& height) {
    unsigned w = 0, h = 0;
    char rest = 0;
    if (std::sscanf(text.c_str(), "%ux%u%c", &w, &h, &rest) != 2 || w == 0 || h == 0) return false;
    width = w;
    height = h;
    return true;
}

// Every failed condition of `image` as one sentence; empty when the image passes.
std::string problems(const Image& image, uint32_t width, uint32_t height, bool mayBeEmpty) {
    std::string why;
    if (image.width != width || image.height != height)
        why += cat(" it is ", image.width, "x", image.height, ", expected ", width, "x", height,
                   ";");
    size_t nonFinite = 0, covered = 0, firstBad = 0;
    for (size_t n = 0; n < image.pixels.size(); ++n) {
        const vec4& p = image.pixels[n];
        const bool finite = std::isfinite(p.r) && std::isfinite(p.g) && std::isfinite(p.b) &&
                            std::isfinite(p.a);
        if (!finite && nonFinite++ == 0) firstBad = n;
        covered += finite && p.a > 0.0f;
    }
    if (nonFinite > 0) {
        const vec4& p = image.pixels[firstBad];
        why += cat(" ", nonFinite, " non-finite pixel(s), the first (", firstBad % image.width,
                   ", ", firstBad / image.width, ") = (", p.r, ", ", p.g, ", ", p.b, ", ", p.a,
                   ");");
    }
    if (covered == 0 && !mayBeEmpty) why += " it is empty (alpha 0 everywhere);";
    return why;
}

}  // namespace

int main(int argc, char** argv) {
    const bool mayBeEmpty = argc == 4 && std::strcmp(argv[3], "--may-be-empty") == 0;
    uint32_t width = 0, height = 0;
    if ((argc != 3 && !mayBeEmpty) || !parseSize(argv[2], width, height)) {
        std::fprintf(stderr, "usage: check_image IMAGE.exr WIDTHxHEIGHT [--may-be-empty]\n");
        return 2;
    }
    try {
        const Image image = readExr(argv[1]);
        const std::string why = problems(image, width, height, mayBeEmpty);
        if (!why.empty()) {
            std::fprintf(stderr, "%s:%s\n", argv[1], why.substr(0, why.size() - 1).c_str());
            return 1;
        }
        size_t covered = 0;
        for (const vec4& p : image.pixels) covered += p.a > 0.0f;
        std::printf("%s: %ux%u, every pixel finite, %zu of %zu with alpha > 0\n", argv[1], width,
                    height, covered, image.pixels.size());
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: cannot check: %s\n", argv[1], e.what());
        return 1;
    }
}
