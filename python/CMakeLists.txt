# The Python module `flexsim`: the binding (_core, pybind11) and the pure-Python part, laid out
# as a package in ${CMAKE_BINARY_DIR}/python/flexsim, so that PYTHONPATH=build/python imports it.
set(PYTHON_EXECUTABLE /usr/bin/python3)   # Debian's interpreter, the one with numpy and pandas
find_package(pybind11 2.6 CONFIG REQUIRED)

set(FLEXSIM_PY_DIR ${CMAKE_BINARY_DIR}/python/flexsim)
pybind11_add_module(flexsim_core MODULE NO_EXTRAS core.cpp)   # NO_EXTRAS: no LTO for one small file
set_target_properties(flexsim_core PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${FLEXSIM_PY_DIR})
target_link_libraries(flexsim_core PRIVATE flexsim_scene yaml-cpp)
target_compile_definitions(flexsim_core PRIVATE FLEXSIM_VERSION="${PROJECT_VERSION}")
target_compile_options(flexsim_core PRIVATE -Wall -Wextra)

# the pure-Python files, copied at configure time (CMake reconfigures when one changes)
file(GLOB FLEXSIM_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/flexsim/*.py)
foreach(src ${FLEXSIM_PY_SOURCES})
  get_filename_component(name ${src} NAME)
  configure_file(${src} ${FLEXSIM_PY_DIR}/${name} COPYONLY)
endforeach()
set(FLEXSIM_PY_SOURCES ${FLEXSIM_PY_SOURCES} PARENT_SCOPE)   # the package's files, for its install rule (cmake/install.cmake)
