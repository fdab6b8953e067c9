// What `vmls view` shows and edits, without the window: the prepared scene, its tables and its
// renderer, and the edits of the panel (transfer function, integration, reconstruction,
// lighting) applied so that the frame loop never waits for them. Tests drive it headless.
#pragma once

#include <cstdint>
#include <future>
#include <memory>
#include <optional>
#include <string>

#include "base/rendering.h"
#include "base/scene.h"
#include "gpu/vulkan_context.h"
#include "preint/preint_table.h"
#include "render/scene_renderer.h"
#include "scene/prepared_scene.h"

namespace vmls {

class ViewSession {
public:
    /// Builds the tables (on the calling thread) and the renderer of `prepared`.
    ViewSession(const GpuContext& ctx, Prepared prepared);
    ~ViewSession();

    /// The scene as edited so far (an edit that is still being built included).
    const Scene& scene() const { return m_edited; }
    /// What the current frames show: the scene of the last edit that has been applied.
    const Prepared& prepared() const { return *m_prepared; }
    dvec2 range() const { return m_prepared->range; }

    /// The panel's edits. Each takes the whole section; the previous state stays on screen until
    /// the new one is built (update), on a worker thread that only creates Vulkan objects (the
    /// frame loop's thread alone submits work). A transfer-function edit rebuilds only the tables; the other
    /// sections also rebuild the renderer, and a reconstruction edit of scattered samples (a mesh,
    /// points, a grid through the octree) prepares the volume again (supports and octree).
    void setTransfer(const TransferParams& transfer);
    void setIntegration(const IntegrationParams& integration);
    void setReconstruction(const ReconstructionParams& reconstruction);
    void setLighting(const LightingParams& lighting);

    /// Takes a finished build into use and starts the next pending one; `wait` blocks until no
    /// edit is pending. Returns true when the frames changed (the view should refine again).
    bool update(bool wait = false);
    /// An edit is being built or waits to be.
    bool busy() const { return m_job.valid() || m_pendingChanges != 0; }

    Rendering render(const CameraBasis& camera);

    /// The last edit that could not be applied (invalid values, overlapping iso peaks), with the
    /// reason; the frames keep the state before it. Empty once an edit succeeds.
    const std::string& error() const { return m_error; }
    /// Host time of the last table build, ms, and of the last edit from its request to the point
    /// it was taken into use (excluding the frame that shows it).
    double tableMs() const { return m_tableMs; }
    double editMs() const { return m_editMs; }
    uint64_t edits() const { return m_applied; }

private:
    enum class Change { Transfer = 1, Settings = 2, Volume = 4 };
    // What the worker built for one or more edits.
    struct Built {
        Scene scene;                         // the edited scene, as the reader checked it
        std::unique_ptr<Prepared> prepared;  // Change::Volume
        std::unique_ptr<PreintTables> tables;
        std::unique_ptr<SceneRenderer> renderer;  // Settings and Volume: built, pipelines compiled
        double tableMs = 0.0;
        std::string error;
    };
    void request(Change change);
    void start();
    void apply(Built built);

    const GpuContext& m_ctx;
    // Held by pointer: an edit builds its renderer against the new ones before the old go.
    std::unique_ptr<Prepared> m_prepared;
    std::unique_ptr<PreintTables> m_tables;
    std::unique_ptr<SceneRenderer> m_renderer;
    Scene m_edited;
    unsigned m_pendingChanges = 0;
    double m_requestedAt = 0.0;  // ms, of the oldest edit not yet applied
    std::future<Built> m_job;
    std::string m_error;
    double m_tableMs = 0.0;
    double m_editMs = 0.0;
    uint64_t m_applied = 0;
};

}  // namespace vmls
