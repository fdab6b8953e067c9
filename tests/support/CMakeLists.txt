# Test-only helpers: analytic test surfaces for the hull, synthetic grids, points and scenes, and
# the NaN-safe error measures (error_measure.h, header only; its tests in support/tests).
add_library(vmls_test_support STATIC test_surfaces.cpp)
target_include_directories(vmls_test_support PUBLIC ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(vmls_test_support PUBLIC vmls_hull vmls_points PRIVATE vmls_warnings)
