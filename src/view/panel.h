// The Dear ImGui panel of `vmls view`: the transfer-function editor, integration, reconstruction
// and lighting controls, statistics, screenshot and save. Edits go to the ViewSession.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "base/rendering.h"
#include "view/transfer_editor.h"
#include "view/view_session.h"

namespace vmls {

/// What the frame loop tells the panel about the frame on screen.
struct FrameInfo {
    RenderStats stats;       // of the last render (a preview, a band or a whole frame)
    double frameMs = 0.0;    // host time of the last render
    double refineMs = 0.0;   // the last full-resolution frame, from its first band to its last
    double fps = 0.0;        // frames presented per second, recently
    uint32_t width = 0, height = 0;
    std::string state;       // "preview 128x128", "refining 40%", "full quality"
};

/// Requests of the panel to the frame loop.
struct PanelActions {
    bool resetCamera = false;
    std::optional<std::string> screenshot;  // path stem: .exr and .png are written
    std::optional<std::string> saveScene;   // TOML path
};

class Panel {
public:
    Panel(ViewSession& session, std::string device);

    /// The panel's widgets for this frame, between ImGui::NewFrame and ImGui::Render.
    PanelActions draw(const FrameInfo& frame);
    /// A message shown under the buttons (where a screenshot or the scene went).
    void setMessage(std::string message) { m_message = std::move(message); }
    /// Opens every section on the next frame (a scripted session's screenshot shows them all).
    void openAll() { m_openAll = true; }

private:
    // The sections; each hands its edits to the session.
    void transferEditor();
    void integration();
    void reconstruction();
    void lighting();
    void syncFromSession();

    ViewSession& m_session;
    std::string m_device;
    TransferEditor m_editor;
    IntegrationParams m_integration;
    ReconstructionParams m_reconstruction;
    LightingParams m_lighting;
    std::optional<size_t> m_selected;  // control point
    bool m_dragging = false;
    float m_tauScale = 1.0f;  // the editor plot's top, extinction per unit
    std::string m_shownError;
    std::array<char, 512> m_savePath{};
    std::array<char, 512> m_shotPath{};
    int m_shots = 0;
    std::string m_message;
    bool m_openAll = false;
};

}  // namespace vmls
