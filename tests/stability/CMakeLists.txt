# The stability suite (docs/stability.md): the reduced sweep of every study
# (bench/stability/*.toml with --quick) with its assertions. `ctest -L stability`.
file(GLOB STABILITY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(test_stability ${STABILITY_TESTS})
target_link_libraries(test_stability PRIVATE vmls_stability GTest::gtest_main)
target_compile_definitions(test_stability PRIVATE VMLS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           VMLS_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}/out")
gtest_discover_tests(test_stability PROPERTIES LABELS stability SKIP_REGULAR_EXPRESSION
                     "\\[  SKIPPED \\]" DISCOVERY_TIMEOUT 60)
