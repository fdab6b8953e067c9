// [integration] scheme = "auto": the cheapest integration (the standard scheme's step, or the
// adaptive scheme's l_min, l_max and epsilon) that meets target_rmse for this scene and view,
// chosen from a low-resolution pilot of the same view against a pilot truth.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "base/integration_params.h"
#include "gpu/vulkan_context.h"
#include "io/stats_json.h"

namespace vmls {

struct Prepared;

/// The pilot's longest image side, pixels (a smaller image is piloted at its own size).
constexpr uint32_t kAutoPilotSize = 64;
/// A candidate qualifies when the upper bound of its pilot RMSE is at most this share of
/// target_rmse: the rest of the pilot's misestimate of the full-size RMSE, beyond its statistics
/// (bench/results/auto.md).
constexpr double kAutoMargin = 0.75;
/// One configuration the pilot rendered.
struct AutoCandidate {
    IntegrationParams integration;  // scheme standard or adaptive
    double rmse = 0.0;              // against the pilot truth, premultiplied RGB
    double rmseBound = 0.0;         // its ~97.5% upper bound (MSE + 2 standard errors over the
                                    // pixels): what qualifies a candidate
    uint64_t evaluations = 0;       // MLS evaluations of the pilot image
    double gpuMs = 0.0;             // the pilot's GPU time, ms, the better of two renders: what
                                    // candidates are ranked by
    /// "standard step 0.5" or "adaptive l_min 0.25 l_max 4 epsilon 0.03".
    std::string label() const;
};

/// What scheme = "auto" chose and how.
struct AutoChoice {
    IntegrationParams requested;        // the scene's [integration] (scheme = "auto")
    IntegrationParams chosen;           // what the renders use
    double targetRmse = 0.0;
    double margin = kAutoMargin;        // candidates qualify at pilot RMSE <= margin x target
    double pilotRmse = 0.0;             // the choice's
    double pilotRmseBound = 0.0;        // and its upper bound
    uint32_t pilotWidth = 0, pilotHeight = 0;
    double pilotTruthStep = 0.0;        // units: truth_step, or coarser when that is too slow
    double pilotMs = 0.0;               // host wall time of the whole pilot, tables included
    double tableMs = 0.0;               // of it: the preintegration tables
    double truthMs = 0.0;               // and the truth render (host wall time)
    uint64_t truthEvaluations = 0;      // MLS evaluations of the pilot truth
    bool met = false;                   // a candidate qualified (else the most accurate was taken)
    std::vector<AutoCandidate> candidates;  // in the order rendered
    std::optional<std::string> warning;     // no candidate met the target, or the truth was coarsened

    /// One line: the choice, its pilot RMSE against the target, the pilot's size and time.
    std::string summary() const;
    /// The stats JSON's auto_choice object.
    JsonObject json() const;
};

/// Resolves scheme = "auto" in `p` (nothing for any other scheme): renders a pilot of the scene's
/// view at kAutoPilotSize with the truth scheme and with a ladder of standard steps and adaptive
/// settings on `ctx`, and takes the cheapest by the pilot's GPU time whose pilot RMSE is at most
/// kAutoMargin x target_rmse, else the most accurate one. (Not by evaluations: per evaluation
/// the adaptive scheme costs 1.7x the standard one on grids, but on meshes the standard scheme's
/// passes cost more than its evaluations, which the GPU time of the same view sees and a count
/// does not; the pilot has the full image's evaluations and passes per ray.) p.scene.integration
/// becomes the choice and p.autoChoice records it. Progress shows unless `quiet`.
void resolveAutoScheme(Prepared& p, const GpuContext& ctx, bool quiet = false);

/// The same on a context of its own made from `gpu`; throws Error when the validation layer (if
/// enabled) reported anything.
void resolveAutoScheme(Prepared& p, const GpuOptions& gpu, bool quiet = false);

}  // namespace vmls
