// The panel's widgets. The transfer function is a plot over the scalar range: extinction tau on y
// (up to an adjustable scale), the colour of each piece under it, iso peaks as vertical lines.
// A click adds a point or takes one, a drag moves it, a right-click removes it. Combos list the
// scene-file spellings (OptionNames) and numeric fields stay within the ranges of the scene's keys
// (base/scene_settings.h).
#include "view/panel.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <initializer_list>
#include <limits>

#include <imgui.h>

#include "base/scene_settings.h"
#include "core/error.h"
#include "preint/transfer_function.h"
#include "scene/auto_scheme.h"

namespace vmls {
namespace {

ImU32 rgba(const dvec3& c, double alpha) {
    auto b = [](double x) { return int(std::lround(std::clamp(x, 0.0, 1.0) * 255.0)); };
    return IM_COL32(b(c.x), b(c.y), b(c.z), b(alpha));
}

// Drag widgets for doubles that the panel keeps between frames (integration, reconstruction,
// lighting), applied when the widget is let go, since each edit rebuilds a renderer: returns true
// then.
bool dragDouble(const char* label, double& value, float speed, std::pair<double, double> ends,
                const char* format = "%.4g") {
    ImGui::DragScalar(label, ImGuiDataType_Double, &value, speed, &ends.first, &ends.second,
                      format, ImGuiSliderFlags_AlwaysClamp);
    return ImGui::IsItemDeactivatedAfterEdit();
}

// The same for a value read from the transfer-function editor each frame: applied at every step
// of the drag (the session coalesces the table builds), else the drag would restart each frame.
bool dragLive(const char* label, double& value, float speed, std::pair<double, double> ends) {
    return ImGui::DragScalar(label, ImGuiDataType_Double, &value, speed, &ends.first,
                             &ends.second, "%.4g", ImGuiSliderFlags_AlwaysClamp);
}

constexpr double kInf = std::numeric_limits<double>::infinity();

/// The ends of a drag: the panel's own [lo, hi] within the range of the key that sets `member`
/// in the scene-settings table; an infinite end takes the table's (which must be finite there,
/// and closed: an open end needs the panel's own, inside it).
template <class S, class V>
std::pair<double, double> ends(V S::* member, double lo = -kInf, double hi = kInf) {
    const SettingRange& range = settingsOf<S>().of(member).range;
    const std::pair<double, double> e{std::max(lo, range.lo), std::min(hi, range.hi)};
    if (!std::isfinite(e.first) || !std::isfinite(e.second))
        fail("panel: a drag over ", settingsOf<S>().of(member).key, " needs finite ends (range ",
             range.text, ")");
    return e;
}

/// A combo of the scene-file spellings of `options` (by default every value of E).
template <Option E>
bool combo(const char* label, E& value, std::initializer_list<E> options = {}) {
    bool changed = false;
    auto item = [&](E o) {
        const bool selected = o == value;
        if (ImGui::Selectable(std::string(toString(o)).c_str(), selected) && !selected) {
            value = o;
            changed = true;
        }
    };
    if (ImGui::BeginCombo(label, std::string(toString(value)).c_str())) {
        if (options.size() == 0)
            for (std::string_view name : optionNames<E>()) item(*optionFromString<E>(name));
        for (E o : options) item(o);
        ImGui::EndCombo();
    }
    return changed;
}

void copyTo(std::array<char, 512>& buffer, const std::string& text) {
    std::snprintf(buffer.data(), buffer.size(), "%s", text.c_str());
}

}  // namespace

Panel::Panel(ViewSession& session, std::string device)
    : m_session(session), m_device(std::move(device)),
      m_editor(session.scene().transfer, session.range()) {
    syncFromSession();
    std::string stem = session.scene().file.stem().string();
    copyTo(m_savePath, stem + "_edited.toml");
    copyTo(m_shotPath, stem + "_view");
}

void Panel::syncFromSession() {
    const Scene& s = m_session.scene();
    m_editor = TransferEditor(s.transfer, m_session.range());
    m_integration = s.integration;
    m_reconstruction = s.reconstruction;
    m_lighting = s.lighting;
    double tauMax = 0.0;
    for (size_t i = 0; i < m_editor.points(); ++i) tauMax = std::max(tauMax, m_editor.point(i).tau);
    m_tauScale = float(std::max(1e-3, 1.25 * tauMax));
    if (m_selected && *m_selected >= m_editor.points()) m_selected.reset();
}

PanelActions Panel::draw(const FrameInfo& frame) {
    PanelActions actions;
    // An edit that failed puts the session back to the frames' scene: so does the panel.
    if (m_session.error() != m_shownError) {
        m_shownError = m_session.error();
        if (!m_shownError.empty() && !m_session.busy()) syncFromSession();
    }
    ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(320, 0), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowBgAlpha(0.85f);
    ImGui::Begin("vmls", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
    const Scene& scene = m_session.scene();
    ImGui::TextUnformatted(scene.file.filename().string().c_str());
    ImGui::SameLine();
    ImGui::TextDisabled("(F1 hides the panel)");

    if (ImGui::CollapsingHeader("Statistics", ImGuiTreeNodeFlags_DefaultOpen)) {
        const RenderStats& st = frame.stats;
        ImGui::Text("%s, %ux%u", frame.state.c_str(), frame.width, frame.height);
        // Host time: lavapipe's timestamps stop covering compute work once the panel's graphics
        // pass has run on the queue.
        ImGui::Text("last render %.1f ms, %.1f frames/s", frame.frameMs, frame.fps);
        if (frame.refineMs > 0.0) ImGui::Text("full quality frame %.0f ms", frame.refineMs);
        double perRay = st.rays ? double(st.mlsEvaluations) / double(st.rays) : 0.0;
        ImGui::Text("evaluations per ray %.1f (max %u), fallbacks %llu", perRay,
                    st.evaluationsMaxPerRay, (unsigned long long)st.fallbacks);
        ImGui::Text("tables %.0f ms, last edit %.0f ms%s", m_session.tableMs(), m_session.editMs(),
                    m_session.busy() ? ", building..." : "");
        ImGui::TextDisabled("%s", m_device.c_str());
        if (st.unfinishedRays)
            ImGui::TextColored(ImVec4(1, 0.4f, 0.3f, 1), "%llu rays unfinished",
                               (unsigned long long)st.unfinishedRays);
    }
    if (!m_session.error().empty()) {
        ImGui::PushTextWrapPos(ImGui::GetCursorPosX() + 300);
        ImGui::TextColored(ImVec4(1, 0.45f, 0.35f, 1), "%s", m_session.error().c_str());
        ImGui::PopTextWrapPos();
    }
    // Each section hands its edits to the session; the frame loop refines once they are built.
    auto header = [&](const char* name, ImGuiTreeNodeFlags flags = 0) {
        if (m_openAll) ImGui::SetNextItemOpen(true);
        return ImGui::CollapsingHeader(name, flags);
    };
    if (header("Transfer function", ImGuiTreeNodeFlags_DefaultOpen)) transferEditor();
    if (header("Integration")) integration();
    if (header("Reconstruction")) reconstruction();
    if (header("Lighting")) lighting();
    m_openAll = false;

    ImGui::Separator();
    if (ImGui::Button("Reset camera (R)")) actions.resetCamera = true;
    ImGui::InputText("##shot", m_shotPath.data(), m_shotPath.size());
    ImGui::SameLine();
    if (ImGui::Button("Screenshot")) {
        std::string stem = m_shotPath.data();
        if (m_shots > 0) stem += cat("_", m_shots);
        ++m_shots;
        actions.screenshot = stem;
    }
    ImGui::InputText("##save", m_savePath.data(), m_savePath.size());
    ImGui::SameLine();
    if (ImGui::Button("Save scene")) actions.saveScene = std::string(m_savePath.data());
    if (!m_message.empty()) {
        ImGui::PushTextWrapPos(ImGui::GetCursorPosX() + 300);
        ImGui::TextDisabled("%s", m_message.c_str());
        ImGui::PopTextWrapPos();
    }
    ImGui::End();
    return actions;
}

void Panel::transferEditor() {
    bool changed = false;
    const dvec2 range = m_editor.range();
    const double width = range.y - range.x;
    ImDrawList* draw = ImGui::GetWindowDrawList();
    const ImVec2 size(300, 140);
    const float barHeight = 12.0f;
    const ImVec2 p0 = ImGui::GetCursorScreenPos();
    ImGui::InvisibleButton("tf", ImVec2(size.x, size.y + barHeight),
                           ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight);
    const bool hovered = ImGui::IsItemHovered();
    auto xOf = [&](double s) { return p0.x + float((s - range.x) / width) * size.x; };
    auto yOf = [&](double tau) {
        return p0.y + size.y - float(std::min(tau / m_tauScale, 1.0)) * size.y;
    };
    const ImVec2 mouse = ImGui::GetIO().MousePos;
    const double sMouse = range.x + double((mouse.x - p0.x) / size.x) * width;
    const double tauMouse = double((p0.y + size.y - mouse.y) / size.y) * m_tauScale;

    // The plot: background, the colour of each piece filled under its tau, the colour bar.
    draw->AddRectFilled(p0, ImVec2(p0.x + size.x, p0.y + size.y), IM_COL32(25, 25, 30, 255));
    for (size_t i = 0; i + 1 < m_editor.points(); ++i) {
        const TransferPoint& a = m_editor.point(i);
        const TransferPoint& b = m_editor.point(i + 1);
        float xa = xOf(a.s), xb = xOf(b.s);
        ImVec2 quad[4] = {ImVec2(xa, p0.y + size.y), ImVec2(xa, yOf(a.tau)), ImVec2(xb, yOf(b.tau)),
                          ImVec2(xb, p0.y + size.y)};
        draw->AddConvexPolyFilled(quad, 4, rgba(0.5 * (a.color + b.color), 0.55));
        draw->AddRectFilledMultiColor(ImVec2(xa, p0.y + size.y), ImVec2(xb, p0.y + size.y + barHeight),
                                      rgba(a.color, 1), rgba(b.color, 1), rgba(b.color, 1),
                                      rgba(a.color, 1));
        draw->AddLine(ImVec2(xa, yOf(a.tau)), ImVec2(xb, yOf(b.tau)), IM_COL32(230, 230, 230, 255), 1.5f);
    }
    for (const IsoPeak& iso : m_editor.desc().isos) {
        float x = xOf(iso.value);
        draw->AddLine(ImVec2(x, p0.y), ImVec2(x, p0.y + size.y), rgba(iso.color, 1), 2.0f);
    }
    for (size_t i = 0; i < m_editor.points(); ++i) {
        const TransferPoint& p = m_editor.point(i);
        ImVec2 c(xOf(p.s), yOf(p.tau));
        draw->AddCircleFilled(c, 5.0f, rgba(p.color, 1));
        draw->AddCircle(c, 5.0f, m_selected == i ? IM_COL32(255, 210, 0, 255) : IM_COL32(0, 0, 0, 255),
                        0, 2.0f);
    }

    // Mouse: pick within 8 pixels.
    const double radius = 8.0 / size.x;
    // (tau over the plot's height, in units of its width, so that the radius is round)
    auto picked = m_editor.pick(sMouse, tauMouse, m_tauScale * double(size.x / size.y), radius);
    // A click on a point takes it (to drag, to colour); a click elsewhere adds one there. (Not a
    // double-click: at lavapipe's frame times both clicks can fall into one frame.)
    if (hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
        if (!picked) {
            size_t i = m_editor.addPoint(sMouse);
            m_editor.movePoint(i, m_editor.point(i).s, std::max(0.0, tauMouse));
            picked = i;
            changed = true;
        }
        m_selected = picked;
        m_dragging = true;
    } else if (hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Right) && picked) {
        if (m_editor.removePoint(*picked)) {
            m_selected.reset();
            changed = true;
        }
    }
    if (m_dragging && m_selected) {
        if (ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
            if (ImGui::GetIO().MouseDelta.x != 0.0f || ImGui::GetIO().MouseDelta.y != 0.0f) {
                const TransferPoint before = m_editor.point(*m_selected);
                m_editor.movePoint(*m_selected, sMouse, std::max(0.0, tauMouse));
                const TransferPoint& after = m_editor.point(*m_selected);
                changed = changed || after.s != before.s || after.tau != before.tau;  // not clamped still
            }
        } else {
            m_dragging = false;
        }
    }
    ImGui::TextDisabled("click: add or take, drag: move, right-click: remove");
    ImGui::DragFloat("tau scale", &m_tauScale, 0.01f * m_tauScale, 1e-4f, 1e6f, "%.3g",
                     ImGuiSliderFlags_Logarithmic);

    if (m_selected && *m_selected < m_editor.points()) {
        size_t i = *m_selected;
        TransferPoint p = m_editor.point(i);
        float color[3] = {float(p.color.x), float(p.color.y), float(p.color.z)};
        if (ImGui::ColorEdit3("colour", color, ImGuiColorEditFlags_Float)) {
            m_editor.setColor(i, dvec3(color[0], color[1], color[2]));
            changed = true;
        }
        double s = p.s, tau = p.tau;
        if (dragLive("value", s, float(width / 500.0), {range.x - width, range.y + width}) |
            dragLive("tau", tau, 0.005f * m_tauScale, {0.0, 1e6})) {
            m_editor.movePoint(i, s, tau);
            changed = true;
        }
    } else {
        ImGui::TextDisabled("click a point to edit its colour");
    }

    // Isosurfaces: narrow peaks of the transfer function.
    const size_t isoCount = m_editor.desc().isos.size();
    const bool showIsos =
        isoCount > 0 && ImGui::TreeNodeEx("isos", isoCount <= 1 ? ImGuiTreeNodeFlags_DefaultOpen : 0,
                                          "Isosurfaces (%zu)", isoCount);
    ImGui::PushID("isos");
    for (size_t i = 0; showIsos && i < m_editor.desc().isos.size(); ++i) {
        ImGui::PushID(int(i));
        IsoPeak iso = m_editor.desc().isos[i];
        bool edit = false;
        ImGui::Text("iso %zu", i + 1);
        ImGui::SameLine();
        if (ImGui::SmallButton("remove")) {
            m_editor.removeIso(i);
            changed = true;
            ImGui::PopID();
            break;
        }
        edit |= dragLive("isovalue", iso.value, float(width / 500.0), {range.x, range.y});
        float color[3] = {float(iso.color.x), float(iso.color.y), float(iso.color.z)};
        if (ImGui::ColorEdit3("iso colour", color, ImGuiColorEditFlags_Float)) {
            iso.color = dvec3(color[0], color[1], color[2]);
            edit = true;
        }
        edit |= dragLive("iso tau", iso.tau, 0.05f, ends(&IsoPeak::tau, -kInf, 1e6));
        edit |= dragLive("half-width", iso.width, float(width / 5000.0),
                         ends(&IsoPeak::width, 1e-6 * width, 0.25 * width));
        if (edit) {
            m_editor.setIso(i, iso);
            changed = true;
        }
        ImGui::PopID();
    }
    ImGui::PopID();
    if (showIsos) ImGui::TreePop();
    if (ImGui::Button("Add isosurface")) {
        double value = m_selected ? m_editor.point(*m_selected).s : 0.5 * (range.x + range.y);
        m_editor.addIso(value, dvec3(1.0, 0.85, 0.6), 4.0);
        changed = true;
    }
    if (changed) m_session.setTransfer(m_editor.desc());
}

void Panel::integration() {
    IntegrationParams& d = m_integration;
    bool edit = combo("scheme", d.scheme, {Scheme::Standard, Scheme::Adaptive, Scheme::Auto});
    if (d.scheme == Scheme::Auto) {
        // Chosen by a pilot when this is applied (and on other settings edits), not per frame.
        edit |= dragDouble("target RMSE", d.targetRmse, 0.0005f,
                           ends(&IntegrationParams::targetRmse, 1e-4, 0.2));
        if (const auto& choice = m_session.prepared().autoChoice)
            ImGui::TextWrapped("%s", choice->summary().c_str());
        else if (m_session.busy())
            ImGui::TextDisabled("piloting...");
    } else if (d.scheme == Scheme::Standard) {
        edit |= dragDouble("step", d.step, 0.01f, ends(&IntegrationParams::step, 0.01, 8.0));
    } else {
        edit |= dragDouble("epsilon", d.epsilon, 0.001f,
                           ends(&IntegrationParams::epsilon, 1e-4, 1.0));
        edit |= dragDouble("l_min", d.lMin, 0.005f, ends(&IntegrationParams::lMin, 0.01, d.lMax));
        edit |= dragDouble("l_max", d.lMax, 0.01f,
                           ends(&IntegrationParams::lMax, d.lMin, d.lMin * kMaxAdaptiveRatio));
        edit |= ImGui::Checkbox("extrema test (Eq. 18)", &d.extrema);
        edit |= combo("subdivision", d.subdivision, {Subdivision::Bisection, Subdivision::Predicted});
    }
    edit |= dragDouble("opacity cutoff", d.opacityCutoff, 0.001f,
                       ends(&IntegrationParams::opacityCutoff, 0.01));
    edit |= ImGui::Checkbox("skip empty space", &d.skipEmpty);
    int size = int(d.tableSize);
    const int sizes[] = {64, 128, 256, 512, 1024};
    if (ImGui::BeginCombo("table size", cat(size, "^2").c_str())) {
        for (int n : sizes)
            if (ImGui::Selectable(cat(n, "^2").c_str(), n == size) && n != size) {
                d.tableSize = uint32_t(n);
                edit = true;
            }
        ImGui::EndCombo();
    }
    if (edit) m_session.setIntegration(d);
}

void Panel::reconstruction() {
    ReconstructionParams& d = m_reconstruction;
    const Prepared& p = m_session.prepared();
    const bool irregular = p.irregular && !p.irregular->fromGrid;
    bool edit = false;
    if (irregular) {
        if (p.irregular->mesh.tets.empty())
            ImGui::Text("method: mls");
        else
            edit |= combo("method", d.method, {Method::Mls, Method::TetLinear});
    } else if (m_session.scene().volume.source == VolumeSource::MarschnerLobb) {
        edit |= combo("method", d.method,
                      {Method::Mls, Method::Trilinear, Method::Bspline, Method::Analytic});
    } else {
        edit |= combo("method", d.method, {Method::Mls, Method::Trilinear, Method::Bspline});
    }
    if (d.method == Method::Mls) {
        edit |= combo("basis", d.basis);
        edit |= combo("weight", d.weight);
        edit |= combo("gradient", d.gradient);
        double support = irregular && !d.supportGiven ? kMeshSupport : d.support;
        if (dragDouble(irregular ? "support (x k-th distance)" : "support (spacings)", support, 0.01f,
                       ends(&ReconstructionParams::support, irregular ? 0.5 : 1.0, 8.0))) {
            d.support = support;
            d.supportGiven = true;
            edit = true;
        }
        if (irregular) {
            int k = int(d.neighbours);
            const auto [kMin, kMax] = ends(&ReconstructionParams::neighbours, 4.0, 64.0);
            ImGui::DragInt("neighbours k", &k, 0.2f, int(kMin), int(kMax));
            if (ImGui::IsItemDeactivatedAfterEdit()) {
                d.neighbours = uint32_t(k);
                edit = true;
            }
            edit |= combo("support shape", d.supportShape);
            ImGui::TextDisabled("support changes rebuild the supports and octree");
        }
    }
    if (edit) m_session.setReconstruction(d);
}

void Panel::lighting() {
    LightingParams& d = m_lighting;
    bool edit = ImGui::Checkbox("shading (preintegrated Blinn-Phong)", &d.enabled);
    if (d.enabled) {
        edit |= dragDouble("ambient", d.ambient, 0.01f, ends(&LightingParams::ambient, -kInf, 4.0));
        edit |= dragDouble("diffuse", d.diffuse, 0.01f, ends(&LightingParams::diffuse, -kInf, 4.0));
        edit |= dragDouble("specular", d.specular, 0.01f,
                           ends(&LightingParams::specular, -kInf, 4.0));
        edit |= dragDouble("shininess", d.shininess, 0.5f,
                           ends(&LightingParams::shininess, 1.0, 512.0));
        edit |= ImGui::Checkbox("headlight", &d.headlight);
        for (size_t i = 0; i < d.lights.size(); ++i) {
            ImGui::PushID(int(i));
            double v[3] = {d.lights[i].direction.x, d.lights[i].direction.y, d.lights[i].direction.z};
            const double lo = -1.0, hi = 1.0;
            ImGui::DragScalarN("light direction", ImGuiDataType_Double, v, 3, 0.01f, &lo, &hi, "%.2f");
            if (ImGui::IsItemDeactivatedAfterEdit() && (v[0] != 0.0 || v[1] != 0.0 || v[2] != 0.0)) {
                d.lights[i].direction = dvec3(v[0], v[1], v[2]);
                edit = true;
            }
            edit |= dragDouble("intensity", d.lights[i].intensity, 0.01f,
                               ends(&DirectionalLight::intensity, -kInf, 8.0));
            ImGui::PopID();
        }
        if (d.lights.size() < 4 && ImGui::Button("Add light")) {
            d.lights.push_back(DirectionalLight{});
            edit = true;
        }
    }
    if (edit) m_session.setLighting(d);
}

}  // namespace vmls
