// A scene resolved into what a render needs (grid, camera, reconstruction, integration, lighting)
// and its preintegration tables: shared by vmls render, info and bench.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "io/scene.h"
#include "preint/preint_table.h"
#include "reference/integrator.h"
#include "reference/reconstruction.h"
#include "volume/regular_grid.h"

namespace vmls {

struct Prepared {
    Scene scene;
    RegularGrid grid;
    dvec2 range;
    ReconstructionParams mls;
    IntegratorSettings settings;
};

/// Loads the scene with its overrides; `truth` switches to the truth scheme.
Prepared prepare(const std::filesystem::path& scene, const std::vector<std::string>& overrides,
                 bool truth);

/// The preintegration tables of the scene's transfer function for the scheme's lengths; ms is set
/// to the build time. Progress shows on a terminal.
PreintTables buildTables(const Prepared& p, double& ms);

}  // namespace vmls
