// What one rendering returns, on the CPU or the GPU: the image, the MLS evaluations per pixel and
// the statistics that the stats JSON, the benchmark and the window read.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "base/image.h"

namespace vmls {

/// What one rank of a multi-process render (src/distributed) held and spent.
struct RankStats {
    int rank = 0;
    uint64_t samples = 0;      // volume samples held (data-parallel: its brick and ghosts)
    uint64_t ghosts = 0;       // of those, outside its brick
    uint64_t deviceBytes = 0;  // peak device memory of its buffers
    uint64_t volumeBytes = 0;  // of those, the volume's samples and neighbour structure
    uint64_t hostPeakBytes = 0;  // the process's peak resident memory (its whole run so far)
    uint64_t evaluations = 0;
    uint64_t bricks = 1;         // rendered one after another on its device (past one binding)
    uint64_t hullTriangles = 0;  // of its hull (a mesh's: the part reaching its brick)
    uint64_t continuedRays = 0;  // rays cast again from the colour in front, to end at the
                                 // opacity cutoff where one process's would (their evaluations
                                 // count in `evaluations`)
    double renderMs = 0.0;     // its GPU time (hull pass and ray casting)
    double compositeMs = 0.0;  // wall time of the compositing exchange and the gather
};

struct RenderStats {
    uint32_t width = 0, height = 0;
    uint64_t rays = 0;
    uint64_t mlsEvaluations = 0;
    uint32_t evaluationsMaxPerRay = 0;
    uint64_t fallbacks = 0;          // evaluations that fell back to a smaller basis (or, for
                                     // tet_linear, found no tet holding the point)
    uint64_t candidatesVisited = 0;  // MLS walks (GPU): samples tested against their support
    uint64_t neighboursUsed = 0;     // and those inside it, over every evaluation's first walk
    uint64_t unfinishedRays = 0;     // rays still live when the pass limit ran out (must be 0)
    uint32_t passes = 0;             // dispatches of the ray-casting kernel (all tiles)
    uint32_t tiles = 0;              // row bands rendered one after the other
    double laneOccupancy = 1.0;      // sum of evaluations / (8 x the most in each group of 8
                                     // neighbouring rays): the share of SIMD lanes kept busy
    uint32_t stepsPerPass = 0;       // bound on loop steps of one invocation in one pass
    bool skipEmpty = false;          // empty-space skipping was on
    double enteredLength = 0.0;      // ray length inside the domain, summed over the rays (world
                                     // units; over bricks and ranks too)
    double skippedLength = 0.0;      // and of it the length leapt over
    double transparentCells = 0.0;   // share of the macrocells the transfer function makes
                                     // transparent
    double tableMs = 0.0;            // preintegration table build, host wall time
    double renderMs = 0.0;           // GPU timestamps summed over passes (reference: wall time)
    double hullMs = 0.0;             // of renderMs, the hull pass (meshes: each ray's spans)
    std::string device;
    // Multi-process renders: "data" or "image", and each rank's figures (rank order); renderMs
    // is then the slowest rank's render plus the slowest compositing.
    std::string distribute;
    uint32_t bricks = 1;  // one process: bricks rendered one after the other (data past a binding)
    std::string compositing;  // data-parallel: "direct" (all-to-all) or "reduce_scatter"
    std::vector<RankStats> ranks;

    /// Of the ray length inside the domain, the share leapt over (weighted by length).
    double skippedShare() const { return enteredLength > 0.0 ? skippedLength / enteredLength : 0.0; }
};

/// An image with what it cost: MLS evaluations per pixel (row-major like the image) and totals.
struct Rendering {
    Image image;
    std::vector<uint32_t> evaluations;
    RenderStats stats;
};

/// Fills the totals of stats (rays, evaluations, mean/max per ray, lane occupancy for groups of
/// 8 horizontally neighbouring pixels, as a GPU subgroup of 8 sees them) from per-pixel counts.
void summarizeEvaluations(const std::vector<uint32_t>& evaluations, uint32_t width,
                          RenderStats& stats);

/// Adds the work of `part` (a brick's render, a continued ray's second one) to `into`: GPU time,
/// fallbacks, the MLS walks' counts, passes and tiles. Evaluations come from the per-pixel
/// counts (summarizeEvaluations).
void addWork(RenderStats& into, const RenderStats& part);

}  // namespace vmls
