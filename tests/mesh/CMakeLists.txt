# Tests of the mesh module (readers, writer, validation, boundary, TetGen meshing); CPU only.
add_executable(test_mesh test_mesh.cpp)
target_compile_definitions(test_mesh PRIVATE VMLS_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data"
                           VMLS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           VMLS_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}/out")
target_link_libraries(test_mesh PRIVATE vmls_mesh GTest::gtest_main vmls_warnings)
gtest_discover_tests(test_mesh PROPERTIES LABELS cpu)
