# Regular grids of scalar samples: the analytic Marschner-Lobb volume and raw files.
add_library(vmls_volume STATIC regular_grid.cpp)
target_link_libraries(vmls_volume PUBLIC vmls_core vmls_scene PRIVATE vmls_warnings)
