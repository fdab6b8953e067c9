# The k-d split, the visibility order and the cut of ray spans at brick faces (no MPI needed).
add_executable(test_distributed test_distributed.cpp)
target_link_libraries(test_distributed PRIVATE vmls_distributed GTest::gtest_main)
gtest_discover_tests(test_distributed PROPERTIES LABELS cpu)

# Renders under mpiexec with 1-4 oversubscribed ranks against one process (check_distributed.py).
if(VMLS_HAVE_MPI)
  add_test(NAME distributed.mpi_renders
           COMMAND /usr/bin/env python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_distributed.py
                   $<TARGET_FILE:vmls> ${VMLS_MPIEXEC} ${PROJECT_SOURCE_DIR}/scenes
                   ${CMAKE_CURRENT_BINARY_DIR}/renders)
  # Open MPI refuses root unless told (CI runs as root); the shared-memory transport's single
  # copy needs ptrace rights that containers often lack.
  set_tests_properties(distributed.mpi_renders PROPERTIES LABELS "gpu;mpi" TIMEOUT 900
                       FIXTURES_REQUIRED torus_mesh
                       ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_btl_vader_single_copy_mechanism=none;OMPI_MCA_rmaps_base_oversubscribe=1")
endif()
