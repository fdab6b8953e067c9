// The [volume] section: where the samples come from (an analytic grid, a raw file, a mesh or
// points file, a PLOT3D curvilinear grid) and how to read them.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "base/options.h"
#include "core/math.h"

namespace vmls {

/// [volume]. A regular grid's sample (i,j,k) sits at origin + (i,j,k)*spacing, stored x fastest.
struct VolumeParams {
    VolumeSource source = VolumeSource::MarschnerLobb;
    uvec3 dims{41, 41, 41};           // samples per axis, each >= 2
    dvec3 origin{-1.0, -1.0, -1.0};   // world position of sample (0,0,0)
    dvec3 spacing{0.05, 0.05, 0.05};  // world distance between samples per axis, each > 0
    std::optional<dvec2> range;       // scalar range of the transfer function; default data min..max
    std::filesystem::path file;       // raw, mesh: absolute path (resolved relative to the scene file)
    std::string array;                // mesh (VTK): the point array of the values; empty = first;
                                      // plot3d: the variable (default "density")
    std::filesystem::path solution;   // plot3d: the q file (file is the xyz grid)
    uint32_t block = 0;               // plot3d: the grid to read, 1-based; 0 = every block
    dvec3 translate{0.0};             // added to every position of the data (world)
    DType dtype = DType::U8;          // raw: sample type
    bool bigEndian = false;           // raw: byte_order = "little" | "big"
    uint64_t headerBytes = 0;         // raw: bytes skipped at the start of the file

    /// A tet mesh, scattered points or a curvilinear grid: samples without a grid's index.
    bool irregular() const {
        return source == VolumeSource::Mesh || source == VolumeSource::Plot3d;
    }
};

}  // namespace vmls
