// The pilot of scheme = "auto": the scene's view at a low resolution, its truth, and a ladder of
// standard steps and adaptive settings, searched from cheap to costly. Every candidate's lengths
// lie on one halving chain from the coarsest step, so that its tables are slices of one build.
#include "scene/auto_scheme.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <iomanip>
#include <optional>
#include <sstream>
#include <tuple>
#include <utility>

#include "base/camera.h"
#include "core/error.h"
#include "core/progress.h"
#include "io/image_compare.h"
#include "render/scene_renderer.h"
#include "scene/prepared_scene.h"
#include "scene/tables.h"

namespace vmls {
namespace {

/// Standard steps and adaptive l_max halve from the coarsest step down this many times at most.
constexpr int kStandardRungs = 8;
/// Adaptive candidates: l_max = coarsest step x 2^-k for k below this, l_min = l_max / 16 (the
/// ratio of the paper's and the bench's settings), and these thresholds (Eq. 17), loosest first.
constexpr int kAdaptiveRungs = 4;
constexpr double kAdaptiveRatio = 16.0;
constexpr double kEpsilons[] = {0.1, 0.03, 0.01};
/// The coarsest step leaves about this many samples along the volume box's diagonal.
constexpr double kSamplesPerDiagonal = 8.0;
/// MLS evaluations the pilot truth may take (a few seconds on lavapipe); beyond them its step is
/// doubled until it fits, but stays at most a quarter of the finest standard candidate.
constexpr double kTruthEvaluations = 6e6;

/// v with `digits` significant digits.
std::string num(double v, int digits = 4) {
    std::ostringstream s;
    s << std::setprecision(digits) << v;
    return s.str();
}

/// The tables of every length top x 2^-j, j = 0, 1, ..., built as candidates ask for them (finer
/// levels appended), and sliced for each candidate.
class TableChain {
public:
    TableChain(const Scene& scene, dvec2 range, double top)
        : m_scene(scene), m_range(range), m_top(top) {}

    PreintTables tables(const IntegrationParams& integration) {
        const std::vector<double> lengths = tableLengths(integration);
        const int first = level(lengths.front());
        const int last = first + int(lengths.size()) - 1;
        if (last >= m_levels) {
            std::vector<double> missing;
            for (int j = m_levels; j <= last; ++j) missing.push_back(std::ldexp(m_top, -j));
            double ms = 0.0;
            // The quadrature step the candidate's own build would take.
            const double maxStep = tableQuadratureStep(integration, lengths);
            PreintTables built = buildTables(m_scene, m_range, missing, maxStep, ms, true);
            m_ms += ms;
            if (m_levels == 0) {
                m_chain = std::move(built);
            } else {
                m_chain.lengths.insert(m_chain.lengths.end(), built.lengths.begin(),
                                       built.lengths.end());
                m_chain.texels.insert(m_chain.texels.end(), built.texels.begin(),
                                      built.texels.end());
            }
            m_levels = last + 1;
        }
        PreintTables t;
        t.size = m_chain.size;
        t.range = m_chain.range;
        t.weighted = m_chain.weighted;
        t.lengths.assign(m_chain.lengths.begin() + first, m_chain.lengths.begin() + last + 1);
        const size_t perLevel = size_t(t.size) * t.size * (t.weighted ? 2 : 1);
        t.texels.assign(m_chain.texels.begin() + ptrdiff_t(perLevel * size_t(first)),
                        m_chain.texels.begin() + ptrdiff_t(perLevel * size_t(last + 1)));
        return t;
    }
    double ms() const { return m_ms; }

private:
    int level(double length) const {
        const int j = int(std::lround(std::log2(m_top / length)));
        if (j < 0 || std::abs(std::ldexp(m_top, -j) - length) > 1e-9 * length)
            fail("internal: the auto pilot's length ", length, " is not on its chain from ", m_top);
        return j;
    }

    const Scene& m_scene;
    dvec2 m_range;
    double m_top;
    PreintTables m_chain;
    int m_levels = 0;
    double m_ms = 0.0;
};

/// Renders the pilot view of a prepared scene with any integration.
class Pilot {
public:
    Pilot(const Prepared& p, const GpuContext& ctx, uint32_t width, uint32_t height)
        : m_p(p), m_ctx(ctx) {
        CameraParams camera = p.scene.camera;
        camera.width = width;
        camera.height = height;
        m_camera = makeCameraBasis(camera);
    }

