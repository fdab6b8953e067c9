// A regular grid from the scene's [volume]: the Marschner-Lobb volume or a raw file, and the
// scalar range its transfer function spans.
#pragma once

#include <filesystem>

#include "base/volume_params.h"
#include "volume/regular_grid.h"

namespace vmls {

/// Builds the grid a scene describes (samples Marschner-Lobb or reads the raw file).
/// Throws Error naming the scene file for bad dims or spacing, and the raw file for a missing,
/// short or long file and for NaN or infinite samples.
RegularGrid loadRegularGrid(const VolumeParams& desc, const std::filesystem::path& sceneFile);

/// Its samples [lo, hi] (inclusive per axis) only, at their place in the grid: what one rank of
/// a data-parallel render reads (a raw file row by row) or samples.
RegularGrid loadRegularGridBox(const VolumeParams& desc, const std::filesystem::path& sceneFile,
                               const glm::uvec3& lo, const glm::uvec3& hi);

/// The scalar range the transfer function is defined over: desc.range, or the data's min..max
/// (widened by 0.5 on each side when the data is constant).
dvec2 transferRange(const VolumeParams& desc, double minValue, double maxValue);

}  // namespace vmls
