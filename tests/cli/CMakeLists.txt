# End-to-end tests of the vmls command line: renders from scene files, and bad input that must
# give a clear error (naming the file or key) and a non-zero exit, never a crash.
set(CLI_OUT ${CMAKE_CURRENT_BINARY_DIR}/out)
set(DATA ${PROJECT_SOURCE_DIR}/tests/data)

function(vmls_cli_test name expect regex labels)
  cmake_parse_arguments(T "" "" "ARGS;FILES" ${ARGN})
  add_test(NAME cli.${name}
           COMMAND ${CMAKE_COMMAND} -DVMLS=$<TARGET_FILE:vmls> "-DARGS=${T_ARGS}" -DEXPECT=${expect}
                   "-DREGEX=${regex}" "-DFILES=${T_FILES}" -P ${CMAKE_CURRENT_SOURCE_DIR}/run_vmls.cmake)
  set_tests_properties(cli.${name} PROPERTIES LABELS "${labels}")
endfunction()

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
vmls_cli_test(support_below_one fail "support_below_one.toml:[0-9]+:.*support" cpu
              ARGS render ${DATA}/bad/support_below_one.toml -o ${CLI_OUT}/x.exr)
vmls_cli_test(unknown_option fail "unknown option '--bogus'" cpu ARGS render --bogus)
vmls_cli_test(bad_device_index fail "--device 99 does not exist" gpu
              ARGS render ${DATA}/ml_small.toml --device 99 -o ${CLI_OUT}/x.exr)

# Good input, end to end: EXR + PNG + JSON written, validation layer on (any message fails).
vmls_cli_test(render_gpu ok "ml_small.exr: 48x40" gpu
              ARGS render ${DATA}/ml_small.toml --validate -o ${CLI_OUT}/ml_small.exr
              FILES ${CLI_OUT}/ml_small.exr ${CLI_OUT}/ml_small.png ${CLI_OUT}/ml_small.json)
vmls_cli_test(render_reference ok "ml_small_ref.exr: 48x40" cpu
              ARGS render ${DATA}/ml_small.toml --reference -o ${CLI_OUT}/ml_small_ref.exr
              FILES ${CLI_OUT}/ml_small_ref.exr ${CLI_OUT}/ml_small_ref.png ${CLI_OUT}/ml_small_ref.json)
vmls_cli_test(devices ok "usable" gpu ARGS devices)
vmls_cli_test(info ok "length unit: +0.05" cpu ARGS info ${DATA}/ml_small.toml)

# Every scene shipped in scenes/ parses, and its data file is there with the right size.
foreach(scene marschner_lobb bucky headsq)
  vmls_cli_test(scene_${scene} ok "length unit" cpu ARGS info ${PROJECT_SOURCE_DIR}/scenes/${scene}.toml)
endforeach()
