# The Python module: vmls/_vmls (pybind11) next to python/vmls/*.py, in the build tree at
# build/python/vmls (PYTHONPATH=build/python) and installed by `pip install .` (pyproject.toml).
# The interpreter of .venv (.ci/install) when there is one, so that the tests import what it built.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS ${PROJECT_SOURCE_DIR}/.venv/bin/python)
  set(Python3_EXECUTABLE ${PROJECT_SOURCE_DIR}/.venv/bin/python)
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)

pybind11_add_module(vmls_python MODULE module.cpp)
set_target_properties(vmls_python PROPERTIES OUTPUT_NAME _vmls
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/vmls)
target_compile_definitions(vmls_python PRIVATE VMLS_VERSION="${PROJECT_VERSION}")
target_link_libraries(vmls_python PRIVATE vmls_scene vmls_distributed vmls_warnings)

set(VMLS_PYTHON_SOURCES vmls/__init__.py)
foreach(file ${VMLS_PYTHON_SOURCES})
  configure_file(${file} ${CMAKE_BINARY_DIR}/python/${file} COPYONLY)
endforeach()

# pip install . (scikit-build-core, pyproject.toml) puts the module beside python/vmls/*.py,
# which it packs itself (wheel.packages).
install(TARGETS vmls_python LIBRARY DESTINATION vmls COMPONENT python)
