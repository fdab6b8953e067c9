// Images a render produces: linear premultiplied float RGBA, written as EXR (the result) and PNG
// (a preview over black).
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include "base/image.h"

namespace vmls {

/// Writes float32 R, G, B, A channels (linear, premultiplied); creates missing parent folders.
void writeExr(const std::filesystem::path& path, const Image& image);
/// Writes a preview: the image over black, clamped to [0, 1], sRGB-encoded 8-bit RGB.
void writePng(const std::filesystem::path& path, const Image& image);
/// The same preview as the bytes of a PNG file (notebooks show it).
std::vector<uint8_t> encodePng(const Image& image);

/// An 8-bit sRGB RGBA image (alpha dropped), as a window shows it.
void writePngRgba8(const std::filesystem::path& path, uint32_t width, uint32_t height,
                   const std::vector<uint8_t>& rgba);
/// Reads an EXR's R, G, B, A channels as float (missing colour channels 0, missing alpha 1).
Image readExr(const std::filesystem::path& path);

}  // namespace vmls
