// A render of one scene by every rank of an MPI launch: data-parallel (each rank a brick of the
// volume, its image composited in visibility order) or image-parallel (each rank a band of rows
// over the whole volume). docs/distributed.md explains both.
#pragma once

#include <memory>
#include <string>

#include "base/camera.h"
#include "base/rendering.h"
#include "gpu/vulkan_context.h"
#include "preint/preint_table.h"
#include "scene/prepared_scene.h"

namespace vmls {

enum class Distribute { Data, Image };
enum class Compositing { Direct, ReduceScatter };

struct DistributedOptions {
    Distribute mode = Distribute::Data;
    Compositing compositing = Compositing::Direct;
    bool ghosts = true;  // false: each brick holds only its own samples (seams; a diagnostic)
    size_t brickTexels = 0;  // > 0: a rank's brick is split where an array exceeds this many
                             // texels (a diagnostic; 0: the device's binding limit)
};

/// Parses "data" / "image" and "direct" / "reduce_scatter"; throws Error naming the choices.
Distribute parseDistribute(const std::string& text);
Compositing parseCompositing(const std::string& text);

struct BrickVolume;
class Decomposition;

/// A rank's preparation where the samples can be read in parts (scene/prepared_scene
/// readsInParts: a raw grid, the Marschner-Lobb grid): the scene with the whole grid's geometry
/// only (no samples), and the rank's brick of samples and ghosts, read alone; the value range
/// and the skipping ranges are reduced over the ranks. Collective.
struct PartPrepared {
    Prepared p;
    std::shared_ptr<const BrickVolume> brick;
    std::shared_ptr<const Decomposition> split;  // prepareByOneReader's (the others need none)
};
PartPrepared prepareInParts(Scene scene, bool truth, bool ghosts);

/// A rank's preparation where the file cannot be read in parts (meshes, curvilinear grids,
/// points, grids of other formats): rank 0 reads and prepares the whole volume (supports,
/// octree, hull, skipping ranges), splits it and sends every rank the scene's geometry, value
/// ranges, hull and split, and its brick's samples and ghosts; each rank builds its brick's
/// octree. Only rank 0 ever holds the whole volume. Collective.
PartPrepared prepareByOneReader(Scene scene, bool truth, bool ghosts);

/// Renders on every rank of MpiSession::current() (collective: every rank calls it with the same
/// scene); rank 0 returns the image, the per-pixel evaluations and the stats with every rank's
/// figures, the other ranks an empty Rendering. Throws Error on this rank's failures (the caller
/// stops every rank).
/// `read`: this rank's brick from prepareInParts or prepareByOneReader (p then holds no
/// samples); `split`: the decomposition it was cut by, where only the reader could compute it.
Rendering renderDistributed(const Prepared& p, const PreintTables& tables,
                            const CameraBasis& camera, GpuOptions gpu,
                            const DistributedOptions& options,
                            std::shared_ptr<const BrickVolume> read = nullptr,
                            std::shared_ptr<const Decomposition> split = nullptr);

}  // namespace vmls
