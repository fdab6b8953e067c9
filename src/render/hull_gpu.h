// The hull on the GPU: uploads a Hull's flattened BVH and triangles as texel buffers and runs
// shaders/hull_intervals.comp for camera rays or explicit rays, in tiles, reading the intervals
// back. A camera's rays test the triangles of their screen tile (hull/hull_bins.h, binned on the
// host for every view) and walk the BVH only where a tile's list would be long; the dispatch
// covers only the tiles that hold triangles. The renderer of irregular data binds the same views
// (VMLS_BINDING_HULL_*).
#pragma once

#include <memory>
#include <vector>

#include "gpu/compute_kernel.h"
#include "gpu/gpu_buffer.h"
#include "hull/hull.h"
#include "base/camera.h"
#include "shared/hull_layout.h"

namespace vmls {

struct HullGpuResult {
    std::vector<shared::HullRayIntervals> rays;  // one per ray (camera: row-major pixels)
    std::vector<shared::HullRay> echoed;         // camera rays as the GPU made them (on request)
    double gpuMs = 0.0;                          // GPU timestamps summed over the tiles
    uint32_t tiles = 0;
    uint32_t truncated = 0;   // rays whose traversal ran out of loop trips (flag TRUNCATED)
    uint32_t overflowed = 0;  // rays with more hits or intervals than the limits
    uint32_t maxTrips = 0;    // most loop trips of one invocation
    // Camera rays: the dispatched pixels (the tiles that hold triangles), the tiles' list
    // entries and the tiles that walk the BVH (every tile when the lists are off).
    size_t dispatched = 0, listed = 0;
    uint32_t walkedTiles = 0;
    double binMs = 0.0;  // the host's binning of this view
};

class HullGpu {
public:
    /// The GPU works in coordinates relative to `origin` (world), so that float keeps its digits
    /// for a hull far from 0 (the renderer passes the hull's centre).
    HullGpu(const GpuContext& ctx, const Hull& hull, const dvec3& origin = dvec3(0.0));

    /// Intervals of every pixel's ray (t in world units from the eye, which does not depend on
    /// the origin); `echo` also returns the float rays the GPU used (relative to the origin).
    HullGpuResult intervals(const CameraBasis& camera, bool echo = false);
    /// Intervals of explicit rays, their origins relative to the origin (t in units of |dir|).
    HullGpuResult intervals(const std::vector<shared::HullRay>& rays);
    /// The crossings of every pixel's ray within `clip` (world), unpaired: HullRayIntervals
    /// holds up to VMLS_HULL_MAX_INTERVALS of them as (t, 1 = entering) in ray order (a brick's
    /// part of the hull, which alone cannot tell inside from outside).
    HullGpuResult hits(const CameraBasis& camera, const Box& clip);

    /// Loop-trip budget of one invocation (below lavapipe's 65,535); tests may lower it.
    void setTripBudget(uint32_t trips) { m_tripBudget = trips; }
    /// Compiles the pipeline for a camera's rays (or given rays) if not yet done; the passes call
    /// it, a caller may call it early to take the compile out of the first frame.
    ComputeKernel& prepareKernel(bool camera);
    /// Rays per tile (output buffers are allocated for one tile).
    void setTileRays(uint32_t rays) { m_tileRays = rays; }
    /// Camera rays: whether they test their screen tile's triangles (true, the default) or all
    /// walk the BVH over the whole image; the intervals are the same. Tests compare the two.
    void setTileLists(bool on) { m_tileLists = on; }
    /// Most triangles of a tile's list (within the trip budget); a tile with more walks the BVH.
    void setTileListCap(uint32_t triangles) { m_tileListCap = triangles; }

    vk::BufferView nodeView() const { return *m_nodeView; }
    vk::BufferView triangleView() const { return *m_triangleView; }
    size_t bytes() const { return m_bytes; }

private:
    HullGpuResult run(uint32_t mode, const CameraBasis* camera, const std::vector<shared::HullRay>* rays,
                      bool echo, const Box* clip = nullptr);

    const GpuContext& m_ctx;
    GpuBuffer m_nodes;
    GpuBuffer m_triangles;
    GpuBuffer m_noBins;  // bound where no tile lists are read: one tile that walks
    vk::raii::BufferView m_nodeView{nullptr};
    vk::raii::BufferView m_triangleView{nullptr};
    vk::raii::BufferView m_noBinsView{nullptr};
    std::vector<vec4> m_leafTriangles;  // the triangle texels, for binning on the host
    size_t m_bytes = 0;
    std::unique_ptr<ComputeKernel> m_kernels[2];  // rays given, rays of a camera
    dvec3 m_origin{0.0};
    uint32_t m_tripBudget = 60000;
    uint32_t m_tileRays = 1u << 18;  // a 512 x 512 image in one dispatch (each costs ~5 ms on lavapipe)
    bool m_tileLists = true;
    uint32_t m_tileListCap = 256;
};

}  // namespace vmls
