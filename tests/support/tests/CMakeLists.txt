# Tests of the test helpers themselves: the error measures must fail a test fed NaN or infinity.
add_executable(test_support test_error_measure.cpp)
target_link_libraries(test_support PRIVATE vmls_core GTest::gtest_main vmls_warnings)
gtest_discover_tests(test_support PROPERTIES LABELS cpu)
