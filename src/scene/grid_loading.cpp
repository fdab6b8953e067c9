// Dispatch over the sources of a regular grid, with the scene's dims and spacing checked first.
#include "scene/grid_loading.h"

#include <cmath>

#include "core/error.h"
#include "core/format_vec.h"
#include "volume/raw_volume.h"

namespace vmls {
namespace {

void checkDims(const VolumeParams& desc, const std::filesystem::path& sceneFile) {
    for (int a = 0; a < 3; ++a)
        if (desc.dims[a] < 2)
            fail(sceneFile.string(), ": [volume] dims = [", desc.dims.x, ", ", desc.dims.y, ", ",
                 desc.dims.z, "]: every axis needs at least 2 samples");
    for (int a = 0; a < 3; ++a)
        if (!(desc.spacing[a] > 0.0) || !std::isfinite(desc.spacing[a]))
            fail(sceneFile.string(), ": [volume] spacing = ", formatVec(desc.spacing),
                 ": every spacing must be finite and > 0");
}


}  // namespace

RegularGrid loadRegularGrid(const VolumeParams& desc, const std::filesystem::path& sceneFile) {
    checkDims(desc, sceneFile);
    if (desc.source == VolumeSource::Raw) return readRawVolume(desc, sceneFile);
    return sampleMarschnerLobb(desc.dims, desc.origin, desc.spacing);
}

dvec2 transferRange(const VolumeParams& desc, double minValue, double maxValue) {
    if (desc.range) return *desc.range;
    if (minValue < maxValue) return {minValue, maxValue};
    return {minValue - 0.5, maxValue + 0.5};
}

}  // namespace vmls
