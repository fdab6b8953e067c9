# The window's logic without a window: the transfer-function editor's operations (CPU) and the
# view session's edits reaching the next frame (GPU, validation layer on).
add_executable(test_transfer_editor test_transfer_editor.cpp)
target_link_libraries(test_transfer_editor PRIVATE vmls_view_session GTest::gtest_main)
gtest_discover_tests(test_transfer_editor PROPERTIES LABELS cpu)

add_executable(test_view_session test_view_session.cpp)
target_link_libraries(test_view_session PRIVATE vmls_view_session GTest::gtest_main)
target_compile_definitions(test_view_session PRIVATE VMLS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(test_view_session PRIVATE ${PROJECT_SOURCE_DIR}/tests)
gtest_discover_tests(test_view_session PROPERTIES LABELS gpu SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]"
                     DISCOVERY_TIMEOUT 60)

add_executable(test_preview_scale test_preview_scale.cpp)
target_link_libraries(test_preview_scale PRIVATE vmls_view_session GTest::gtest_main)
gtest_discover_tests(test_preview_scale PROPERTIES LABELS cpu)
