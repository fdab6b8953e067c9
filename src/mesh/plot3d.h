// PLOT3D structured (curvilinear) grids: a reader of single- and multi-block 3-D whole-grid xyz + q
// files whose binary layout is detected from the exact file sizes, and a writer of every such
// layout.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/math.h"

namespace vmls {

/// A curvilinear grid: ni x nj x nk points, one value each, and the file's IBLANK values if any.
/// A multi-block file read whole is its first block here, with the others in moreBlocks.
///
/// IBLANK as PLOT3D defines it, and what vmls does with each value: 0 = a hole point (inside a
/// body or outside the flow): left out, with every cell it is a corner of; 1 = a field point and
/// 2 = a point on a solid wall: used; -n = a fringe (overset boundary) point whose values the flow
/// solver interpolated from grid n: used too, as a sample and as a cell corner, since its values
/// are valid. With every block read, overset blocks overlap and their union is the domain: the
/// hull's in/out counting takes the union of overlapping blocks, and MLS blends the samples of
/// both in the overlap, which agree there (the fringe values are the donor grid's).
struct CurvilinearGrid {
    glm::uvec3 dims{0};                    // ni, nj, nk
    std::vector<dvec3> points;             // index i + ni*(j + nj*k), the file's length unit
    std::vector<double> values;            // the chosen variable, one per point
    std::vector<int32_t> blank;            // IBLANK as in the file: empty = none (all 1)
    std::filesystem::path file, solution;  // xyz and q files
    std::string format;                    // e.g. "plot3d big-endian float32, no iblank"
    std::string valueName;                 // "density", "pressure", ...
    // q header: free-stream Mach number, angle of attack (degrees), Reynolds number, time.
    double mach = 0, alpha = 0, reynolds = 0, time = 0;
    uint32_t block = 1;       // this block's number in the file, 1-based as PLOT3D numbers grids
    uint32_t fileBlocks = 1;  // how many blocks the file has
    // Every block read: blocks 2 .. fileBlocks, each with its own dims, points, values, blank and
    // block (their other members are left empty; the first block's apply). Empty otherwise.
    std::vector<CurvilinearGrid> moreBlocks;

    /// Linear index of grid point (i, j, k), i fastest.
    size_t index(uint32_t i, uint32_t j, uint32_t k) const {
        return size_t(i) + size_t(dims.x) * (size_t(j) + size_t(dims.y) * size_t(k));
    }
    /// True unless IBLANK marks point i as a hole (0); 1, 2 and negative (fringe) are used.
    bool used(size_t i) const { return blank.empty() || blank[i] != 0; }
};

/// Reads a whole-grid 3-D PLOT3D xyz file and its q file; `variable` picks the value (one of
/// plot3dVariables(); derived ones use gamma = 1.4). Byte order, a block count, Fortran record
/// markers, float32/float64 and IBLANK are detected per file from its exact size (the q file may
/// end in zero padding). `block` picks one grid of the file, 1-based; 0 reads every block (the
/// first is the result, the others its moreBlocks). Throws Error naming the file and the problem
/// (a block beyond the file's count among them).
CurvilinearGrid readPlot3d(const std::filesystem::path& xyz, const std::filesystem::path& q,
                           const std::string& variable, uint32_t block = 0);

/// The binary layout writePlot3d produces.
struct Plot3dLayout {
    bool bigEndian = true;
    bool iblank = false;           // int32[N] after Z
    bool doublePrecision = false;  // float64 reals instead of float32
    bool fortranRecords = false;   // int32 byte counts before and after each record
    bool blockCount = false;       // a leading block count (always written for several blocks)
};

/// One block for writePlot3d: its dims, points (i fastest), IBLANK (empty: all 1, or none
/// without layout.iblank) and the 5 q arrays rho, rho u, rho v, rho w, rho E (or all empty).
struct Plot3dBlock {
    glm::uvec3 dims{0};
    std::vector<dvec3> points;
    std::vector<int32_t> blank;
    std::array<std::vector<double>, 5> q;
};

/// Writes a grid of one or more blocks (and the q file unless q is empty; every block then needs
/// its q arrays) in a chosen layout, for tests and fixtures. Each block's q header repeats mach,
/// alpha, re and time.
void writePlot3d(const std::filesystem::path& xyz, const std::filesystem::path& q,
                 const std::vector<Plot3dBlock>& blocks, const Plot3dLayout& layout,
                 double mach = 0.5, double alpha = 0, double re = 1e6, double time = 0);

/// Writes a single-block grid: writePlot3d of one Plot3dBlock (qArrays may be empty when q is).
void writePlot3d(const std::filesystem::path& xyz, const std::filesystem::path& q, glm::uvec3 dims,
                 const std::vector<dvec3>& points, const std::vector<int32_t>& blank,
                 const std::array<std::vector<double>, 5>& qArrays, const Plot3dLayout& layout,
                 double mach = 0.5, double alpha = 0, double re = 1e6, double time = 0);

/// The names readPlot3d accepts, for messages and docs.
const std::vector<std::string>& plot3dVariables();

}  // namespace vmls
