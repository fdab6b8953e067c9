add_executable(test_reference test_mls_reference.cpp test_kernels.cpp test_adaptive.cpp test_shading.cpp)
target_link_libraries(test_reference PRIVATE vmls_reference GTest::gtest_main)
gtest_discover_tests(test_reference PROPERTIES LABELS cpu)