    /// `times` renders (the first of a pipeline on lavapipe costs up to 10x the next, which
    /// would rank a candidate by its compile); stats.renderMs is the least GPU time of them.
    Rendering render(const IntegrationParams& integration, const PreintTables& tables,
                     int times = 1) {
        RenderInputs in = m_p.renderInputs();
        in.settings = IntegratorSettings::of(integration, m_p.scene.lighting, m_p.range, m_p.unit());
        SceneRenderer renderer(m_ctx, in, tables);
        Rendering r;
        double least = INFINITY;
        for (int i = 0; i < times; ++i) {
            r = renderer.render(m_camera);
            if (r.stats.unfinishedRays > 0)
                fail(r.stats.unfinishedRays, " rays of the auto scheme's pilot did not finish "
                     "within ", r.stats.passes, " passes; this is a bug, please report it");
            least = std::min(least, r.stats.renderMs);
        }
        r.stats.renderMs = least;
        return r;
    }

private:
    const Prepared& m_p;
    const GpuContext& m_ctx;
    CameraBasis m_camera;
};

IntegrationParams standardAt(IntegrationParams base, double step) {
    base.scheme = Scheme::Standard;
    base.step = step;
    return base;
}

IntegrationParams adaptiveAt(IntegrationParams base, double lMax, double epsilon) {
    base.scheme = Scheme::Adaptive;
    base.lMax = lMax;
    base.lMin = lMax / kAdaptiveRatio;
    base.epsilon = epsilon;
    return base;
}

Box volumeBox(const Prepared& p) { return p.irregular ? p.irregular->box : p.grid.box(); }

/// The RMSE of `a` against `b` over premultiplied RGB (compareImages's) and its upper bound at
/// about 97.5%: the mean squared error plus twice its standard error over the pixels. An error
/// that lives in a few pixels (a thin isosurface's rim) is estimated loosely by a small pilot.
std::pair<double, double> rmseWithBound(const Image& a, const Image& b) {
    const double rmse = compareImages(a, b).rmse;
    const size_t n = a.pixels.size();
    double sum = 0.0, sum2 = 0.0;
    for (size_t i = 0; i < n; ++i) {
        const vec4 d = a.pixels[i] - b.pixels[i];
        const double e = (double(d.x) * d.x + double(d.y) * d.y + double(d.z) * d.z) / 3.0;
        sum += e;
        sum2 += e * e;
    }
    const double mean = sum / double(n);
    const double variance = std::max(0.0, sum2 / double(n) - mean * mean);
    const double standardError = std::sqrt(variance / double(std::max<size_t>(n - 1, 1)));
    return {rmse, std::sqrt(mean + 2.0 * standardError)};
}

}  // namespace

std::string AutoCandidate::label() const {
    if (integration.scheme == Scheme::Adaptive)
        return cat("adaptive l_min ", num(integration.lMin), " l_max ", num(integration.lMax),
                   " epsilon ", num(integration.epsilon),
                   integration.subdivision == Subdivision::Predicted ? " predicted" : "");
    return cat("standard step ", num(integration.step));
}

std::string AutoChoice::summary() const {
    AutoCandidate c;
    c.integration = chosen;
    return cat("auto: ", c.label(), " (pilot RMSE ", num(pilotRmse, 3), ", bound ",
               num(pilotRmseBound, 3), met ? " <= " : " > ", margin, " x target ", targetRmse, "; pilot ", pilotWidth, "x", pilotHeight,
               ", truth step ", pilotTruthStep, ", ", candidates.size(), " candidates, ",
               std::lround(pilotMs), " ms)");
}

JsonObject AutoChoice::json() const {
    JsonObject j;
    j.set("scheme", toString(chosen.scheme));
    if (chosen.scheme == Scheme::Adaptive) {
        j.set("l_min", chosen.lMin);
        j.set("l_max", chosen.lMax);
        j.set("epsilon", chosen.epsilon);
        j.set("subdivision", toString(chosen.subdivision));
    } else {
        j.set("step", chosen.step);
    }
    j.set("target_rmse", targetRmse);
    j.set("margin", margin);
    j.set("met", met);
    j.set("pilot_rmse", pilotRmse);
    j.set("pilot_rmse_bound", pilotRmseBound);
    j.set("pilot_width", uint64_t(pilotWidth));
    j.set("pilot_height", uint64_t(pilotHeight));
    j.set("pilot_truth_step", pilotTruthStep);
    j.set("pilot_ms", pilotMs);
    j.set("pilot_table_ms", tableMs);
    j.set("pilot_truth_ms", truthMs);
    j.set("pilot_truth_evaluations", truthEvaluations);
    JsonObject all;
    for (const AutoCandidate& c : candidates) {
        JsonObject o;
        o.set("pilot_rmse", c.rmse);
        o.set("pilot_rmse_bound", c.rmseBound);
        o.set("evaluations", c.evaluations);
        o.set("gpu_ms", c.gpuMs);
        all.set(c.label(), o);
    }
    j.set("candidates", all);
    if (warning) j.set("warning", *warning);
    return j;
}

void resolveAutoScheme(Prepared& p, const GpuContext& ctx, bool quiet) {
    if (p.scene.integration.scheme != Scheme::Auto) return;
    const double start = nowMs();
    auto choice = std::make_shared<AutoChoice>();
    const IntegrationParams requested = p.scene.integration;
    choice->requested = requested;
    choice->targetRmse = requested.targetRmse;
    const double qualifies = kAutoMargin * requested.targetRmse;

    // The pilot keeps the view's aspect; an image no larger than the pilot is its own pilot.
    const CameraParams& cam = p.scene.camera;
    const double scale =
        std::min(1.0, double(kAutoPilotSize) / double(std::max(cam.width, cam.height)));
    choice->pilotWidth = std::max(1u, uint32_t(std::lround(cam.width * scale)));
    choice->pilotHeight = std::max(1u, uint32_t(std::lround(cam.height * scale)));
    Pilot pilot(p, ctx, choice->pilotWidth, choice->pilotHeight);

    const Box box = volumeBox(p);
    const double diagonal = glm::length(box.hi - box.lo) / p.unit();
    const double top = std::exp2(std::floor(std::log2(std::max(diagonal, 1e-6) / kSamplesPerDiagonal)));
    TableChain chain(p.scene, p.range, top);

    std::optional<Progress> progress;
    if (!quiet)
        progress.emplace("auto scheme pilot", double(kStandardRungs + 2 +
                                                     kAdaptiveRungs * std::size(kEpsilons)));
    double done = 0.0;
    auto tick = [&] {
        if (progress) progress->update(++done);
    };

    // The coarsest standard step first: its evaluations tell what the truth will cost.
    std::vector<AutoCandidate>& all = choice->candidates;
    auto render = [&](const IntegrationParams& integration, TableChain* from = nullptr) {
        PreintTables tables = (from ? *from : chain).tables(integration);
        Rendering r = pilot.render(integration, tables, 2);
        AutoCandidate c;
        c.integration = integration;
        c.evaluations = r.stats.mlsEvaluations;
        c.gpuMs = r.stats.renderMs;
        tick();
        return std::make_pair(c, std::move(r.image));
    };
    auto [coarsest, coarsestImage] = render(standardAt(requested, top));

    // The pilot truth: truth_step, doubled while its evaluations (about those of the coarsest
    // step times the ratio of the steps) would exceed the budget, up to a quarter of the finest
    // standard step.
    const double finest = std::ldexp(top, -(kStandardRungs - 1));
    double truthStep = requested.truthStep;
    const double perUnit = double(std::max<uint64_t>(coarsest.evaluations, 1)) * top;
    while (perUnit / truthStep > kTruthEvaluations && 2.0 * truthStep <= 0.25 * finest)
        truthStep *= 2.0;
    choice->pilotTruthStep = truthStep;
    IntegrationParams truth = requested;
    truth.scheme = Scheme::Truth;
    truth.truthStep = truthStep;
    Image truthImage;
    {
        double ms = 0.0;
        Scene truthScene = p.scene;
        truthScene.integration = truth;
        PreintTables tables = buildTables(truthScene, p.range, ms, true);
        choice->tableMs += ms;
        const double t0 = nowMs();
        Rendering r = pilot.render(truth, tables);
        choice->truthMs = nowMs() - t0;
        choice->truthEvaluations = r.stats.mlsEvaluations;
        truthImage = std::move(r.image);
        tick();
    }

    auto measured = [&](AutoCandidate c, const Image& image) {
        std::tie(c.rmse, c.rmseBound) = rmseWithBound(image, truthImage);
        if (!std::isfinite(c.rmse) || !std::isfinite(c.rmseBound))
            fail("internal: the auto pilot's RMSE of ", c.label(), " is not finite");
        all.push_back(c);
        return c;
    };
    std::optional<AutoCandidate> best;
    auto consider = [&](const AutoCandidate& c) {
        if (c.rmseBound <= qualifies && (!best || c.gpuMs < best->gpuMs)) best = c;
        return c.rmseBound <= qualifies;
    };

    // Standard: from the coarsest step, halving, to the first that qualifies (the cheapest of
    // the ladder), then the step sqrt(2) longer, between it and the one that did not (its
    // tables on a chain of their own).
    if (!consider(measured(coarsest, coarsestImage))) {
        // (No finer than twice the truth's step: the truth would be no truth for it.)
        for (int k = 1; k < kStandardRungs && std::ldexp(top, -k) >= 2.0 * truthStep; ++k) {
            auto [c, image] = render(standardAt(requested, std::ldexp(top, -k)));
            if (consider(measured(c, image))) {
                const double longer = c.integration.step * std::sqrt(2.0);
                TableChain between(p.scene, p.range, longer);
                auto [m, mImage] = render(standardAt(requested, longer), &between);
                choice->tableMs += between.ms();
                consider(measured(m, mImage));
                break;
            }
        }
    }
    // Adaptive: per l_max, the loosest threshold that qualifies; a candidate that costs what the
    // best so far does ends the threshold ladder (tighter costs more), and the l_max ladder
    // when it is the loosest.
    for (int k = 0; k < kAdaptiveRungs; ++k) {
        bool dearest = false;
        for (size_t e = 0; e < std::size(kEpsilons); ++e) {
            auto [c, image] = render(adaptiveAt(requested, std::ldexp(top, -k), kEpsilons[e]));
            const AutoCandidate m = measured(c, image);
            if (best && m.gpuMs >= best->gpuMs) {
                dearest = e == 0;
                break;
            }
            if (consider(m)) break;
        }
        if (dearest) break;
    }
    if (progress) progress->finish();

    choice->met = best.has_value();
    if (!best) {
        best = *std::min_element(all.begin(), all.end(), [](const auto& a, const auto& b) {
            return a.rmse < b.rmse || (a.rmse == b.rmse && a.gpuMs < b.gpuMs);
        });
        choice->warning = cat("scheme = \"auto\": no candidate meets target_rmse = ",
                              requested.targetRmse, " (", kAutoMargin, " x it in the pilot); the "
                              "most accurate, ", best->label(), ", has pilot RMSE ", best->rmse,
                              ". Raise target_rmse, or choose the scheme and its lengths yourself");
    }
    choice->chosen = best->integration;
    choice->pilotRmse = best->rmse;
    choice->pilotRmseBound = best->rmseBound;
    choice->pilotMs = nowMs() - start;
    choice->tableMs += chain.ms();
    p.scene.integration = choice->chosen;
    p.autoChoice = std::move(choice);
}

void resolveAutoScheme(Prepared& p, const GpuOptions& gpu, bool quiet) {
    if (p.scene.integration.scheme != Scheme::Auto) return;
    GpuContext ctx(gpu);
    resolveAutoScheme(p, ctx, quiet);
    if (ctx.validation().errors + ctx.validation().warnings > 0)
        fail("the Vulkan validation layer reported ", ctx.validation().errors.load(),
             " errors and ", ctx.validation().warnings.load(), " warnings in the auto pilot");
}

}  // namespace vmls
