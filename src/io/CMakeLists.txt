# Scene files (TOML) and the outputs of a render: EXR/PNG images and stats JSON.
add_library(vmls_scene STATIC scene.cpp scene_writer.cpp bench_file.cpp study_file.cpp)
target_link_libraries(vmls_scene PUBLIC vmls_core PRIVATE tomlplusplus::tomlplusplus vmls_warnings)

add_library(vmls_io STATIC image_io.cpp stats_json.cpp)
target_link_libraries(vmls_io PUBLIC vmls_core PRIVATE OpenEXR::OpenEXR PNG::PNG vmls_warnings)

# Image comparison for golden tests and heat maps of per-pixel counts.
target_sources(vmls_io PRIVATE image_compare.cpp heatmap.cpp)
