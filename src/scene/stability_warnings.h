// What docs/stability.md found that applies to a scene's parameters, as warnings.
#pragma once

#include <string>
#include <vector>

namespace vmls {

struct Prepared;

/// Smallest MLS supports with no fallback (constant, linear, quadratic basis) on a regular grid
/// (spacings) and on a tet mesh's vertices (c x the k-th neighbour distance, k = 12): study 1 of
/// docs/stability.md (bench/stability/support.toml).
constexpr double kSafeGridSupport[3] = {0.85, 1.4, 1.8};
constexpr double kSafeMeshSupport[3] = {1.0, 1.4, 2.0};
/// Distance of the volume's centre from the origin, in length units, up to which the GPU image
/// stays within 1e-3 RMSE of the untranslated one: study 3.
constexpr double kFarFromOriginUnits = 1e12;

/// A support below the smallest safe one of its basis, a volume farther from the origin than the
/// GPU's float holds: one sentence each (empty when none applies). vmls info and render print them.
std::vector<std::string> stabilityWarnings(const Prepared& p);

}  // namespace vmls
