// NRRD volumes (teem's format, written by 3D Slicer, ITK and microscopy tools) read as regular grids.
#pragma once

#include <filesystem>

#include "volume/regular_grid.h"

namespace vmls {

/// A 3-D NRRD volume (.nrrd with attached data, .nhdr with a detached data file) as a grid.
/// Magics NRRD0001..NRRD0005; every scalar type but block; encodings raw, text, hex, gzip and
/// bzip2; detached data in one file, a LIST or a printf-style series, with line and byte skip.
/// Spacing and origin come from `space directions` (which must be diagonal: an axis with a
/// negative direction is flipped, keeping every sample's world position) and `space origin`, or
/// from `spacings` and `axis mins`. A 4-D file whose first axis is a vector or colour (by `kinds`)
/// becomes the magnitude of that vector. Throws Error naming the file for anything it cannot
/// read, and for a NaN or infinite sample.
RegularGrid readNrrd(const std::filesystem::path& file);

}  // namespace vmls
