# Scattered samples with per-sample supports, k-nearest neighbours and the redundant octree.
add_library(vmls_points STATIC point_set.cpp octree.cpp ellipsoid_supports.cpp)
target_link_libraries(vmls_points PUBLIC vmls_base PRIVATE vmls_warnings)
