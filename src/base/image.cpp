// The 8-bit encoding of an image's linear values (sRGB), shared by the PNG preview and the window.
#include "base/image.h"

#include <algorithm>
#include <cmath>

namespace vmls {

uint8_t toByte(float linear, bool srgb) {
    double c = std::isnan(linear) ? 0.0 : std::clamp(double(linear), 0.0, 1.0);
    if (srgb) c = c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
    return uint8_t(std::lround(c * 255.0));
}

}  // namespace vmls
