add_executable(test_points test_points.cpp)
target_link_libraries(test_points PRIVATE vmls_reference vmls_test_support GTest::gtest_main)
gtest_discover_tests(test_points PROPERTIES LABELS cpu)
