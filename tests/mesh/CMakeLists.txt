# Tests of the mesh module (readers, writer, validation, boundary, TetGen meshing); CPU only.
add_executable(test_mesh test_mesh.cpp test_cells.cpp)
target_compile_definitions(test_mesh PRIVATE VMLS_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data"
                           VMLS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           VMLS_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}/out")
target_link_libraries(test_mesh PRIVATE vmls_scene GTest::gtest_main vmls_warnings)
gtest_discover_tests(test_mesh PROPERTIES LABELS cpu)

# The VTK XML reader on files VTK wrote (make_vtk_xml_fixtures.py) and on broken copies of them.
add_executable(test_vtk_xml test_vtk_xml.cpp)
target_compile_definitions(test_vtk_xml PRIVATE VMLS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           VMLS_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}/out")
target_link_libraries(test_vtk_xml PRIVATE vmls_mesh GTest::gtest_main vmls_warnings)
gtest_discover_tests(test_vtk_xml TEST_PREFIX "mesh.vtk_xml." PROPERTIES LABELS cpu)

# PLOT3D reader/writer and the curvilinear grid as a tet mesh (the blunt fin); `ctest -R plot3d`.
add_executable(test_plot3d test_plot3d.cpp)
target_compile_definitions(test_plot3d PRIVATE
                           VMLS_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data"
                           VMLS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           VMLS_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}/out")
target_link_libraries(test_plot3d PRIVATE vmls_reference vmls_hull GTest::gtest_main vmls_warnings)
gtest_discover_tests(test_plot3d TEST_PREFIX "plot3d." PROPERTIES LABELS cpu)

# The command line: `vmls mesh` end to end, with run_vmls.cmake of tests/cli (same checks).
set(MESH_OUT ${CMAKE_CURRENT_BINARY_DIR}/out/cli)
set(SHARED ${PROJECT_SOURCE_DIR}/../shared/data)
function(vmls_mesh_cli_test name expect regex)
  cmake_parse_arguments(T "" "" "ARGS;FILES" ${ARGN})
  add_test(NAME cli.mesh_${name}
           COMMAND ${CMAKE_COMMAND} -DVMLS=$<TARGET_FILE:vmls> "-DARGS=${T_ARGS}" -DEXPECT=${expect}
                   "-DREGEX=${regex}" "-DFILES=${T_FILES}"
                   -P ${PROJECT_SOURCE_DIR}/tests/cli/run_vmls.cmake)
  set_tests_properties(cli.mesh_${name} PROPERTIES LABELS cpu)
endfunction()

vmls_mesh_cli_test(info_tetra ok "points: +55.*tets: +160.*80 fixed"
                   ARGS mesh info ${SHARED}/small_tet_meshes/tetraMesh.vtk)
vmls_mesh_cli_test(info_torso ok "points: +8278.*tets: +51419.*boundary: +1500 faces"
                   ARGS mesh info ${SHARED}/utah_torso_tet/utahtorso_lowres_voltage_tets.vtk)
vmls_mesh_cli_test(info_velocity ok "'\\|velocity\\|' 0 \\.\\. 1\\.004"
                   ARGS mesh info ${SHARED}/small_tet_meshes/CylinderLinear.vtk --array velocity)
vmls_mesh_cli_test(info_bad_index fail "bad_index.vtk: cell 0 \\(tetra\\) point 3 has index 9"
                   ARGS mesh info ${CMAKE_CURRENT_SOURCE_DIR}/data/bad_index.vtk)
vmls_mesh_cli_test(info_nan_value fail "nan_value.xyzf: the value of point 2 is nan"
                   ARGS mesh info ${CMAKE_CURRENT_SOURCE_DIR}/data/nan_value.xyzf)
vmls_mesh_cli_test(info_missing fail "cannot open mesh file .*no_such.vtk"
                   ARGS mesh info ${CMAKE_CURRENT_SOURCE_DIR}/data/no_such.vtk)
vmls_mesh_cli_test(box ok "tets: +[0-9]+.*boundary"
                   ARGS mesh box ${PROJECT_SOURCE_DIR}/tests/data/ml_tiny.toml --tets 3000 --points 20
                        -o ${MESH_OUT}/ml_tiny_box
                   FILES ${MESH_OUT}/ml_tiny_box.node ${MESH_OUT}/ml_tiny_box.ele)
vmls_mesh_cli_test(box_read_back ok "format|tetgen" ARGS mesh info ${MESH_OUT}/ml_tiny_box.ele)
set_tests_properties(cli.mesh_box PROPERTIES FIXTURES_SETUP mesh_box)
set_tests_properties(cli.mesh_box_read_back PROPERTIES FIXTURES_REQUIRED mesh_box)
vmls_mesh_cli_test(torus ok "torus volume"
                   ARGS mesh torus -o ${MESH_OUT}/torus --R 1 --r 0.4 --segments 32 --max-volume 0.005
                   FILES ${MESH_OUT}/torus.off ${MESH_OUT}/torus.node ${MESH_OUT}/torus.ele)
vmls_mesh_cli_test(surface ok "values: +'z' -0.4"
                   ARGS mesh surface ${MESH_OUT}/torus.off -o ${MESH_OUT}/torus_z --field z
                   FILES ${MESH_OUT}/torus_z.node ${MESH_OUT}/torus_z.ele)
set_tests_properties(cli.mesh_torus PROPERTIES FIXTURES_SETUP mesh_torus)
set_tests_properties(cli.mesh_surface PROPERTIES FIXTURES_REQUIRED mesh_torus)
vmls_mesh_cli_test(bad_quality fail "--quality 0.5 is below 1"
                   ARGS mesh box ${PROJECT_SOURCE_DIR}/tests/data/ml_tiny.toml --quality 0.5
                        -o ${MESH_OUT}/x)
vmls_mesh_cli_test(unknown_sub fail "unknown mesh subcommand 'bogus'" ARGS mesh bogus)
vmls_mesh_cli_test(no_output fail "needs -o OUT"
                   ARGS mesh box ${PROJECT_SOURCE_DIR}/tests/data/ml_tiny.toml)
vmls_mesh_cli_test(info_vtu_mixed ok "cells: +1 tetra, 1 voxel, 1 hexahedron, 1 wedge, 1 pyramid; skipped: 1 vertex.*tets: +18 "
                   ARGS mesh info ${CMAKE_CURRENT_SOURCE_DIR}/data/vtk_xml/mixed_binary_zlib.vtu)
vmls_mesh_cli_test(info_vti_is_a_grid fail "img_ascii.vti: DATASET structured_points is a regular grid, not a mesh"
                   ARGS mesh info ${CMAKE_CURRENT_SOURCE_DIR}/data/vtk_xml/img_ascii.vti)
