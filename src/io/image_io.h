// Images a render produces: linear premultiplied float RGBA, written as EXR (the result) and PNG
// (a preview over black).
#pragma once

#include <cstdint>
#include <filesystem>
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

/// Writes float32 R, G, B, A channels (linear, premultiplied); creates missing parent folders.
void writeExr(const std::filesystem::path& path, const Image& image);
/// Writes a preview: the image over black, clamped to [0, 1], sRGB-encoded 8-bit RGB.
void writePng(const std::filesystem::path& path, const Image& image);
/// A linear value as 8 bits, clamped to [0, 1] (NaN as 0), sRGB-encoded unless `srgb` is false
/// (for a target that encodes itself): what the PNG preview and the window show.
uint8_t toByte(float linear, bool srgb = true);

/// An 8-bit sRGB RGBA image (alpha dropped), as a window shows it.
void writePngRgba8(const std::filesystem::path& path, uint32_t width, uint32_t height,
                   const std::vector<uint8_t>& rgba);
/// Reads an EXR's R, G, B, A channels as float (missing colour channels 0, missing alpha 1).
Image readExr(const std::filesystem::path& path);

}  // namespace vmls
