// Regular grids of scalar samples: the analytic Marschner-Lobb volume and raw files.
#pragma once

#include <algorithm>
#include <cstddef>
#include <filesystem>
#include <vector>

#include "core/math.h"
#include "io/scene.h"

namespace vmls {

/// Samples on a regular grid. Sample (i,j,k) at origin + (i,j,k)*spacing, index i + nx*(j + ny*k).
struct RegularGrid {
    uvec3 dims{0};
    dvec3 origin{0.0};
    dvec3 spacing{1.0};
    std::vector<float> values;
    double minValue = 0.0;  // data min
    double maxValue = 0.0;  // data max

    size_t index(uint32_t i, uint32_t j, uint32_t k) const {
        return size_t(i) + size_t(dims.x) * (size_t(j) + size_t(dims.y) * size_t(k));
    }
    dvec3 position(uint32_t i, uint32_t j, uint32_t k) const {
        return origin + dvec3(i, j, k) * spacing;
    }
    /// The domain [origin, origin + (dims-1)*spacing].
    Box box() const { return {origin, origin + dvec3(dims - uvec3(1)) * spacing}; }
    /// Length unit along rays: the smallest grid spacing, world units.
    double unit() const { return std::min(spacing.x, std::min(spacing.y, spacing.z)); }
};

/// Marschner-Lobb test function at a world position (f_M = 6, alpha = 0.25), values in [0, 1].
double marschnerLobb(const dvec3& p);
/// Its analytic gradient (world units).
dvec3 marschnerLobbGradient(const dvec3& p);

/// Builds the grid a scene describes (samples Marschner-Lobb or reads the raw file).
/// Throws Error naming the file on a missing/short/long file and on NaN or infinite samples.
RegularGrid loadRegularGrid(const VolumeDesc& desc, const std::filesystem::path& sceneFile);

/// The scalar range the transfer function is defined over: desc.range or data min..max
/// (widened by 0.5 on each side when the data is constant).
dvec2 transferRange(const VolumeDesc& desc, const RegularGrid& grid);

/// Fills a missing camera target with the box centre and a missing eye with
/// target + d * normalize(1, -1.6, 0.8), d = 1.1 * (half box diagonal) / sin(fov/2);
/// throws Error when eye == target or up is parallel to the view direction.
void resolveCamera(CameraDesc& camera, const RegularGrid& grid);
/// The same around any box (irregular data: the points' bounding box).
void resolveCamera(CameraDesc& camera, const Box& box);

}  // namespace vmls
