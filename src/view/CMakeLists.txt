# The interactive window's mechanics: a GLFW window's swapchain that shows rendered images.
add_library(vmls_view STATIC presenter.cpp)
target_include_directories(vmls_view PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(vmls_view PUBLIC vmls_gpu vmls_io glfw PRIVATE vmls_warnings)
