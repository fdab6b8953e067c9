add_executable(vmls main.cpp prepared.cpp bench.cpp mesh_command.cpp)
target_include_directories(vmls PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(vmls PRIVATE VMLS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(vmls PRIVATE vmls_render vmls_hull vmls_mesh vmls_scene vmls_volume vmls_io vmls_warnings)
