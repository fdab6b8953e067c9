# Irregular data: tet meshes and scattered points, their readers/writer, meshing with TetGen, and
# PLOT3D curvilinear grids as tet meshes.
find_library(TETGEN_LIBRARY NAMES tet REQUIRED)
find_path(TETGEN_INCLUDE_DIR tetgen.h REQUIRED)
add_library(vmls_mesh STATIC tet_mesh.cpp cells.cpp mesh_io.cpp mesher.cpp plot3d.cpp curvilinear.cpp
            vtk_xml.cpp)
# VTK XML: pugixml for the document, zlib, LZ4 and LZMA for compressed arrays.
find_package(pugixml CONFIG REQUIRED)
find_package(ZLIB REQUIRED)
find_package(LibLZMA REQUIRED)
find_library(LZ4_LIBRARY NAMES lz4 REQUIRED)
find_path(LZ4_INCLUDE_DIR lz4.h REQUIRED)
target_include_directories(vmls_mesh PRIVATE ${TETGEN_INCLUDE_DIR} ${LZ4_INCLUDE_DIR})
target_link_libraries(vmls_mesh PUBLIC vmls_base vmls_points PRIVATE ${TETGEN_LIBRARY} pugixml::pugixml
                      ZLIB::ZLIB LibLZMA::LibLZMA ${LZ4_LIBRARY} vmls_warnings)
