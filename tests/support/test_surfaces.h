// Procedural closed surfaces for tests and figures, with their analytic ray intervals where the
// shape allows it, and a minimal .off reader.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "hull/hull.h"

namespace vmls {

/// The box [lo, hi] as 12 triangles.
HullSurface cubeSurface(const dvec3& lo = dvec3(-1.0), const dvec3& hi = dvec3(1.0));

/// A torus around the z axis: tube centre radius R, tube radius r, `nu` segments around z and
/// `nv` around the tube (2 nu nv triangles). Its quads are planar (isosceles trapezoids).
HullSurface torusSurface(double R, double r, uint32_t nu, uint32_t nv);

/// Boundary of a union of unit voxels (cells [i, i+1] x [j, j+1] x [k, k+1] scaled by `cell`);
/// voxels must not touch along an edge or a vertex only (that boundary is non-manifold).
HullSurface voxelSurface(const std::vector<glm::ivec3>& voxels, double cell = 1.0);

/// A "U": two 1x1 columns of height 3 joined by a bottom bar of width 3 (depth 1), in voxels.
std::vector<glm::ivec3> uShapeVoxels();

/// Icosahedron subdivided `levels` times and projected onto the sphere of `radius` (20 4^levels
/// triangles).
HullSurface icosphereSurface(double radius, uint32_t levels);

/// Rounds the vertices to float (or to multiples of `grid` when grid > 0), so that the float GPU
/// and the double reference see the same geometry.
HullSurface quantized(HullSurface s, double grid = 0.0);

/// Reads an ASCII .off file of triangles (polygons are fanned).
HullSurface readOff(const std::string& path);

/// Analytic intervals (t >= 0) of a ray in the box [lo, hi]: the slab intersection.
std::vector<Interval> boxIntervals(const dvec3& lo, const dvec3& hi, const dvec3& origin,
                                   const dvec3& dir);
/// Analytic intervals of the union of voxels (merged where they touch).
std::vector<Interval> voxelIntervals(const std::vector<glm::ivec3>& voxels, double cell,
                                     const dvec3& origin, const dvec3& dir);
/// Analytic intervals of the polyhedral torus torusSurface(R, r, nu, nv): within each wedge of
/// angle 2 pi / nu it is a prism over a convex polygon, so the ray's part is a clipped segment.
std::vector<Interval> torusIntervals(double R, double r, uint32_t nu, uint32_t nv,
                                     const dvec3& origin, const dvec3& dir);

}  // namespace vmls
