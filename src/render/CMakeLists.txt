add_library(vmls_render STATIC renderer.cpp hull_gpu.cpp)
target_link_libraries(vmls_render PUBLIC vmls_gpu vmls_shaders vmls_reference vmls_points vmls_hull vmls_io
                      PRIVATE vmls_warnings)
