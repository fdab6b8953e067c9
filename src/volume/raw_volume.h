// Raw sample files: a regular grid read with the dtype, byte order and header of [volume], with
// the file size and every sample checked.
#pragma once

#include <filesystem>

#include "base/volume_params.h"
#include "volume/regular_grid.h"

namespace vmls {

/// The grid of desc.dims samples at desc.origin + (i,j,k)*desc.spacing read from desc.file.
/// Throws Error naming the file (and the scene file `sceneFile` it came from) when it is missing,
/// shorter or longer than the samples and header, or holds a NaN or infinite sample.
RegularGrid readRawVolume(const VolumeParams& desc, const std::filesystem::path& sceneFile);

/// The samples [lo, hi] (inclusive, per axis) of that grid: what one rank of a data-parallel
/// render reads (its brick and ghosts), row by row; the same checks of the file.
RegularGrid readRawVolumeBox(const VolumeParams& desc, const std::filesystem::path& sceneFile,
                             const glm::uvec3& lo, const glm::uvec3& hi);

}  // namespace vmls
