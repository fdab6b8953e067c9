// The data formats vmls reads, named by a file's extension: one table that the scene reader
// (which source a file implies) and the volume readers (which reader a file goes to) share.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "base/options.h"

namespace vmls {

/// A format and the reader that takes it.
enum class DataFormat {
    LegacyVtk,   // .vtk: every legacy data set type
    VtkXml,      // .vti .vts .vtr .vtu .vtp
    Nrrd,        // .nrrd (attached data), .nhdr (detached)
    TetGen,      // .node (+ .ele), .ele (+ .node)
    PointTable,  // .xyzf, .txt: lines "x y z f"
    Raw,         // .raw: needs dims and dtype
};

/// The format of `file` by its extension, in any letter case; none for an extension vmls does not
/// know (PLOT3D grids have no fixed extension: a scene names source = "plot3d").
std::optional<DataFormat> dataFormatOf(const std::filesystem::path& file);

/// The [volume] source a file of this format is read as: Raw for .raw, Mesh for the formats that
/// describe themselves (whose data decide whether they are a grid, a mesh or points).
VolumeSource sourceOf(DataFormat format);

/// "vtk, vti, vts, vtr, vtu, vtp, nrrd, nhdr, node, ele, xyzf, txt, raw", for messages.
std::string knownDataExtensions();

}  // namespace vmls
