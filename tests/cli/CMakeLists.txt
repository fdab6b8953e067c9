# End-to-end tests of the vmls command line: renders from scene files, and bad input that must
# give a clear error (naming the file or key) and a non-zero exit, never a crash.
set(CLI_OUT ${CMAKE_CURRENT_BINARY_DIR}/out)
set(DATA ${PROJECT_SOURCE_DIR}/tests/data)

# The image check of the "ok" renders (IMAGE and SIZE below) and the images of its own tests.
add_executable(check_image check_image.cpp)
target_link_libraries(check_image PRIVATE vmls_io vmls_warnings)
add_executable(write_test_image write_test_image.cpp)
target_link_libraries(write_test_image PRIVATE vmls_io vmls_warnings)

# IMAGE (an EXR the run writes) with SIZE (WIDTHxHEIGHT): the run passes only if check_image
# finds that size, every pixel finite and alpha > 0 somewhere.
function(vmls_cli_test name expect regex labels)
  cmake_parse_arguments(T "" "IMAGE;SIZE" "ARGS;FILES" ${ARGN})
  add_test(NAME cli.${name}
           COMMAND ${CMAKE_COMMAND} -DVMLS=$<TARGET_FILE:vmls> "-DARGS=${T_ARGS}" -DEXPECT=${expect}
                   "-DREGEX=${regex}" "-DFILES=${T_FILES}" "-DIMAGE=${T_IMAGE}" "-DSIZE=${T_SIZE}"
                   -DCHECK_IMAGE=$<TARGET_FILE:check_image>
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/run_vmls.cmake)
  set_tests_properties(cli.${name} PROPERTIES LABELS "${labels}")
endfunction()

# The image check fails when it must (negative controls, through run_vmls.cmake as the renders
# use it): write_test_image writes the EXR, then the check must pass the good one and reject one
# NaN, one +inf, an empty image and a wrong size, each with its reason.
function(image_check_test name kind size expect regex)
  set(image ${CLI_OUT}/check_image_${name}.exr)
  add_test(NAME cli.check_image_${name}
           COMMAND ${CMAKE_COMMAND} -DVMLS=$<TARGET_FILE:write_test_image>
                   "-DARGS=${image};16x12;${kind}" -DEXPECT=${expect} "-DREGEX=${regex}"
                   -DIMAGE=${image} -DSIZE=${size} -DCHECK_IMAGE=$<TARGET_FILE:check_image>
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/run_vmls.cmake)
  set_tests_properties(cli.check_image_${name} PROPERTIES LABELS cpu)
endfunction()
image_check_test(good ok 16x12 ok "")
image_check_test(nan nan 16x12 bad_image "1 non-finite pixel.*\\(8, 6\\) = \\([0-9.]+, nan")
image_check_test(inf inf 16x12 bad_image "1 non-finite pixel.*\\(15, 0\\) = \\([0-9.]+, [0-9.]+, [0-9.]+, inf")
image_check_test(empty empty 16x12 bad_image "empty \\(alpha 0 everywhere\\)")
image_check_test(wrong_size ok 16x16 bad_image "it is 16x12, expected 16x16")

# Bad input: each is rejected before any Vulkan work, so these need no device.
vmls_cli_test(missing_scene fail "cannot open scene file .*no_such_scene.toml" cpu
              ARGS render ${DATA}/no_such_scene.toml -o ${CLI_OUT}/x.exr)
vmls_cli_test(missing_raw_file fail "missing_raw_file.toml|does_not_exist.raw" cpu
              ARGS render ${DATA}/bad/missing_raw_file.toml -o ${CLI_OUT}/x.exr)
vmls_cli_test(raw_wrong_size fail "wrong_size.raw.*(expected|size)" cpu
              ARGS render ${DATA}/bad/raw_wrong_size.toml -o ${CLI_OUT}/x.exr)
vmls_cli_test(unknown_key fail "unknown_key.toml:[0-9]+:.*unknown key 'fvo'" cpu
              ARGS render ${DATA}/bad/unknown_key.toml -o ${CLI_OUT}/x.exr)
