# The GPU renderer: uploads, the ray-casting and hull kernels, and the scene renderer over both.
add_library(vmls_render STATIC renderer.cpp hull_gpu.cpp scene_renderer.cpp)
target_link_libraries(vmls_render PUBLIC vmls_gpu vmls_shaders vmls_volume vmls_points vmls_hull
                      vmls_preint vmls_skip PRIVATE vmls_warnings)
