# Irregular data: tet meshes and scattered points, their readers/writer, meshing with TetGen, and
# PLOT3D curvilinear grids as tet meshes.
find_library(TETGEN_LIBRARY NAMES tet REQUIRED)
find_path(TETGEN_INCLUDE_DIR tetgen.h REQUIRED)
add_library(vmls_mesh STATIC tet_mesh.cpp mesh_io.cpp mesher.cpp plot3d.cpp curvilinear.cpp)
target_include_directories(vmls_mesh PRIVATE ${TETGEN_INCLUDE_DIR})
target_link_libraries(vmls_mesh PUBLIC vmls_base vmls_points PRIVATE ${TETGEN_LIBRARY} vmls_warnings)
