// What a ray integrates, whatever the data: the reconstructed field at a point, the length unit
// along rays, and the spans of a ray that lie inside the domain (the box of a regular grid, or
// the inside of a possibly nonconvex hull: several spans per ray).
#pragma once

#include <functional>
#include <vector>

#include "points/octree.h"
#include "points/point_set.h"
#include "reference/reconstruction.h"
#include "skip/value_ranges.h"

namespace vmls {

struct Field {
    std::function<FieldSample(const dvec3&)> evaluate;
    double unit = 1.0;  // world length of one unit along rays
    /// The [t_in, t_out] spans of the ray eye + t dir (t >= 0, ascending, disjoint).
    std::function<std::vector<dvec2>(const dvec3& eye, const dvec3& dir)> spans;
    /// Value ranges per macrocell for empty-space skipping (not owned), or none.
    const ValueRangeGrid* ranges = nullptr;
};

/// The box's one span (none when the ray misses it).
std::vector<dvec2> boxSpans(const Box& box, const dvec3& eye, const dvec3& dir);

/// A regular grid with its reconstruction, over its box; unit = the smallest spacing.
Field gridField(const RegularGrid& grid, const ReconstructionParams& params);

/// Scattered samples by MLS through the octree, unit = the points' unit, over `spans`.
Field pointField(const PointSet& points, const RedundantOctree& octree,
                 const ReconstructionParams& params,
                 std::function<std::vector<dvec2>(const dvec3&, const dvec3&)> spans);

}  // namespace vmls
