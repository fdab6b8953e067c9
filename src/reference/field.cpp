#include "reference/field.h"

#include "reference/mls_reference.h"

namespace vmls {

std::vector<dvec2> boxSpans(const Box& box, const dvec3& eye, const dvec3& dir) {
    double tNear, tFar;
    if (!intersectBox(box, eye, dir, tNear, tFar)) return {};
    return {dvec2(tNear, tFar)};
}

Field gridField(const RegularGrid& grid, const ReconstructionParams& params) {
    Field f;
    f.evaluate = [&grid, params](const dvec3& x) { return reconstruct(grid, params, x); };
    f.unit = grid.unit();
    const Box box = grid.box();
    f.spans = [box](const dvec3& eye, const dvec3& dir) { return boxSpans(box, eye, dir); };
    return f;
}

Field pointField(const PointSet& points, const RedundantOctree& octree,
                 const ReconstructionParams& params,
                 std::function<std::vector<dvec2>(const dvec3&, const dvec3&)> spans) {
    Field f;
    f.evaluate = [&points, &octree, params](const dvec3& x) {
        return mlsPoints(points, octree, params, x);
    };
    f.unit = points.unit;
    f.spans = std::move(spans);
    return f;
}

}  // namespace vmls
