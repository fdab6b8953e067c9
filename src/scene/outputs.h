// What a render writes: the EXR (the result), its PNG preview, the stats JSON and the heat map of
// evaluations; and the window's screenshots. The formats themselves are io/'s.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string_view>
#include <vector>

#include "base/image.h"
#include "base/rendering.h"
#include "io/stats_json.h"

namespace vmls {

struct Prepared;

/// Writes `image` to `exr` (float RGBA) and to the PNG of the same stem (the image over black,
/// sRGB); creates missing folders. Returns the PNG's path.
std::filesystem::path writeImages(const std::filesystem::path& exr, const Image& image);

/// The statistics of a rendering of `p` as the stats JSON holds them (scheme and its lengths,
/// counts, timings, device); `renderer` is "gpu" or "cpu-reference".
JsonObject statsJson(const Prepared& p, const RenderStats& stats, std::string_view renderer);

/// vmls render's outputs: writeImages, OUT.json (statsJson) and, when asked, the heat map of
/// evaluations per pixel. Throws Error naming the scene for a non-finite pixel (a bug), before
/// anything is written.
void writeRenderOutputs(const std::filesystem::path& exr, const Prepared& p,
                        const Rendering& rendering, std::string_view renderer,
                        const std::optional<std::filesystem::path>& heatmap = std::nullopt);

/// An 8-bit sRGB RGBA capture of the window (alpha dropped) as a PNG.
void writeWindowShot(const std::filesystem::path& png, uint32_t width, uint32_t height,
                     const std::vector<uint8_t>& rgba);

}  // namespace vmls
