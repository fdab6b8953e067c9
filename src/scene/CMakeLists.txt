# A scene description turned into what a render needs: the grid or the irregular volume, the
# camera, the tables, the warnings of the stability studies, and what a render writes.
add_library(vmls_scene STATIC prepared_scene.cpp irregular_volume.cpp grid_loading.cpp
            camera_resolution.cpp tables.cpp stability_warnings.cpp outputs.cpp scene_edit.cpp
            volume_data.cpp render_scene.cpp value_ranges.cpp auto_scheme.cpp)
target_link_libraries(vmls_scene PUBLIC vmls_io vmls_render vmls_reference vmls_mesh vmls_hull
                      PRIVATE vmls_warnings)
