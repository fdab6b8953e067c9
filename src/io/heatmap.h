// Heat-map pictures of per-pixel counts (e.g. MLS evaluations per ray, the paper's Figure 5): a
// viridis-mapped image with a labelled colour bar and a title, written as an 8-bit RGB PNG.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace vmls {

/// 8-bit sRGB-encoded colour as written to the PNG.
using Rgb8 = std::array<uint8_t, 3>;

/// Colour of pixels whose count is 0 (rays that missed the volume): dark grey, unlike the map.
inline constexpr Rgb8 kHeatmapMissed = {64, 64, 64};

/// The colour map at t in [0, 1] (clamped): viridis, 17 anchors of matplotlib's table, linear
/// between them; 0 is dark violet (68, 1, 84), 1 is yellow (253, 231, 37).
Rgb8 heatmapColour(double t);

/// Where writeHeatmapPng draws, in PNG pixels (x from the left, y from the top).
struct HeatmapLayout {
    uint32_t width = 0;      // whole PNG
    uint32_t height = 0;
    uint32_t scale = 1;      // each count is a scale x scale block (1 unless the image is < 128 px)
    uint32_t imageX = 0;     // top-left of the image area (width * scale by height * scale)
    uint32_t imageY = 0;
    uint32_t barX = 0;       // colour bar: maximum at the top row, 0 at the bottom row
    uint32_t barY = 0;
    uint32_t barWidth = 0;
    uint32_t barHeight = 0;
    uint32_t textScale = 2;  // font pixels per glyph pixel (glyphs are 5 x 7)
};

/// The layout of a width x height heat map whose largest count is maxCount, titled title.
HeatmapLayout heatmapLayout(uint32_t width, uint32_t height, uint32_t maxCount,
                            const std::string& title);

/// Writes counts (row-major, row 0 = top, width * height of them) as a PNG: count c > 0 has
/// heatmapColour(c / max(counts)), 0 has kHeatmapMissed; a colour bar on the right is labelled
/// 0, max and 3 ticks between, and title is written above the image (characters outside the
/// built-in font show as '?'). Creates missing parent folders; failures are Errors naming path.
void writeHeatmapPng(const std::filesystem::path& path, uint32_t width, uint32_t height,
                     const std::vector<uint32_t>& counts, const std::string& title);

}  // namespace vmls
