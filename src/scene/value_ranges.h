// The value ranges of empty-space skipping for a prepared scene: which samples can reach each
// macrocell, and how far the reconstruction can overshoot them (measured, then bounded).
#pragma once

#include <memory>

#include "base/reconstruction_params.h"
#include "skip/value_ranges.h"
#include "volume/regular_grid.h"

namespace vmls {

struct Prepared;

/// Overshoot bound of MLS on a regular grid with these parameters: the largest Lebesgue function
/// (sum |phi_i|) over positions every quarter spacing in a corner region of a grid (faces, edges,
/// corner and interior alike), times a safety factor. 1 for a constant basis.
double gridOvershootBound(const ReconstructionParams& mls, const glm::uvec3& dims);

/// The ranges of a regular grid reconstructed by mls (MLS by its index window, or a kernel).
std::shared_ptr<const ValueRangeGrid> gridValueRanges(const RegularGrid& grid,
                                                      const ReconstructionParams& mls);

/// The same in parts (the bricks of data-parallel ranks): a builder over the whole grid's box
/// (`whole` needs its geometry only), each part's samples added, the builders' raw ranges merged
/// (ValueRangeBuilder::rawRanges: least low, largest high), then finished with the whole grid's
/// dims and value range. gridValueRanges is these three steps over one part, the grid.
ValueRangeBuilder gridRangeBuilder(const RegularGrid& whole);
void addGridSamples(ValueRangeBuilder& builder, const RegularGrid& part,
                    const ReconstructionParams& mls);
std::shared_ptr<const ValueRangeGrid> finishGridRanges(ValueRangeBuilder& builder,
                                                       const RegularGrid& whole,
                                                       const ReconstructionParams& mls);
struct IrregularVolume;
/// The ranges of scattered samples by MLS through their octree, or of tet_linear's tets.
std::shared_ptr<const ValueRangeGrid> pointValueRanges(const IrregularVolume& v,
                                                       const ReconstructionParams& mls);

/// The ranges for p's volume and reconstruction, or null where no bound is known (the analytic
/// Marschner-Lobb function) or [integration] skip_empty is false.
std::shared_ptr<const ValueRangeGrid> buildValueRanges(const Prepared& p);

}  // namespace vmls
