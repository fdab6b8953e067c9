# Preintegration tests: quadrature against brute force, tables, lookups, input validation.
add_executable(test_preint test_preint.cpp)
target_link_libraries(test_preint PRIVATE vmls_preint GTest::gtest_main vmls_warnings)
gtest_discover_tests(test_preint PROPERTIES LABELS cpu)

add_executable(test_transfer_function test_transfer_function.cpp)
target_link_libraries(test_transfer_function PRIVATE vmls_preint GTest::gtest_main vmls_warnings)
gtest_discover_tests(test_transfer_function PROPERTIES LABELS cpu)
