# Regular grids of scalar samples: the analytic Marschner-Lobb volume and raw files.
add_library(vmls_volume STATIC regular_grid.cpp raw_volume.cpp)
target_link_libraries(vmls_volume PUBLIC vmls_base PRIVATE vmls_warnings)