vmls_cli_test(wrong_type fail "wrong_type.toml:[0-9]+:.*width" cpu
              ARGS render ${DATA}/bad/wrong_type.toml -o ${CLI_OUT}/x.exr)
vmls_cli_test(nan_samples fail "nan_2x2x2_f32.raw.*\\(1, 0, 1\\) is nan" cpu
              ARGS render ${DATA}/bad/nan_samples.toml -o ${CLI_OUT}/x.exr)
vmls_cli_test(fov_not_positive fail "fov_zero.toml:[0-9]+:.*fov" cpu
              ARGS render ${DATA}/bad/fov_zero.toml -o ${CLI_OUT}/x.exr)
vmls_cli_test(zero_dims fail "zero_dims.toml:[0-9]+:.*dims" cpu
              ARGS render ${DATA}/bad/zero_dims.toml -o ${CLI_OUT}/x.exr)
vmls_cli_test(support_zero fail "support_zero.toml:[0-9]+:.*support = 0 must be in" cpu
              ARGS render ${DATA}/bad/support_zero.toml -o ${CLI_OUT}/x.exr)
vmls_cli_test(unknown_option fail "unknown option '--bogus'" cpu ARGS render --bogus)
vmls_cli_test(bad_device_index fail "--device 99 does not exist" gpu
              ARGS render ${DATA}/ml_small.toml --device 99 -o ${CLI_OUT}/x.exr)

# Good input, end to end: EXR + PNG + JSON written, validation layer on (any message fails).
vmls_cli_test(render_gpu ok "ml_small.exr: 48x40" gpu
              ARGS render ${DATA}/ml_small.toml --validate -o ${CLI_OUT}/ml_small.exr
              FILES ${CLI_OUT}/ml_small.exr ${CLI_OUT}/ml_small.png ${CLI_OUT}/ml_small.json
              IMAGE ${CLI_OUT}/ml_small.exr SIZE 48x40)
vmls_cli_test(render_reference ok "ml_small_ref.exr: 48x40" cpu
              ARGS render ${DATA}/ml_small.toml --reference -o ${CLI_OUT}/ml_small_ref.exr
              FILES ${CLI_OUT}/ml_small_ref.exr ${CLI_OUT}/ml_small_ref.png ${CLI_OUT}/ml_small_ref.json
              IMAGE ${CLI_OUT}/ml_small_ref.exr SIZE 48x40)
vmls_cli_test(devices ok "usable" gpu ARGS devices)
vmls_cli_test(info ok "length unit: +0.05" cpu ARGS info ${DATA}/ml_small.toml)

# Every scene shipped in scenes/ parses, and its data file is there with the right size.
foreach(scene marschner_lobb marschner_lobb_shaded bucky bucky_shaded headsq)
  vmls_cli_test(scene_${scene} ok "length unit" cpu ARGS info ${PROJECT_SOURCE_DIR}/scenes/${scene}.toml)
endforeach()

# Adaptive scheme: bad parameters, and the truth / heatmap / compare paths end to end.
vmls_cli_test(lmin_above_lmax fail "lmin_above_lmax.toml:[0-9]+:.*l_min = 3 is greater than l_max = 2" cpu
              ARGS render ${DATA}/bad/lmin_above_lmax.toml -o ${CLI_OUT}/x.exr)
vmls_cli_test(lmin_not_positive fail "lmin_zero.toml:[0-9]+:.*l_min = 0 must be > 0" cpu
              ARGS render ${DATA}/bad/lmin_zero.toml -o ${CLI_OUT}/x.exr)
vmls_cli_test(epsilon_not_positive fail "epsilon_negative.toml:[0-9]+:.*epsilon = -0.1 must be > 0" cpu
              ARGS render ${DATA}/bad/epsilon_negative.toml -o ${CLI_OUT}/x.exr)
vmls_cli_test(ratio_too_large fail "ratio_too_large.toml:[0-9]+:.*l_max / l_min = 8000 exceeds 4096" cpu
              ARGS render ${DATA}/bad/ratio_too_large.toml -o ${CLI_OUT}/x.exr)
