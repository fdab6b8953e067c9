include_directories(${CMAKE_CURRENT_SOURCE_DIR})
add_subdirectory(preint)
add_subdirectory(io)
add_subdirectory(mesh)
add_subdirectory(reference)
add_subdirectory(points)
add_subdirectory(gpu)
add_subdirectory(hull)
add_subdirectory(cli)
add_subdirectory(view)
add_subdirectory(support/tests)
add_subdirectory(architecture)

# The readers under libFuzzer with the sanitizers, a fixed count of executions each (clang from
# .ci/install; tests/fuzz/README.md for long runs).
add_test(NAME fuzz.readers
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/fuzz/run_fuzz.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_BINARY_DIR}/fuzz 2000)
set_tests_properties(fuzz.readers PROPERTIES LABELS "cpu;fuzz" TIMEOUT 1500)
