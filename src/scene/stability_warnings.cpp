// The findings of docs/stability.md checked against a prepared scene.
#include "scene/stability_warnings.h"

#include "core/error.h"
#include "scene/prepared_scene.h"

namespace vmls {

std::vector<std::string> stabilityWarnings(const Prepared& p) {
    std::vector<std::string> out;
    const ReconstructionParams& rec = p.scene.reconstruction;
    if (rec.method == Method::Mls && !(p.irregular && p.irregular->points.ellipsoidal())) {
        // Study 1 (bench/stability/support.toml): the smallest supports with no fallback.
        const bool irregular = p.irregular && !p.irregular->fromGrid;
        const int b = int(rec.basis);
        const double support = irregular ? rec.meshSupport() : rec.support;
        const double safe = irregular ? kSafeMeshSupport[b] : kSafeGridSupport[b];
        if (support < safe)
            out.push_back(cat("support ", support, irregular ? "" : " spacings",
                              " is below the smallest safe support of the ", toString(rec.basis), " basis (", safe, irregular ? " x the k-th neighbour distance" : " spacings",
                              "): some evaluations will fall back to a smaller basis "
                              "(docs/stability.md, study 1)"));
    }
    // Study 3 (bench/stability/far_from_origin.toml): the GPU works relative to the domain's
    // centre, which holds until double itself cannot resolve the length unit.
    const Box box = p.irregular ? p.irregular->box : p.grid.box();
    const double distance = glm::length(0.5 * (box.lo + box.hi)) / p.unit();
    if (distance > kFarFromOriginUnits)
        out.push_back(cat("the volume lies ", distance, " length units from the origin, beyond the ",
                          kFarFromOriginUnits, " up to which the GPU image was measured to hold "
                          "(docs/stability.md, study 3); translate the data nearer to 0"));
    return out;
}

}  // namespace vmls
