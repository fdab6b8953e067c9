// `vmls mesh ...`: make tetrahedral meshes with TetGen and report on mesh files.
#pragma once

namespace vmls {

/// Usage lines for the main usage text.
extern const char* const kMeshUsage;

/// argv[1] == "mesh"; parses the rest itself. Returns the exit code; throws Error on bad input.
int runMeshCommand(int argc, char** argv);

}  // namespace vmls
