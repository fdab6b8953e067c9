// The panel's ImGui frame around each present, and the rate of presents.
#include "view/frame_drawer.h"

#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_vulkan.h>

#include "core/progress.h"

namespace vmls {

void FpsCounter::tick() {
    double now = nowMs();
    m_times.push_back(now);
    while (m_times.size() > 2 && now - m_times.front() > 1000.0) m_times.erase(m_times.begin());
}

double FpsCounter::fps() const {
    if (m_times.size() < 2) return 0.0;
    return 1000.0 * double(m_times.size() - 1) / (m_times.back() - m_times.front());
}

PanelActions FrameDrawer::present(const Image& image, const FrameInfo& info, bool panel,
                                  std::vector<uint8_t>* capture) {
    PanelActions actions;
    ImDrawData* ui = nullptr;
    if (panel) {
        ImGui_ImplVulkan_NewFrame();
        ImGui_ImplGlfw_NewFrame();
        ImGui::NewFrame();
        actions = m_panel.draw(info);
        ImGui::Render();
        ui = ImGui::GetDrawData();
    }
    m_presenter.present(image, ui, capture);
    m_fps.tick();
    return actions;
}

}  // namespace vmls
