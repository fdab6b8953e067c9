// The window of vmls view: GLFW's session and window, the mouse and keyboard driving an orbit
// camera, and the Dear ImGui context over it.
#pragma once

#include <cstdint>
#include <string>

#include "gpu/vulkan_context.h"
#include "view/orbit_camera.h"

struct GLFWwindow;

namespace vmls {

/// The advice that ends each error of the window.
inline constexpr const char* kUseRender = "use 'vmls render SCENE' to render to a file instead";

/// glfwInit and glfwTerminate; one at a time. Throws Error naming the cause (no display, no
/// Vulkan loader for windows) with a pointer to vmls render.
class GlfwSession {
public:
    GlfwSession();
    ~GlfwSession();
    GlfwSession(const GlfwSession&) = delete;
    GlfwSession& operator=(const GlfwSession&) = delete;

    /// Adds to `gpu` the instance extensions windows need and the test that a queue family can
    /// present to this display.
    void addPresentation(GpuOptions& gpu) const;
    /// The description of GLFW's last error ("" before any).
    static const std::string& lastError();
};

/// What the input callbacks change; the frame loop reads and clears it.
struct WindowInput {
    bool panel = false;   // the panel is drawn (and so ImGui's capture flags are current)
    bool changed = true;  // the view moved: preview, then refine
    bool redraw = false;  // the window needs the last frame again
};

/// A GLFW window without a client API (Vulkan presents to it). Left drag orbits `camera`, right
/// or middle drag pans, the wheel zooms, R resets, F1 toggles the panel, Esc and Q close. Keeps
/// references to `camera`: neither may move while the window lives.
class Window {
public:
    /// Needs a GlfwSession; throws Error if the window cannot be opened.
    Window(int width, int height, const std::string& title, OrbitCamera& camera, bool panel);
    ~Window();
    Window(const Window&) = delete;
    Window& operator=(const Window&) = delete;

    /// GLFW's window, for the presenter's surface and ImGui's backend.
    GLFWwindow* handle() const { return m_window; }
    /// What the callbacks changed since the frame loop last cleared it.
    WindowInput& input() { return m_input; }
    /// The camera the mouse moves.
    OrbitCamera& camera() { return m_camera; }
    /// Esc or Q was pressed, or the window was closed.
    bool shouldClose() const;
    void setTitle(const std::string& title);
    /// The framebuffer's size in pixels (0 x 0 while minimized).
    void framebufferSize(uint32_t& width, uint32_t& height) const;

    /// Handles the pending events, returning at once.
    static void pollEvents();
    /// Waits at most `seconds` for an event, then handles the pending ones.
    static void waitEvents(double seconds);

private:
    static Window& of(GLFWwindow* w);
    static void onCursor(GLFWwindow* w, double x, double y);
    static void onScroll(GLFWwindow* w, double, double yoffset);
    static void onKey(GLFWwindow* w, int key, int, int action, int);
    static void onButton(GLFWwindow* w, int, int, int);
    static void onResize(GLFWwindow* w, int, int);
    static void onRefresh(GLFWwindow* w);
    bool panelHasMouse() const;

    GLFWwindow* m_window = nullptr;
    OrbitCamera& m_camera;
    WindowInput m_input;
    double m_lastX = 0.0, m_lastY = 0.0;  // the cursor, for drags
};

/// The Dear ImGui context and its GLFW backend, installed after the window's callbacks (which it
/// chains to).
class ImGuiSession {
public:
    explicit ImGuiSession(const Window& window);
    ~ImGuiSession();
    ImGuiSession(const ImGuiSession&) = delete;
    ImGuiSession& operator=(const ImGuiSession&) = delete;
};

}  // namespace vmls
