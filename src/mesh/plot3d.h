// PLOT3D structured (curvilinear) grids: a reader of single-block 3-D whole-grid xyz + q files
// whose binary layout is detected from the exact file sizes, and a writer of every such layout.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/math.h"

namespace vmls {

/// A curvilinear grid: ni x nj x nk points, one value each, and the file's IBLANK mask if any.
struct CurvilinearGrid {
    glm::uvec3 dims{0};                    // ni, nj, nk
    std::vector<dvec3> points;             // index i + ni*(j + nj*k), the file's length unit
    std::vector<double> values;            // the chosen variable, one per point
    std::vector<uint8_t> blank;            // IBLANK: empty = none, else 1 = use, 0 = blanked
    std::filesystem::path file, solution;  // xyz and q files
    std::string format;                    // e.g. "plot3d big-endian float32, no iblank"
    std::string valueName;                 // "density", "pressure", ...
    // q header: free-stream Mach number, angle of attack (degrees), Reynolds number, time.
    double mach = 0, alpha = 0, reynolds = 0, time = 0;

    /// Linear index of grid point (i, j, k), i fastest.
    size_t index(uint32_t i, uint32_t j, uint32_t k) const {
        return size_t(i) + size_t(dims.x) * (size_t(j) + size_t(dims.y) * size_t(k));
    }
    /// True unless IBLANK marks point i as blanked (0); every nonzero IBLANK (1 normal, 2 or
    /// negative for overset boundaries) is a point to use.
    bool used(size_t i) const { return blank.empty() || blank[i] != 0; }
};

/// Reads a whole-grid 3-D PLOT3D xyz file and its q file; `variable` picks the value (one of
/// plot3dVariables(); derived ones use gamma = 1.4). Byte order, an optional block count of 1,
/// Fortran record markers, float32/float64 and IBLANK are detected per file from its exact size
/// (the q file may end in zero padding). Throws Error naming the file and the problem.
CurvilinearGrid readPlot3d(const std::filesystem::path& xyz, const std::filesystem::path& q,
                           const std::string& variable);

/// The binary layout writePlot3d produces.
struct Plot3dLayout {
    bool bigEndian = true;
    bool iblank = false;           // int32[N] after Z
    bool doublePrecision = false;  // float64 reals instead of float32
    bool fortranRecords = false;   // int32 byte counts before and after each record
    bool blockCount = false;       // a leading block count (of 1)
};

/// Writes a single-block grid (and q file, given the 5 q arrays rho, rho u, rho v, rho w, rho E;
/// skipped when q is empty) in a chosen layout, for tests and fixtures; blank is written only
/// with layout.iblank (all ones when empty).
void writePlot3d(const std::filesystem::path& xyz, const std::filesystem::path& q, glm::uvec3 dims,
                 const std::vector<dvec3>& points, const std::vector<uint8_t>& blank,
                 const std::array<std::vector<double>, 5>& qArrays, const Plot3dLayout& layout,
                 double mach = 0.5, double alpha = 0, double re = 1e6, double time = 0);

/// The names readPlot3d accepts, for messages and docs.
const std::vector<std::string>& plot3dVariables();

}  // namespace vmls
