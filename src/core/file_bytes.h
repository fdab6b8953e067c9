// Reading a whole file into memory, with the messages every reader gives for a missing file, a
// folder or a failed read.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace vmls {

/// The bytes of `file`. Throws Error "FILE: is a directory, not a KIND", "cannot open KIND FILE"
/// or "FILE: read error"; `kind` names what the caller reads ("mesh file", "PLOT3D grid file").
std::string readFileBytes(const std::filesystem::path& file, std::string_view kind);

}  // namespace vmls
