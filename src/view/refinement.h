// Progressive frames of the window: previews at a reduced resolution while the view moves, then
// the full-resolution frame refined over the last preview in bands of rows, each within a frame
// budget, so that input stays live on a slow device or a large window.
#pragma once

#include <cstdint>

#include "base/camera.h"
#include "base/image.h"
#include "base/rendering.h"
#include "view/preview_scale.h"

namespace vmls {

/// The target host time of a refinement band, ms (previews: kPreviewBudgetMs of GPU time).
inline constexpr double kFrameBudgetMs = 100.0;
/// Previews shown after the view comes to rest, before refinement starts.
inline constexpr int kIdleFramesBeforeRefine = 2;

/// The rows [row0, row0 + rows) of `full`'s image as a camera of their own: the same rays.
CameraBasis bandCamera(const CameraBasis& full, uint32_t row0, uint32_t rows);

/// `image` scaled to width x height by nearest pixel.
Image upscaled(const Image& image, uint32_t width, uint32_t height);

/// Adds the stats of one band to those of its frame (counts and times summed, maxima kept).
void accumulate(RenderStats& total, const RenderStats& band);

}  // namespace vmls
