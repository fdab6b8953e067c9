add_executable(vmls main.cpp)
target_link_libraries(vmls PRIVATE vmls_render vmls_scene vmls_volume vmls_io vmls_warnings)
