# The shared vocabulary: option enums (values in shaders/shared/options.h), one parameter struct
# per scene section and the table of its keys, the camera basis, the image and the render result.
add_library(vmls_base STATIC data_format.cpp image.cpp rendering.cpp scene_settings.cpp)
target_link_libraries(vmls_base PUBLIC vmls_core vmls_layout PRIVATE vmls_warnings)