vmls_cli_test(render_adaptive ok "ml_small_adaptive.exr: 48x40" gpu
              ARGS render ${DATA}/ml_small_adaptive.toml --validate -o ${CLI_OUT}/ml_small_adaptive.exr
                   --heatmap ${CLI_OUT}/ml_small_adaptive_evaluations.png
              FILES ${CLI_OUT}/ml_small_adaptive.exr ${CLI_OUT}/ml_small_adaptive_evaluations.png
              IMAGE ${CLI_OUT}/ml_small_adaptive.exr SIZE 48x40)
vmls_cli_test(render_truth ok "ml_small_truth.exr: 48x40" gpu
              ARGS render ${DATA}/ml_small_adaptive.toml --truth --validate -o ${CLI_OUT}/ml_small_truth.exr
              FILES ${CLI_OUT}/ml_small_truth.exr ${CLI_OUT}/ml_small_truth.json
              IMAGE ${CLI_OUT}/ml_small_truth.exr SIZE 48x40)
vmls_cli_test(compare ok "rmse [0-9.e-]+.*max_abs.*pixels_over_1/255" gpu
              ARGS compare ${CLI_OUT}/ml_small_adaptive.exr ${CLI_OUT}/ml_small_truth.exr
                   --diff ${CLI_OUT}/adaptive_vs_truth.png
              FILES ${CLI_OUT}/adaptive_vs_truth.png)
set_tests_properties(cli.render_adaptive cli.render_truth PROPERTIES FIXTURES_SETUP cli_adaptive_images)
set_tests_properties(cli.compare PROPERTIES FIXTURES_REQUIRED cli_adaptive_images)
# scheme = "auto": the pilot's choice printed and recorded; an impossible target named.
vmls_cli_test(render_auto ok "vmls: auto: (standard step|adaptive l_min) .*pilot RMSE.*ml_small_auto.exr: 48x40" gpu
              ARGS render ${DATA}/ml_small.toml --set integration.scheme=auto --validate
                   -o ${CLI_OUT}/ml_small_auto.exr
              FILES ${CLI_OUT}/ml_small_auto.exr ${CLI_OUT}/ml_small_auto.json
              IMAGE ${CLI_OUT}/ml_small_auto.exr SIZE 48x40)
vmls_cli_test(target_rmse_not_positive fail "--set integration.target_rmse=0: \\[integration\\] target_rmse = 0 must be in \\(0, 1\\]" cpu
              ARGS render ${DATA}/ml_small.toml --set integration.scheme=auto
                   --set integration.target_rmse=0 -o ${CLI_OUT}/x.exr)
vmls_cli_test(info_auto ok "integration: +auto, target RMSE 0.02" cpu
              ARGS info ${DATA}/ml_small.toml --set integration.scheme=auto
                   --set integration.target_rmse=0.02)
vmls_cli_test(render_tiny_reference ok "ml_tiny.exr: 16x16" cpu
              ARGS render ${DATA}/ml_tiny.toml --reference -o ${CLI_OUT}/ml_tiny.exr FILES ${CLI_OUT}/ml_tiny.exr
              IMAGE ${CLI_OUT}/ml_tiny.exr SIZE 16x16)
vmls_cli_test(compare_size_mismatch fail "48.*40.*16.*16|16.*16.*48.*40" gpu
              ARGS compare ${CLI_OUT}/ml_small_adaptive.exr ${CLI_OUT}/ml_tiny.exr)
set_tests_properties(cli.render_tiny_reference PROPERTIES FIXTURES_SETUP cli_tiny_image)
set_tests_properties(cli.compare_size_mismatch PROPERTIES FIXTURES_REQUIRED "cli_adaptive_images;cli_tiny_image")
vmls_cli_test(compare_missing_file fail "no_such.exr" cpu
              ARGS compare ${CLI_OUT}/no_such.exr ${CLI_OUT}/no_such.exr)

# vmls bench --quick (the smoke sweep of bench/table1.toml), then its outputs checked: the CSV's
# columns, finite errors, and the standard scheme's RMSE falling as the step shrinks.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME cli.bench_quick
         COMMAND $<TARGET_FILE:vmls> bench ${PROJECT_SOURCE_DIR}/bench/table1.toml --quick
                 --no-charts -o ${CLI_OUT}/bench_quick)
