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
add_subdirectory(distributed)

# The readers under libFuzzer with the sanitizers, a fixed count of executions each (clang from
# .ci/install; tests/fuzz/README.md for long runs).
add_test(NAME fuzz.readers
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/fuzz/run_fuzz.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_BINARY_DIR}/fuzz 2000)
set_tests_properties(fuzz.readers PROPERTIES LABELS "cpu;fuzz" TIMEOUT 1500)

# The conversion corpus: VTK 9.1 (Debian python3-vtk9) writes the shared data sets in every format
# and encoding vmls reads, and each renders equal to its original (tests/corpus/run_corpus.py).
add_test(NAME corpus.conversions
         COMMAND bash -c "/usr/bin/python3 \"$0\"/make_corpus.py \"$1\" \"$2\"/files && /usr/bin/python3 \"$0\"/run_corpus.py \"$3\" \"$4\" \"$2\"/files \"$2\"/renders"
                 ${PROJECT_SOURCE_DIR}/tests/corpus ${PROJECT_SOURCE_DIR}/../shared/data
                 ${CMAKE_BINARY_DIR}/corpus $<TARGET_FILE:vmls> ${PROJECT_SOURCE_DIR}/scenes)
set_tests_properties(corpus.conversions PROPERTIES LABELS "gpu;corpus" TIMEOUT 1200)
