# Regular grids of scalar samples: the analytic Marschner-Lobb volume, raw and NRRD files.
find_package(ZLIB REQUIRED)
find_package(BZip2 REQUIRED)
add_library(vmls_volume STATIC regular_grid.cpp raw_volume.cpp nrrd.cpp)
target_link_libraries(vmls_volume PUBLIC vmls_base PRIVATE vmls_warnings ZLIB::ZLIB BZip2::BZip2)
