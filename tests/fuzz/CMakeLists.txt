# libFuzzer targets, one per reader (VMLS_FUZZ=ON, clang): built with address and undefined-
# behaviour sanitizers by run_fuzz.sh in a build folder of their own, and run by the CTest label
# "fuzz" for a fixed count (tests/fuzz/README.md).
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "VMLS_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++): libFuzzer is clang's")
endif()
set(VMLS_FUZZ_TARGETS)
foreach(name mesh plot3d raw scene)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  list(APPEND VMLS_FUZZ_TARGETS fuzz_${name})
endforeach()
target_link_libraries(fuzz_mesh PRIVATE vmls_mesh)
target_link_libraries(fuzz_plot3d PRIVATE vmls_mesh)
target_link_libraries(fuzz_raw PRIVATE vmls_volume)
target_link_libraries(fuzz_scene PRIVATE vmls_io)
add_custom_target(fuzz_targets DEPENDS ${VMLS_FUZZ_TARGETS})