set_tests_properties(cli.bench_quick PROPERTIES LABELS "gpu;bench" FIXTURES_SETUP bench_quick
                     TIMEOUT 300)
add_test(NAME cli.bench_quick_outputs
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/check_bench.py ${CLI_OUT}/bench_quick)
set_tests_properties(cli.bench_quick_outputs PROPERTIES LABELS "gpu;bench"
                     FIXTURES_REQUIRED bench_quick)

# The stent scene's raw file is derived from the shared .npz by a script of the project.
add_test(NAME cli.make_stent_raw
         COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scenes/make_stent_raw.py)
set_tests_properties(cli.make_stent_raw PROPERTIES LABELS cpu FIXTURES_SETUP stent_raw)
vmls_cli_test(scene_stent ok "128 x 128 x 256 regular grid" cpu
              ARGS info ${PROJECT_SOURCE_DIR}/scenes/stent.toml)
set_tests_properties(cli.scene_stent PROPERTIES FIXTURES_REQUIRED stent_raw)

# Reference methods: a bad method, and analytic on a volume that is not Marschner-Lobb.
vmls_cli_test(unknown_method fail "\\[reconstruction\\] method = \"rbf\" must be one of" cpu
              ARGS info ${DATA}/ml_small.toml --set reconstruction.method=rbf)
vmls_cli_test(analytic_needs_ml fail "bucky.toml: .*analytic.*marschner_lobb" cpu
              ARGS info ${PROJECT_SOURCE_DIR}/scenes/bucky.toml --set reconstruction.method=analytic)
vmls_cli_test(bench_missing_file fail "no_such_bench.toml" cpu
              ARGS bench ${DATA}/no_such_bench.toml)

# Irregular data: the meshes of the scenes made by the documented vmls mesh commands, then every
# mesh scene resolves (reader, supports, octree, hull).
add_test(NAME cli.make_torus_mesh
         COMMAND $<TARGET_FILE:vmls> mesh torus -o ${PROJECT_SOURCE_DIR}/out/data/torus
                 --segments 64 --tets 60000)
set_tests_properties(cli.make_torus_mesh PROPERTIES LABELS cpu FIXTURES_SETUP torus_mesh)
add_test(NAME cli.make_bucky_mesh
         COMMAND $<TARGET_FILE:vmls> mesh box ${PROJECT_SOURCE_DIR}/scenes/bucky.toml --tets 1200000
                 -o ${PROJECT_SOURCE_DIR}/out/data/bucky_1m)
set_tests_properties(cli.make_bucky_mesh PROPERTIES LABELS cpu FIXTURES_SETUP bucky_mesh TIMEOUT 300)
vmls_cli_test(scene_torso ok "8278 vertices, 51419 tets.*octree: +depth" cpu
              ARGS info ${PROJECT_SOURCE_DIR}/scenes/torso.toml)
vmls_cli_test(scene_torus_tets ok "hull: +[0-9]+ boundary faces" cpu
              ARGS info ${PROJECT_SOURCE_DIR}/scenes/torus_tets.toml)
set_tests_properties(cli.scene_torus_tets PROPERTIES FIXTURES_REQUIRED torus_mesh)
vmls_cli_test(scene_bucky_tets ok "1[01][0-9][0-9][0-9][0-9][0-9] tets" cpu
              ARGS info ${PROJECT_SOURCE_DIR}/scenes/bucky_tets.toml)
set_tests_properties(cli.scene_bucky_tets PROPERTIES FIXTURES_REQUIRED bucky_mesh)
# An opaque isosurface of tau 2^32 - 1 (a mutated scene file hung building its tables).
vmls_cli_test(render_opaque_iso ok "opaque_iso.exr: 32x32" gpu
              ARGS render ${PROJECT_SOURCE_DIR}/scenes/marschner_lobb.toml --validate
                   --set camera.width=32 --set camera.height=32
                   --set transfer.iso=[{value=0.5,tau=4294967295}] -o ${CLI_OUT}/opaque_iso.exr
              FILES ${CLI_OUT}/opaque_iso.exr IMAGE ${CLI_OUT}/opaque_iso.exr SIZE 32x32)
