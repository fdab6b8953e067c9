# GPU tests run on whatever device the loader offers (lavapipe in CI) with the validation layer;
# without a usable device they are reported as skipped.
add_executable(test_gpu test_gpu_context.cpp test_gpu_mls.cpp test_gpu_render.cpp
               test_gpu_adaptive.cpp test_gpu_shading.cpp test_gpu_kernels.cpp
               test_gpu_points.cpp test_gpu_spans.cpp test_gpu_irregular.cpp test_gpu_skip.cpp
               test_gpu_auto.cpp test_gpu_large_volume.cpp test_gpu_bricks.cpp)
target_link_libraries(test_gpu PRIVATE vmls_scene vmls_distributed vmls_test_support GTest::gtest_main)
target_compile_definitions(test_gpu PRIVATE VMLS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_gpu PROPERTIES LABELS gpu SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]"
                     DISCOVERY_TIMEOUT 60)
