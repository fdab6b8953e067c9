// The image a render produces: linear premultiplied float RGBA, and its 8-bit encoding for
// previews and the window.
#pragma once

#include <cstdint>
#include <vector>

#include "core/math.h"

namespace vmls {

/// Linear premultiplied RGBA, row-major, row 0 = top; pixels.size() == width * height.
struct Image {
    uint32_t width = 0;
    uint32_t height = 0;
    std::vector<vec4> pixels;

    /// Pixel (x from the left, y from the top).
    vec4& at(uint32_t x, uint32_t y) { return pixels[size_t(y) * width + x]; }
    const vec4& at(uint32_t x, uint32_t y) const { return pixels[size_t(y) * width + x]; }
};

/// A linear value as 8 bits, clamped to [0, 1] (NaN as 0), sRGB-encoded unless `srgb` is false
/// (for a target that encodes itself): what the PNG preview and the window show.
uint8_t toByte(float linear, bool srgb = true);

}  // namespace vmls
