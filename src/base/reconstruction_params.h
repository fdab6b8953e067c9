// The [reconstruction] section: how the field is reconstructed from the samples (Sec. 3), for the
// CPU reference and the GPU alike.
#pragma once

#include <cstdint>

#include "base/options.h"
#include "shared/raycast_layout.h"

namespace vmls {

/// Support factor c of meshes and points when the scene does not give one: 1.4 (was 1.2) has the
/// lowest error and no fallback inside the torso mesh (docs/stability.md, study 1).
constexpr double kMeshSupport = 1.4;

/// [reconstruction]: the method; for MLS its basis, weight, support and gradient.
struct ReconstructionParams {
    // The first seven in the order code may brace-initialize (basis, support, gradient, ...).
    Basis basis = Basis::Linear;
    double support = 2.4;         // grids: radius in spacings (per axis); meshes and points:
                                  // c of h_i = c * (distance to the k-th nearest sample)
    Gradient gradient = Gradient::Approximate;
    Method method = Method::Mls;
    Weight weight = Weight::Wendland;
    bool gpuWorldFrame = false;   // gpu_frame = "world": GPU positions in world coordinates
                                  // instead of relative to the domain's centre (for studies)
    double pivot = VMLS_PIVOT_RELATIVE;  // relative LDL^T pivot threshold, in [1e-8, 0.5]: a
                                  // pivot D_k <= pivot A_kk is undetermined (docs/stability.md)
    bool supportGiven = false;    // the scene set support (meshes default to kMeshSupport)
    uint32_t neighbours = 12;     // meshes and points: k
    NeighbourSearch neighbourSearch = NeighbourSearch::Grid;  // grids: index window or octree
    SupportShape supportShape = SupportShape::Ball;  // meshes and curvilinear grids
    double anisotropyLimit = 100.0;  // ellipsoids: longest / shortest semi-axis at most
    uint32_t octreeSubcells = 4;  // sub-cells per axis of an octree leaf, each with a mask of
                                  // the leaf's list (1: a query visits the whole list)

    /// The support factor c of irregular samples: the scene's, else kMeshSupport.
    double meshSupport() const { return supportGiven ? support : kMeshSupport; }
};

}  // namespace vmls
