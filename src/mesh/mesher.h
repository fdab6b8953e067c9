// Tetrahedral meshes made with TetGen (libtet): the box of a regular volume with the volume sampled
// at the new vertices (any regular data set becomes an irregular one), and the inside of a closed
// surface (nonconvex domains such as a torus) with a value from a field.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "mesh/tet_mesh.h"

namespace vmls {

struct MeshingOptions {
    double maxVolume = 0.0;  // 'a': largest tet volume in world units^3; 0 = no bound
    size_t targetTets = 0;   // when > 0 (and maxVolume == 0): derive maxVolume from the domain
    double quality = 1.414;  // 'q': radius-edge bound (>= 1); 0 = no quality refinement
    size_t seedPoints = 0;   // random interior points inserted first (box only)
    uint64_t seed = 1;       // of those points
    bool verbose = false;    // print the TetGen switches and timings to stdout
};

/// A closed triangulated surface.
struct Surface {
    std::vector<dvec3> points;
    std::vector<Tri> triangles;  // counter-clockwise seen from outside
    std::filesystem::path file;
};

/// TetGen switches for options over a domain of volume `domainVolume` (with the derived 'a').
std::string tetgenSwitches(const MeshingOptions& options, double domainVolume);

/// The largest tet volume that gives about `tets` tets over `domainVolume` with TetGen's quality
/// refinement (calibrated on boxes: tets come out smaller than the bound).
double maxVolumeForTets(double domainVolume, size_t tets);

/// Tetrahedralizes `box`; every vertex gets value(x) at its position x clamped to the box, and
/// the values are named `valueName` (vmls mesh box samples a grid trilinearly).
TetMesh meshBox(const Box& box, const MeshingOptions& options, const std::filesystem::path& name,
                const std::function<double(const dvec3&)>& value, const std::string& valueName);

/// TetGen's Delaunay tetrahedralization of `points` (their convex hull; no refinement, so no
/// point is added and the indices are those of `points`); values zero. Throws Error naming
/// `name` when TetGen fails or does not return the points as given, and as validate() does
/// (duplicate points).
TetMesh delaunayMesh(const std::vector<dvec3>& points, const std::filesystem::path& name);

/// Reads .off or .stl (ASCII or binary; coincident STL corners merged). Throws Error naming the
/// file on malformed or truncated input.
Surface readSurface(const std::filesystem::path& file);
void writeOff(const Surface& surface, const std::filesystem::path& file);

/// A torus around the z axis: major radius R, minor radius r, `segments` quads around the axis
/// and segments / 2 (at least 3) around the tube.
Surface makeTorus(double R, double r, uint32_t segments);

/// Tetrahedralizes the inside of a closed surface (.off/.stl read with readSurface, .poly through
/// tetgenio::load_poly); values are zero (set them with applyField).
TetMesh meshSurfaceFile(const std::filesystem::path& file, const MeshingOptions& options);
TetMesh meshSurface(const Surface& surface, const MeshingOptions& options);

/// Named analytic fields: "x", "y", "z", "radius" (distance to the centre of the points' box),
/// "torus" (distance to the circle of radius R around the z axis through that centre).
std::function<double(const dvec3&)> namedField(const std::string& name, const Box& box, double R);
void applyField(TetMesh& mesh, const std::function<double(const dvec3&)>& field,
                const std::string& name);

}  // namespace vmls
