# The scene-level pieces (preparation of grids and meshes, the scene renderer) as a library the
# tests share, and the vmls command.
add_library(vmls_prepared STATIC prepared.cpp)
target_include_directories(vmls_prepared PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(vmls_prepared PUBLIC vmls_render vmls_hull vmls_mesh vmls_scene vmls_volume
                      PRIVATE vmls_warnings)

add_executable(vmls main.cpp bench.cpp mesh_command.cpp study_command.cpp view_command.cpp)
target_compile_definitions(vmls PRIVATE VMLS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(vmls PRIVATE vmls_prepared vmls_view vmls_imgui_backends vmls_stability vmls_io
                      vmls_warnings)
