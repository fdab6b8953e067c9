add_executable(test_hull test_hull.cpp)
target_link_libraries(test_hull PRIVATE vmls_hull vmls_test_support GTest::gtest_main)
target_compile_options(test_hull PRIVATE -ffp-contract=off)
gtest_discover_tests(test_hull PROPERTIES LABELS cpu DISCOVERY_TIMEOUT 60)

add_executable(test_gpu_hull test_gpu_hull.cpp)
target_link_libraries(test_gpu_hull PRIVATE vmls_render vmls_test_support GTest::gtest_main)
gtest_discover_tests(test_gpu_hull PROPERTIES LABELS gpu SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]"
                     DISCOVERY_TIMEOUT 60)
