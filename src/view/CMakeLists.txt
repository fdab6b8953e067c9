# The interactive window. vmls_view_session: what the window shows and edits (the prepared scene,
# its tables and renderer, the transfer-function editor, the preview scale), with no window, for
# tests. vmls_view: the GLFW window and its input, the swapchain, the Dear ImGui panel and the
# frame loops.
add_library(vmls_view_session STATIC view_session.cpp transfer_editor.cpp preview_scale.cpp)
target_link_libraries(vmls_view_session PUBLIC vmls_scene PRIVATE vmls_warnings)

# Dear ImGui from Debian's libimgui-dev: the library, and its GLFW and Vulkan backends compiled
# from the sources the package installs (they are not part of the project).
find_package(PkgConfig REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
find_path(IMGUI_BACKEND_SOURCES imgui_impl_vulkan.cpp
          PATHS /usr/share/doc/libimgui-dev/examples/backends NO_DEFAULT_PATH)
if (NOT IMGUI_BACKEND_SOURCES)
  message(FATAL_ERROR "the Dear ImGui backend sources (imgui_impl_glfw.cpp, imgui_impl_vulkan.cpp) "
                      "are missing: install libimgui-dev (bash .ci/install)")
endif()
add_library(vmls_imgui_backends STATIC ${IMGUI_BACKEND_SOURCES}/imgui_impl_glfw.cpp
                                       ${IMGUI_BACKEND_SOURCES}/imgui_impl_vulkan.cpp)
target_include_directories(vmls_imgui_backends PUBLIC ${IMGUI_INCLUDE_DIRS}
                           ${IMGUI_INCLUDEDIR}/backends)
target_link_libraries(vmls_imgui_backends PUBLIC PkgConfig::IMGUI glfw Vulkan::Vulkan)

add_library(vmls_view STATIC presenter.cpp panel.cpp window.cpp frame_drawer.cpp refinement.cpp
            interactive_loop.cpp scripted_session.cpp measure_session.cpp view_window.cpp)
target_link_libraries(vmls_view PUBLIC vmls_view_session vmls_gpu glfw
                      PRIVATE vmls_imgui_backends vmls_warnings)
