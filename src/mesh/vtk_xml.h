// Reader of VTK's XML data sets (.vti .vts .vtr .vtu .vtp, serial files of one or more pieces)
// into the same VtkDataset the legacy reader gives, so that scene/volume_data turns both into
// grids, curvilinear grids, meshes and scattered points alike.
#pragma once

#include <filesystem>

#include "mesh/mesh_io.h"

namespace vmls {

/// .vti .vts .vtr .vtu .vtp (VTK XML, serial, one or more Pieces) as a VtkDataset (mesh/mesh_io.h):
/// ImageData -> "structured_points" (dims from WholeExtent, origin moved to the extent's start;
/// a Direction other than the identity is refused), StructuredGrid -> "structured_grid",
/// RectilinearGrid -> "rectilinear_grid" (points made from the coordinates, x fastest),
/// UnstructuredGrid -> "unstructured_grid" (linear solids split into tets by addVtkCells; only
/// vertex cells or none = scattered points), PolyData -> "polydata" (the points as scattered
/// samples; its cells counted in skippedCells). Every encoding VTK writes (ascii, binary, appended
/// raw and base64), header_type UInt32 and UInt64, the zlib, LZ4 and LZMA compressors, both byte
/// orders and the numeric types Int8 .. Float64; one warning line on stderr when a value is not
/// exactly a float. The point array is options.arrayName, else the PointData's Scalars, else the
/// first one-component array, else the first (several components give the magnitude, valueName
/// "|name|"). Throws Error naming the file and the problem for anything malformed.
VtkDataset readVtkXml(const std::filesystem::path& file, const MeshReadOptions& options = {});

}  // namespace vmls
