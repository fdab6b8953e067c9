# Rendering past one process: the MPI session, the k-d split into bricks with ghosts, data- and
# image-parallel renders and ordered compositing (docs/distributed.md). Without MPI (CMake finds
# none) the library builds all the same and refuses launches of more than one rank clearly.
add_library(vmls_distributed STATIC mpi_session.cpp decomposition.cpp brick_volume.cpp
            distributed_render.cpp bricked_render.cpp)
target_link_libraries(vmls_distributed PUBLIC vmls_scene vmls_render PRIVATE vmls_warnings)
# The C interface from C++ (the C++ bindings are deprecated and skipped).
set(MPI_CXX_SKIP_MPICXX ON)
find_package(MPI COMPONENTS CXX)
if(MPI_CXX_FOUND)
  target_link_libraries(vmls_distributed PRIVATE MPI::MPI_CXX)
  target_compile_definitions(vmls_distributed PRIVATE VMLS_HAVE_MPI OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
  set(VMLS_HAVE_MPI ON PARENT_SCOPE)
  set(VMLS_MPIEXEC "${MPIEXEC_EXECUTABLE}" PARENT_SCOPE)
else()
  message(STATUS "MPI not found: vmls runs in one process only (Debian: libopenmpi-dev openmpi-bin)")
endif()
