// Data larger than one binding on one device: the volume (or a rank's brick of it) rendered brick
// after brick (each with its ghosts, built, rendered and freed in turn), each brick's rays
// continuing from the colour the bricks in front left (docs/distributed.md).
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <vector>

#include "base/camera.h"
#include "base/rendering.h"
#include "distributed/brick_volume.h"
#include "gpu/vulkan_context.h"
#include "preint/preint_table.h"
#include "scene/prepared_scene.h"

namespace vmls {

class SceneRenderer;

/// The largest texel-buffer array the volume needs on the GPU (octree references, nodes,
/// samples or tets; a grid's samples count per part of its VMLS_VOLUME_PARTS), in elements.
size_t largestVolumeArray(const Prepared& p);

/// A region of the volume rendered on one device as a chain of bricks front to back: the
/// whole volume of one process, or a rank's brick. One brick when its arrays fit the binding
/// limit; else a k-d split of the region into as few sub-bricks as fit (each holds the ghosts
/// its faces need, from the region's samples), rendered one after the other, each continuing
/// the rays of the ones in front (Renderer::setRayStarts), so that early termination and the
/// image are as one render's.
class BrickChain {
public:
    /// What the chain renders: `inputs` at once (the region's data, settings and hull), or, past
    /// the binding limit, sub-bricks of `own` (its box; for a grid its cells in `grid`'s
    /// indices) selected from `grid` or `points` (which hold the ghosts `own` needs; tet_linear:
    /// the tets reaching each sub-brick, from `tets`). `whole`:
    /// the scene's preparation (settings, the whole data's box and octree root). `hullPart`:
    /// the region holds a part of the hull (SpanClip::depthAtEntry), else the inputs' hull is
    /// whole. `elementLimit` 0: the device's maxTexelBufferElements. Throws Error when no split
    /// fits.
    struct Region {
        RenderInputs inputs;
        const RegularGrid* grid = nullptr;
        const PointSet* points = nullptr;
        const TetTexels* tets = nullptr;      // tet_linear: the region's tets (indices into
        const PointSet* tetBalls = nullptr;   // points) and their bounding ellipsoids
        Brick own;
        bool hullPart = false;
        bool clip = false;  // cut rays to `own` even as one brick (a rank's brick)
    };
    BrickChain(const GpuContext& ctx, const Prepared& whole, const PreintTables& tables,
               Region region, size_t elementLimit = 0, int minBricks = 1);
    ~BrickChain();

    /// Exchanges a hull part's crossings for the depths at the region's entry (SpanClip).
    using DepthExchange = std::function<std::vector<int32_t>(const std::vector<int32_t>&)>;

    /// Renders every pixel's ray through the chain; `starts` / `finished` as
    /// Renderer::setRayStarts (empty: transparent). `exchange` for a region holding a hull part
    /// (called once per render, with the region's crossings).
    Rendering render(const CameraBasis& camera, const std::vector<vec4>& starts = {},
                     const std::vector<uint8_t>& finished = {}, const DepthExchange& exchange = {});

    size_t bricks() const { return m_parts.empty() ? 1 : m_parts.size(); }
    /// The most device bytes of one brick's volume (its samples and neighbour structure).
    uint64_t volumeBytes() const { return m_volumeBytes; }

private:
    const GpuContext& m_ctx;
    const Prepared& m_whole;
    const PreintTables& m_tables;
    Region m_region;
    double m_step = 0.0;
    std::unique_ptr<SceneRenderer> m_single;  // one brick: kept across renders
    std::vector<std::pair<Brick, BrickVolume>> m_parts;  // or the sub-bricks
    std::unique_ptr<Decomposition> m_split;
    uint64_t m_volumeBytes = 0;
};

/// Renders `p` on `ctx`: at once when every array of the volume fits `elementLimit` texels (0:
/// the device's maxTexelBufferElements), else in as few bricks as make each brick's arrays fit
/// (at least `minBricks`). Throws Error when the validation layer reported anything, a ray did
/// not finish, or no split makes the bricks fit.
Rendering renderFitting(const GpuContext& ctx, const Prepared& p, const PreintTables& tables,
                        const CameraBasis& camera, size_t elementLimit = 0, int minBricks = 1);

}  // namespace vmls
