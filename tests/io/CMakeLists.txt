# Tests of scene parsing, regular grids and image/stats output; none needs a Vulkan device.
add_executable(io_test_scene test_scene.cpp)
target_link_libraries(io_test_scene PRIVATE vmls_io GTest::gtest_main vmls_warnings)
# The writer tests read back every scene shipped in scenes/.
target_compile_definitions(io_test_scene PRIVATE VMLS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(io_test_scene PROPERTIES LABELS cpu)

add_executable(io_test_volume test_volume.cpp)
target_link_libraries(io_test_volume PRIVATE vmls_scene GTest::gtest_main vmls_warnings)
gtest_discover_tests(io_test_volume PROPERTIES LABELS cpu)

add_executable(io_test_image_io test_image_io.cpp)
target_link_libraries(io_test_image_io PRIVATE vmls_io PNG::PNG GTest::gtest_main vmls_warnings)
gtest_discover_tests(io_test_image_io PROPERTIES LABELS cpu)

add_executable(io_test_image_compare test_image_compare.cpp)
target_link_libraries(io_test_image_compare PRIVATE vmls_io GTest::gtest_main vmls_warnings)
gtest_discover_tests(io_test_image_compare PROPERTIES LABELS cpu)

add_executable(io_test_heatmap test_heatmap.cpp)
target_link_libraries(io_test_heatmap PRIVATE vmls_io PNG::PNG GTest::gtest_main vmls_warnings)
gtest_discover_tests(io_test_heatmap PROPERTIES LABELS cpu)

# The scene-settings tables against the reader's messages, the writer and scenes/README.md.
add_executable(io_test_scene_settings test_scene_settings.cpp)
target_link_libraries(io_test_scene_settings PRIVATE vmls_io GTest::gtest_main vmls_warnings)
target_compile_definitions(io_test_scene_settings PRIVATE VMLS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(io_test_scene_settings PROPERTIES LABELS cpu)

# NRRD files written by pynrrd and by hand (tests/data/nrrd/make_nrrd_fixtures.py).
add_executable(io_test_nrrd test_nrrd.cpp)
target_link_libraries(io_test_nrrd PRIVATE vmls_volume GTest::gtest_main vmls_warnings)
target_compile_definitions(io_test_nrrd PRIVATE VMLS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(io_test_nrrd PROPERTIES LABELS cpu)
