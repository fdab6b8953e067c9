# The Python module's tests (pytest), one CTest entry per file. They run with .venv/bin/python
# when .ci/install made it (it has pyvista), else with the interpreter the module was built for.
set(VMLS_TEST_PYTHON ${Python3_EXECUTABLE})
if(EXISTS ${PROJECT_SOURCE_DIR}/.venv/bin/python)
  set(VMLS_TEST_PYTHON ${PROJECT_SOURCE_DIR}/.venv/bin/python)
endif()
foreach(name grid errors volumes)
  add_test(NAME python.${name}
           COMMAND ${VMLS_TEST_PYTHON} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py)
  set_tests_properties(python.${name} PROPERTIES
                       ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;VMLS_BIN=$<TARGET_FILE:vmls>"
                       LABELS "gpu;python" TIMEOUT 600)
endforeach()
# The bucky ball's tet mesh comes from the CLI tests' fixture.
set_tests_properties(python.volumes PROPERTIES FIXTURES_REQUIRED bucky_mesh)

# pip install . in a fresh virtual environment (scikit-build-core from PyPI, the Debian libraries
# from .ci/install), then the README's example with the installed module.
add_test(NAME python.pip_install
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pip_install.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_BINARY_DIR}/pip_install)
set_tests_properties(python.pip_install PROPERTIES LABELS "gpu;python;packaging" TIMEOUT 1200)
