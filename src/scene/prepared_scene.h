// A scene resolved into what a render needs: the volume (a grid, or irregular samples with their
// supports, octree and hull), the transfer range, the camera, and the settings of the integrators.
// Shared by vmls render, info, bench and view.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "base/integrator_settings.h"
#include "base/scene.h"
#include "reference/field.h"
#include "render/scene_renderer.h"
#include "scene/irregular_volume.h"
#include "skip/value_ranges.h"
#include "volume/regular_grid.h"

namespace vmls {

struct AutoChoice;

struct Prepared {
    Scene scene;       // with the camera resolved (eye and target set)
    RegularGrid grid;  // irregular data: a placeholder holding the value range
    std::shared_ptr<IrregularVolume> irregular;
    dvec2 range;       // the transfer function's scalar range
    // Empty-space skipping: the value range of every macrocell (scene/value_ranges.h), or none.
    std::shared_ptr<const ValueRangeGrid> ranges;
    // scheme = "auto": what the pilot chose (scene.integration holds the choice), or none.
    std::shared_ptr<const AutoChoice> autoChoice;

    /// The length unit along rays, world units.
    double unit() const { return irregular ? irregular->points.unit : grid.unit(); }
    /// The scene's [integration] and [lighting] as the integrators take them.
    IntegratorSettings settings() const;
    /// What the CPU reference integrates.
    Field field() const;
    /// What the GPU renderer draws (pointers into this preparation, which must outlive it).
    RenderInputs renderInputs() const;
};

/// Loads the scene with its overrides; `truth` switches to the truth scheme.
Prepared prepare(const std::filesystem::path& scene, const std::vector<std::string>& overrides,
                 bool truth);

struct VolumeData;

/// The same for a scene already loaded (an edited one: vmls view, the Python module). `samples`
/// are the volume when [volume] source = "memory" (and only then); they are copied (a grid whose
/// samples are borrowed stays borrowed).
Prepared prepareScene(Scene scene, bool truth = false, const VolumeData* samples = nullptr);

/// Whether a scene's samples can be read in parts (source = "raw" or "marschner_lobb" on its index
/// window; neither the octree nor per-sample supports need the whole grid).
bool readsInParts(const Scene& scene);

/// The preparation of such a scene without its samples: the grid's geometry (dims, origin with
/// the translation, spacing; no values), the resolved camera and the checks of prepareScene. The
/// value range, the transfer range and the skipping ranges are the caller's, who reads the parts
/// (a data-parallel rank: src/distributed).
Prepared prepareGridGeometry(Scene scene, bool truth);

}  // namespace vmls
