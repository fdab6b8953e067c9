// Dispatch over the sources of a regular grid, with the scene's dims and spacing checked first.
#include "scene/grid_loading.h"

#include "core/error.h"
#include "scene/volume_data.h"
#include "volume/raw_volume.h"

namespace vmls {

RegularGrid loadRegularGrid(const VolumeParams& desc, const std::filesystem::path& sceneFile) {
    checkGridGeometry(desc.dims, desc.spacing, sceneFile.string() + ": [volume]");
    if (desc.source == VolumeSource::Raw) return readRawVolume(desc, sceneFile);
    return sampleMarschnerLobb(desc.dims, desc.origin, desc.spacing);
}

RegularGrid loadRegularGridBox(const VolumeParams& desc, const std::filesystem::path& sceneFile,
                               const glm::uvec3& lo, const glm::uvec3& hi) {
    checkGridGeometry(desc.dims, desc.spacing, sceneFile.string() + ": [volume]");
    if (desc.source == VolumeSource::Raw) return readRawVolumeBox(desc, sceneFile, lo, hi);
    return sampleMarschnerLobb(hi - lo + glm::uvec3(1u), desc.origin + dvec3(lo) * desc.spacing,
                               desc.spacing);
}

dvec2 transferRange(const VolumeParams& desc, double minValue, double maxValue) {
    if (desc.range) return *desc.range;
    if (minValue < maxValue) return {minValue, maxValue};
    return {minValue - 0.5, maxValue + 0.5};
}

}  // namespace vmls