vmls_cli_test(render_torso ok "torso.exr: 48x48" gpu
              ARGS render ${PROJECT_SOURCE_DIR}/scenes/torso.toml --validate --set camera.width=48
                   --set camera.height=48 -o ${CLI_OUT}/torso.exr
              FILES ${CLI_OUT}/torso.exr IMAGE ${CLI_OUT}/torso.exr SIZE 48x48)
vmls_cli_test(mesh_method_not_mls fail "torso.toml: .*needs a regular grid" cpu
              ARGS info ${PROJECT_SOURCE_DIR}/scenes/torso.toml --set reconstruction.method=bspline)
vmls_cli_test(mesh_missing_file fail "source = \"mesh\" needs file" cpu
              ARGS info ${DATA}/ml_small.toml --set volume.source=mesh)

# The blunt fin: a curvilinear PLOT3D grid with ellipsoidal or ball supports.
set(BLUNTFIN ${PROJECT_SOURCE_DIR}/scenes/bluntfin.toml)
vmls_cli_test(scene_bluntfin ok
              "40 x 32 x 32 grid.*39 coincident points welded.*supports: +ellipsoids.*hull: +13438 boundary faces"
              cpu ARGS info ${BLUNTFIN})
vmls_cli_test(scene_bluntfin_balls ok "supports: +balls" cpu
              ARGS info ${PROJECT_SOURCE_DIR}/scenes/bluntfin_balls.toml)
vmls_cli_test(render_bluntfin ok "bluntfin.exr: 48x48" gpu
              ARGS render ${BLUNTFIN} --validate --set camera.width=48 --set camera.height=48
                   -o ${CLI_OUT}/bluntfin.exr
              FILES ${CLI_OUT}/bluntfin.exr IMAGE ${CLI_OUT}/bluntfin.exr SIZE 48x48)
vmls_cli_test(bluntfin_pressure ok "values 'pressure' 0.2595" cpu
              ARGS info ${BLUNTFIN} --set volume.array=pressure)
vmls_cli_test(bluntfin_tet_linear ok "reconstruct: +piecewise linear in the tets" cpu
              ARGS info ${BLUNTFIN} --set reconstruction.method=tet_linear)
vmls_cli_test(plot3d_unknown_variable fail "bluntfinq.bin.*'vorticity'.*density" cpu
              ARGS info ${BLUNTFIN} --set volume.array=vorticity)
vmls_cli_test(plot3d_missing_solution fail "no_such.q" cpu
              ARGS info ${BLUNTFIN} --set volume.solution=no_such.q)
vmls_cli_test(plot3d_grid_as_solution fail "bluntfinxyz.bin" cpu
              ARGS info ${BLUNTFIN} --set volume.solution=../../shared/data/bluntfin_plot3d/bluntfinxyz.bin)
vmls_cli_test(plot3d_needs_solution fail "source = \"plot3d\" needs file.*solution" cpu
              ARGS info ${DATA}/ml_small.toml --set volume.source=plot3d)
vmls_cli_test(plot3d_block_out_of_range fail "bluntfinxyz.bin: \\[volume\\] block = 2 but the file has 1 block" cpu
              ARGS info ${BLUNTFIN} --set volume.block=2)
vmls_cli_test(plot3d_block_negative fail "block = -1 must be in \\[0, 2147483647\\]" cpu
              ARGS info ${BLUNTFIN} --set volume.block=-1)
vmls_cli_test(plot3d_block_one ok "40 x 32 x 32 grid" cpu ARGS info ${BLUNTFIN} --set volume.block=1)
vmls_cli_test(torso_ellipsoids ok "supports: +ellipsoids from the one-ring" cpu
              ARGS info ${PROJECT_SOURCE_DIR}/scenes/torso.toml
                   --set reconstruction.support_shape=ellipsoid)
vmls_cli_test(ellipsoids_need_irregular fail "support_shape = \"ellipsoid\".*needs \\[volume\\] source" cpu
              ARGS info ${DATA}/ml_small.toml --set reconstruction.support_shape=ellipsoid)

