// Edits are built on a worker thread from a copy of the edited scene (the tables; for other
// sections the renderer too, and for scattered samples a new preparation); the frame loop takes a
// finished build into use between frames.
#include "view/view_session.h"

#include <chrono>
#include <utility>

#include "core/error.h"
#include "core/progress.h"
#include "scene/auto_scheme.h"
#include "scene/scene_edit.h"
#include "scene/tables.h"
#include "scene/value_ranges.h"

namespace vmls {
namespace {

/// The index (GpuOptions::device) of the device `ctx` runs on, found by its name; -1: any.
int deviceIndexOf(const GpuContext& ctx) {
    for (const DeviceInfo& d : GpuContext::enumerateDevices())
        if (d.name == ctx.deviceName()) return int(d.index);
    return -1;
}

}  // namespace

ViewSession::ViewSession(const GpuContext& ctx, Prepared prepared)
    : m_ctx(ctx), m_prepared(std::make_unique<Prepared>(std::move(prepared))) {
    resolveAutoScheme(*m_prepared, ctx);  // unless the caller did
    m_edited = m_prepared->scene;
    if (m_prepared->autoChoice) m_edited.integration = m_prepared->autoChoice->requested;
    m_tables = std::make_unique<PreintTables>(buildTables(*m_prepared, m_tableMs));
    m_renderer = std::make_unique<SceneRenderer>(ctx, m_prepared->renderInputs(), *m_tables);
}

ViewSession::~ViewSession() {
    if (m_job.valid()) m_job.wait();
}

void ViewSession::setTransfer(const TransferParams& transfer) {
    m_edited.transfer = transfer;
    request(Change::Transfer);
}

void ViewSession::setIntegration(const IntegrationParams& integration) {
    m_edited.integration = integration;
    request(Change::Settings);
}

void ViewSession::setLighting(const LightingParams& lighting) {
    m_edited.lighting = lighting;
    request(Change::Settings);
}

void ViewSession::setReconstruction(const ReconstructionParams& reconstruction) {
    m_edited.reconstruction = reconstruction;
    // A grid's MLS parameters are uniforms and specialization constants; scattered samples carry
    // supports (and an octree over them) that follow from the reconstruction.
    request(m_prepared->irregular ? Change::Volume : Change::Settings);
}

void ViewSession::request(Change change) {
    if (!busy()) m_requestedAt = nowMs();
    m_pendingChanges |= unsigned(change);
    if (!m_job.valid()) start();
}

void ViewSession::start() {
    // The worker gets copies only: the scene as edited, the value range.
    unsigned changes = m_pendingChanges;
    m_pendingChanges = 0;
    Scene scene = m_edited;
    dvec2 range = m_prepared->range;
    // A settings edit keeps the samples: the worker gets a copy of the shown preparation.
    std::shared_ptr<Prepared> base;
    if ((changes & unsigned(Change::Settings)) && !(changes & unsigned(Change::Volume)))
        base = std::make_shared<Prepared>(*m_prepared);
    const GpuContext* ctx = &m_ctx;
    // scheme = "auto" keeps the shown choice across transfer-function edits; other edits pilot
    // again, on a device context of the worker's own (only the frame loop submits on m_ctx).
    const IntegrationParams shown = m_prepared->scene.integration;
    GpuOptions pilotGpu;
    pilotGpu.validation = m_ctx.validationEnabled();
    if ((changes & (unsigned(Change::Settings) | unsigned(Change::Volume))) &&
        m_edited.integration.scheme == Scheme::Auto)
        pilotGpu.device = deviceIndexOf(m_ctx);
    m_job = std::async(std::launch::async, [changes, scene = std::move(scene), range, base, ctx,
                                            shown, pilotGpu]() {
        Built b;
        try {
            // The reader's checks of every value, through the text the panel would save.
            // (Messages name the scene file "as edited": their line numbers are the saved text's.)
            b.scene = checkedEdit(scene);
            if (changes & unsigned(Change::Volume)) {
                b.prepared = std::make_unique<Prepared>(prepareScene(b.scene));
                resolveAutoScheme(*b.prepared, pilotGpu, true);
                b.tables = std::make_unique<PreintTables>(
                    buildTables(b.prepared->scene, b.prepared->range, b.tableMs, true));
            } else if (base) {
                b.prepared = std::make_unique<Prepared>(std::move(*base));
                b.prepared->scene.transfer = b.scene.transfer;
                b.prepared->scene.integration = b.scene.integration;
                b.prepared->scene.reconstruction = b.scene.reconstruction;
                b.prepared->scene.lighting = b.scene.lighting;
                b.prepared->autoChoice = nullptr;
                // A grid's ranges follow its reconstruction; skip_empty may have been
                // switched on.
                if (!b.prepared->irregular || !b.prepared->ranges)
                    b.prepared->ranges = buildValueRanges(*b.prepared);
                resolveAutoScheme(*b.prepared, pilotGpu, true);
                b.tables = std::make_unique<PreintTables>(
                    buildTables(b.prepared->scene, range, b.tableMs, true));
            } else {
                Scene tables = b.scene;
                if (tables.integration.scheme == Scheme::Auto) tables.integration = shown;
                b.tables = std::make_unique<PreintTables>(buildTables(tables, range, b.tableMs, true));
            }
            if (b.prepared) {
                // Buffers are created and filled through their mappings, pipelines compiled:
                // nothing here submits to the queue the frame loop uses.
                b.renderer = std::make_unique<SceneRenderer>(*ctx, b.prepared->renderInputs(), *b.tables);
                b.renderer->prepareKernels();
            }
        } catch (const std::exception& e) {
            b.error = e.what();
        }
        return b;
    });
}

void ViewSession::apply(Built b) {
    if (!b.error.empty()) {
        m_error = b.error;
        return;
    }
    auto tables = std::move(b.tables);
    if (b.renderer) {
        // Settings or volume: the worker built it all; the old renderer goes first, then what it
        // referred to.
        m_renderer = std::move(b.renderer);
        m_prepared = std::move(b.prepared);
        m_tables = std::move(tables);
    } else {
        // Same lengths and weighting: the renderer keeps its pipeline and uploads the texels.
        m_prepared->scene.transfer = b.scene.transfer;
        *m_tables = std::move(*tables);
        m_renderer->reloadTables();
    }
    m_error.clear();
    m_tableMs = b.tableMs;
    ++m_applied;
}

bool ViewSession::update(bool wait) {
    bool changed = false;
    while (m_job.valid()) {
        if (!wait && m_job.wait_for(std::chrono::seconds(0)) != std::future_status::ready) break;
        uint64_t before = m_applied;
        try {
            apply(m_job.get());
        } catch (const std::exception& e) {
            m_error = e.what();  // taking the build into use failed; the previous state stays
        }
        changed = changed || m_applied != before;
        if (m_pendingChanges != 0) {
            start();
        } else {
            m_editMs = nowMs() - m_requestedAt;
            if (!m_error.empty()) {  // back to what is shown
                m_edited = m_prepared->scene;
                if (m_prepared->autoChoice)
                    m_edited.integration = m_prepared->autoChoice->requested;
            }
        }
        if (!wait) break;
    }
    return changed;
}

Rendering ViewSession::render(const CameraBasis& camera) { return m_renderer->render(camera); }

}  // namespace vmls
