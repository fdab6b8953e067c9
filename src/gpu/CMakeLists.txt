add_library(vmls_gpu STATIC vulkan_context.cpp gpu_buffer.cpp compute_kernel.cpp gpu_timer.cpp)
target_link_libraries(vmls_gpu PUBLIC vmls_core Vulkan::Vulkan PRIVATE vmls_warnings)