# Stability warnings (docs/stability.md): a support below the basis' safe one, a volume far out.
vmls_cli_test(support_warning ok "warning: support 1 spacings is below the smallest safe support of the linear basis" cpu
              ARGS info ${DATA}/ml_small.toml --set reconstruction.support=1.0)
vmls_cli_test(far_from_origin_warning ok "warning: the volume lies [0-9.e+]+ length units from the origin" cpu
              ARGS info ${DATA}/ml_small.toml "--set" "volume.translate=[1e11, 0, 0]")
vmls_cli_test(analytic_translate fail "translate moves the samples, but method = \"analytic\"" cpu
              ARGS info ${DATA}/ml_small.toml --set reconstruction.method=analytic "--set" "volume.translate=[1, 0, 0]")
vmls_cli_test(study_unknown fail "unknown_study.toml: \\[study\\] name: unknown study 'nope'" cpu
              ARGS bench ${DATA}/bad/unknown_study.toml -o ${CLI_OUT}/study)

# vmls view: without a display it points to vmls render; under Xvfb (skipped when xvfb-run is
# missing) a scripted session's screenshot equals vmls render of the same camera.
add_test(NAME cli.view_no_display
         COMMAND ${CMAKE_COMMAND} -DVMLS=env
                 "-DARGS=-u;DISPLAY;-u;WAYLAND_DISPLAY;$<TARGET_FILE:vmls>;view;${DATA}/ml_small.toml"
                 -DEXPECT=fail "-DREGEX=needs a display.*vmls render" -P ${CMAKE_CURRENT_SOURCE_DIR}/run_vmls.cmake)
set_tests_properties(cli.view_no_display PROPERTIES LABELS cpu)
add_test(NAME cli.view_xvfb_matches_render
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/view_xvfb.sh $<TARGET_FILE:vmls> ${DATA}/ml_small.toml
                 ${CLI_OUT}/view)
set_tests_properties(cli.view_xvfb_matches_render PROPERTIES LABELS "gpu;render" SKIP_RETURN_CODE 77)

# The command line's own contract: --version, and every command's --help prints its usage and
# exits 0; usage errors name the option or argument (no device needed).
vmls_cli_test(version ok "^vmls [0-9]+\\.[0-9]+\\.[0-9]+" cpu ARGS --version)
vmls_cli_test(help ok "Usage: vmls COMMAND.*render.*view.*compare.*info.*devices.*bench.*mesh" cpu
              ARGS --help)
foreach(command render view compare info devices bench mesh "mesh box" "mesh surface" "mesh torus"
                "mesh info" "mesh convert")
  string(REPLACE " " "_" name "${command}")
  string(REPLACE " " ";" args "${command}")
  vmls_cli_test(help_${name} ok "Usage: vmls ${command}.*-h,--help" cpu
                ARGS ${args} --help)
endforeach()
vmls_cli_test(no_command fail "vmls: error: no command given.Usage: vmls COMMAND" cpu ARGS)
vmls_cli_test(unknown_command fail "vmls: error: unknown command 'bogus'" cpu ARGS bogus)
vmls_cli_test(missing_value fail "vmls: error: option --set needs TABLE.KEY=VALUE" cpu
              ARGS render ${DATA}/ml_small.toml --set)
vmls_cli_test(missing_output fail "vmls: error: option -o needs an output path" cpu
              ARGS render ${DATA}/ml_small.toml -o)
vmls_cli_test(two_scenes fail "vmls: error: vmls render needs exactly one scene file" cpu
              ARGS render ${DATA}/ml_small.toml ${DATA}/ml_tiny.toml)
vmls_cli_test(gain_not_positive fail "vmls: error: --gain needs a positive number, got '0'" cpu
              ARGS compare a.exr b.exr --gain 0)
vmls_cli_test(device_not_index fail "vmls: error: --device needs a device index, got 'x'" cpu
              ARGS render ${DATA}/ml_small.toml --device x)
vmls_cli_test(view_needs_scene fail "vmls: error: vmls view needs exactly one scene file" cpu
              ARGS view)
