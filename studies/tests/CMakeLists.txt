# The stability suite (docs/stability.md): the reduced sweep of every study
# (bench/stability/*.toml with --quick) with its assertions. `ctest -L stability`.
add_executable(test_stability test_anisotropy.cpp test_degenerate.cpp test_far_from_origin.cpp
               test_lmax.cpp test_poor_cells.cpp test_support.cpp test_tables.cpp
               test_termination.cpp)
target_link_libraries(test_stability PRIVATE vmls_studies vmls_test_support GTest::gtest_main)
target_compile_definitions(test_stability PRIVATE VMLS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           VMLS_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}/out")
gtest_discover_tests(test_stability PROPERTIES LABELS stability SKIP_REGULAR_EXPRESSION
                     "\\[  SKIPPED \\]" DISCOVERY_TIMEOUT 60)
