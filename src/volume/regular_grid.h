// Regular grids of scalar samples, and the analytic Marschner-Lobb volume.
#pragma once

#include <algorithm>
#include <cstddef>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/math.h"

namespace vmls {

/// Samples on a regular grid. Sample (i,j,k) at origin + (i,j,k)*spacing, index i + nx*(j + ny*k).
struct RegularGrid {
    uvec3 dims{0};
    dvec3 origin{0.0};
    dvec3 spacing{1.0};
    std::vector<float> values;        // the samples, unless `borrowed` is set
    std::span<const float> borrowed;  // samples in memory the caller owns (a Python array), kept
    std::shared_ptr<const void> owner;  // alive by `owner`; then `values` is empty
    double minValue = 0.0;  // data min
    double maxValue = 0.0;  // data max

    /// The samples, wherever they are (every reader of a grid goes through this).
    std::span<const float> samples() const {
        return borrowed.data() ? borrowed : std::span<const float>(values);
    }
    /// Sets minValue and maxValue from the samples (which must not be empty).
    void updateValueRange();
    /// Throws Error "<what>: sample (i, j, k) = (...) is nan; every sample must be finite (this
    /// is the first bad one)" for the first non-finite sample.
    void checkFinite(const std::string& what) const;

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

/// The grid of `dims` samples at origin + (i,j,k)*spacing holding float(field(position)).
template <class F>
RegularGrid sampleGrid(const uvec3& dims, const dvec3& origin, const dvec3& spacing, F&& field) {
    RegularGrid grid;
    grid.dims = dims;
    grid.origin = origin;
    grid.spacing = spacing;
    grid.values.resize(size_t(dims.x) * dims.y * dims.z);
    for (uint32_t k = 0; k < dims.z; ++k)
        for (uint32_t j = 0; j < dims.y; ++j)
            for (uint32_t i = 0; i < dims.x; ++i)
                grid.values[grid.index(i, j, k)] = float(field(grid.position(i, j, k)));
    grid.updateValueRange();
    return grid;
}

/// The grid of `dims` samples at origin + (i,j,k)*spacing holding the Marschner-Lobb function.
RegularGrid sampleMarschnerLobb(const uvec3& dims, const dvec3& origin, const dvec3& spacing);

}  // namespace vmls
