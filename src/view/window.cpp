// GLFW's session and window with the input callbacks, and the Dear ImGui context over them.
#include "view/window.h"

#include <cmath>
#include <cstdlib>

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>

#include <imgui.h>
#include <backends/imgui_impl_glfw.h>

#include "core/error.h"

namespace vmls {
namespace {

// GLFW reports errors through a callback without user data: its last description is kept here,
// and read only through GlfwSession::lastError.
std::string& glfwErrorText() {
    static std::string text;
    return text;
}

void onGlfwError(int, const char* description) { glfwErrorText() = description ? description : ""; }

}  // namespace

GlfwSession::GlfwSession() {
    const char* x = std::getenv("DISPLAY");
    const char* wl = std::getenv("WAYLAND_DISPLAY");
    if ((!x || !*x) && (!wl || !*wl))
        fail("vmls view needs a display, and neither DISPLAY nor WAYLAND_DISPLAY is set; ",
             kUseRender);
    glfwSetErrorCallback(onGlfwError);
    if (!glfwInit()) fail("cannot open the display (", lastError(), "); ", kUseRender);
    if (!glfwVulkanSupported()) {
        glfwTerminate();
        fail("GLFW finds no Vulkan loader for windows on this display; ", kUseRender);
    }
}

GlfwSession::~GlfwSession() { glfwTerminate(); }

const std::string& GlfwSession::lastError() { return glfwErrorText(); }

void GlfwSession::addPresentation(GpuOptions& gpu) const {
    uint32_t count = 0;
    const char** extensions = glfwGetRequiredInstanceExtensions(&count);
    if (!extensions)
        fail("GLFW cannot name the Vulkan extensions for windows (", lastError(), "); ",
             kUseRender);
    for (uint32_t i = 0; i < count; ++i) gpu.instanceExtensions.emplace_back(extensions[i]);
    gpu.canPresent = [](VkInstance instance, VkPhysicalDevice device, uint32_t family) {
        return glfwGetPhysicalDevicePresentationSupport(instance, device, family) == GLFW_TRUE;
    };
}

Window::Window(int width, int height, const std::string& title, OrbitCamera& camera, bool panel)
    : m_camera(camera) {
    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    m_window = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
    if (!m_window) fail("cannot open a window (", GlfwSession::lastError(), "); ", kUseRender);
    m_input.panel = panel;
    glfwSetWindowUserPointer(m_window, this);
    glfwGetCursorPos(m_window, &m_lastX, &m_lastY);
    glfwSetCursorPosCallback(m_window, onCursor);
    glfwSetScrollCallback(m_window, onScroll);
    glfwSetKeyCallback(m_window, onKey);
    glfwSetMouseButtonCallback(m_window, onButton);
    glfwSetFramebufferSizeCallback(m_window, onResize);
    glfwSetWindowRefreshCallback(m_window, onRefresh);
}

Window::~Window() { glfwDestroyWindow(m_window); }

bool Window::shouldClose() const { return glfwWindowShouldClose(m_window); }

void Window::setTitle(const std::string& title) { glfwSetWindowTitle(m_window, title.c_str()); }

void Window::framebufferSize(uint32_t& width, uint32_t& height) const {
    int w = 0, h = 0;
    glfwGetFramebufferSize(m_window, &w, &h);
    width = w > 0 ? uint32_t(w) : 0;
    height = h > 0 ? uint32_t(h) : 0;
}

void Window::pollEvents() { glfwPollEvents(); }

void Window::waitEvents(double seconds) { glfwWaitEventsTimeout(seconds); }

Window& Window::of(GLFWwindow* w) { return *static_cast<Window*>(glfwGetWindowUserPointer(w)); }

bool Window::panelHasMouse() const { return m_input.panel && ImGui::GetIO().WantCaptureMouse; }

void Window::onCursor(GLFWwindow* w, double x, double y) {
    Window& win = of(w);
    WindowInput& in = win.m_input;
    double dx = x - win.m_lastX, dy = y - win.m_lastY;
    win.m_lastX = x;
    win.m_lastY = y;
    in.redraw = in.redraw || in.panel;  // hover feedback of the panel
    int width = 0, height = 0;
    glfwGetWindowSize(w, &width, &height);
    if (height <= 0 || win.panelHasMouse()) return;
    if (glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS) {
        // A drag across the window's height turns the view by pi.
        double k = 3.14159265358979 / height;
        win.m_camera.orbit(-dx * k, -dy * k);
        in.changed = true;
    } else if (glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS ||
               glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_MIDDLE) == GLFW_PRESS) {
        win.m_camera.pan(dx / height, dy / height);
        in.changed = true;
    }
}

void Window::onScroll(GLFWwindow* w, double, double yoffset) {
    Window& win = of(w);
    win.m_input.redraw = true;
    if (win.panelHasMouse()) return;
    win.m_camera.zoom(std::pow(0.9, yoffset));
    win.m_input.changed = true;
}

void Window::onKey(GLFWwindow* w, int key, int, int action, int) {
    Window& win = of(w);
    WindowInput& in = win.m_input;
    in.redraw = true;
    if (action != GLFW_PRESS) return;
    if (key == GLFW_KEY_F1) {
        in.panel = !in.panel;
        return;
    }
    if (in.panel && ImGui::GetIO().WantCaptureKeyboard) return;  // typing in the panel
    if (key == GLFW_KEY_R) {
        win.m_camera.reset();
        in.changed = true;
    } else if (key == GLFW_KEY_ESCAPE || key == GLFW_KEY_Q) {
        glfwSetWindowShouldClose(w, GLFW_TRUE);
    }
}

void Window::onButton(GLFWwindow* w, int, int, int) { of(w).m_input.redraw = true; }

void Window::onResize(GLFWwindow* w, int, int) { of(w).m_input.changed = true; }

void Window::onRefresh(GLFWwindow* w) { of(w).m_input.redraw = true; }

ImGuiSession::ImGuiSession(const Window& window) {
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini next to the user's files
    ImGui::StyleColorsDark();
    if (!ImGui_ImplGlfw_InitForVulkan(window.handle(), true))
        fail("the panel's GLFW backend failed to start");
}

ImGuiSession::~ImGuiSession() {
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
}

}  // namespace vmls
