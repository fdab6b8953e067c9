# Files: scene, benchmark and study descriptions (TOML), the outputs of a render (EXR/PNG images,
# stats JSON), image comparison and heat maps.
add_library(vmls_io STATIC scene_file.cpp scene_writer.cpp bench_file.cpp study_file.cpp
            image_io.cpp stats_json.cpp image_compare.cpp heatmap.cpp)
target_link_libraries(vmls_io PUBLIC vmls_base
                      PRIVATE tomlplusplus::tomlplusplus OpenEXR::OpenEXR PNG::PNG vmls_warnings)