vmls_cli_test(view_unknown_option fail "vmls: error: unknown option '--bogus'" cpu
              ARGS view ${DATA}/ml_small.toml --bogus)
vmls_cli_test(view_frames_range fail "--frames needs a whole number from 1 to 1000000, got 0" cpu
              ARGS view ${DATA}/ml_small.toml --frames 0)
vmls_cli_test(view_screenshot_needs_frames fail "--screenshot needs --frames N" cpu
              ARGS view ${DATA}/ml_small.toml --screenshot ${CLI_OUT}/x.exr)
vmls_cli_test(view_measure_alone fail "--measure runs its own session; it takes --frames N only" cpu
              ARGS view ${DATA}/ml_small.toml --measure --orbit 10)
vmls_cli_test(mesh_needs_subcommand fail "vmls mesh needs a subcommand \\(box, surface, torus" cpu
              ARGS mesh)
vmls_cli_test(mesh_unknown_option fail "unknown option '--bogus' for vmls mesh" cpu
              ARGS mesh info ${DATA}/ml_small.toml --bogus)
vmls_cli_test(mesh_missing_value fail "option --tets needs a value" cpu
              ARGS mesh box ${DATA}/ml_tiny.toml -o ${CLI_OUT}/x --tets)
vmls_cli_test(mesh_not_whole fail "--tets needs a whole number, got '2.5'" cpu
              ARGS mesh box ${DATA}/ml_tiny.toml -o ${CLI_OUT}/x --tets 2.5)

# Data files by their extension (issue 16): `vmls info FILE` shows what vmls sees in any readable
# file, a scene names a file without a source, and bad files fail with one sentence.
set(XML ${PROJECT_SOURCE_DIR}/tests/mesh/data/vtk_xml)
set(NRRD ${PROJECT_SOURCE_DIR}/tests/data/nrrd)
vmls_cli_test(info_file_vti ok "img_raw_zlib_32_le.vti.*volume: +5 x 4 x 3 regular grid" cpu
              ARGS info ${XML}/img_raw_zlib_32_le.vti)
vmls_cli_test(info_file_vtu_mixed ok "cells: +1 tetra, 1 voxel, 1 hexahedron, 1 wedge, 1 pyramid; skipped: 1 vertex" cpu
              ARGS info ${XML}/mixed_binary_zlib.vtu)
vmls_cli_test(info_file_vts ok "curvilinear: " cpu ARGS info ${XML}/sgrid_binary_zlib.vts)
vmls_cli_test(info_file_vtp ok "scattered points" cpu
              ARGS info ${XML}/cloud.vtp --set reconstruction.neighbours=4)
vmls_cli_test(info_file_nrrd ok "regular grid" cpu ARGS info ${NRRD}/slicer.nrrd)
vmls_cli_test(info_file_nhdr ok "regular grid" cpu ARGS info ${NRRD}/detached_gz.nhdr)
vmls_cli_test(info_file_legacy_grid ok "68 x 68 x 68 regular grid, values 0 .. 255" cpu
              ARGS info ${PROJECT_SOURCE_DIR}/../shared/data/iron_protein_68/ironProt.vtk)
vmls_cli_test(info_file_unknown fail "make_fixtures.py\": the extension does not tell the format" cpu
              ARGS info ${DATA}/make_fixtures.py)
vmls_cli_test(info_file_missing fail "vmls info: cannot open .*no_such.vti" cpu
              ARGS info ${XML}/no_such.vti)
vmls_cli_test(info_file_nan fail "img_nan.vti: the value of point 5 .* is nan" cpu
              ARGS info ${XML}/img_nan.vti)
vmls_cli_test(info_file_rotated_nrrd fail "bad_rotated.nrrd.*not axis-aligned" cpu
              ARGS info ${NRRD}/bad_rotated.nrrd)
vmls_cli_test(render_vti_no_source ok "vti_grid.exr: 32x32" gpu
              ARGS render ${DATA}/vti_grid.toml --validate -o ${CLI_OUT}/vti_grid.exr
              FILES ${CLI_OUT}/vti_grid.exr IMAGE ${CLI_OUT}/vti_grid.exr SIZE 32x32)
