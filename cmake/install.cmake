# flexsim installed like a library (`cmake --install build --prefix DIR`, `make install PREFIX=DIR`,
# docs/install.md):
#
#   bin/flexsim                              the command
#   lib/libflexsim_*.a                       the libraries (static; the kernels' is flexsim_generated)
#   include/flexsim/*.hpp                    every library's public headers in one folder
#   lib/cmake/flexsim/                       the CMake package: find_package(flexsim) gives
#                                            flexsim::dynamics, flexsim::simulation, flexsim::scene, ...
#   FLEXSIM_INSTALL_PYTHONDIR/flexsim/       the Python package (default lib/python3/dist-packages,
#                                            where Debian's /usr/bin/python3 looks under /usr)
#   share/man/man1/flexsim.1                 the man page, made from `flexsim --help`
#   share/flexsim/{scenes,examples}/         the paper's scenes and the example scripts
#   share/flexsim/codegen/                   the code generator, for kernels on demand (kernel_provider.hpp)
#   share/doc/flexsim/                       README.md and docs/
#
# Components: `python` is the Python package alone (setup.py installs it with it); the rest is the
# default component.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(FLEXSIM_INSTALL_PYTHONDIR "lib/python3/dist-packages" CACHE STRING
    "where the Python package is installed, relative to the prefix")
set(FLEXSIM_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/flexsim")

# the libraries and the name each has in the package (flexsim::<name>)
set(FLEXSIM_INSTALLED_LIBRARIES generated dynamics io plant integration analysis run simulation scene)

# Each library's headers are under its own include root (runtime/ROOM/flexsim/, generated/include/
# flexsim/) so that the build refuses an include against the layers; installed, they share
# include/flexsim/, which needs their file names to be unique across the roots: checked here, at
# configure time.  In the build tree a library's include root is its source folder; installed,
# include/.
set(_flexsim_header_names)   # each header's name, and the root it is under
set(_flexsim_header_roots)
foreach(name IN LISTS FLEXSIM_INSTALLED_LIBRARIES)
  get_target_property(roots flexsim_${name} INTERFACE_INCLUDE_DIRECTORIES)
  set(interface_dirs)
  if(roots)   # (not flexsim_simulation, which is its parts)
    foreach(root IN LISTS roots)
      file(GLOB headers CONFIGURE_DEPENDS RELATIVE ${root}/flexsim ${root}/flexsim/*.hpp)
      foreach(h IN LISTS headers)
        list(FIND _flexsim_header_names ${h} other)
        if(other GREATER_EQUAL 0)
          list(GET _flexsim_header_roots ${other} other_root)
          message(FATAL_ERROR "${root}/flexsim/${h}: ${other_root}/flexsim/ has a header of that name; "
                              "installed, both would be include/flexsim/${h} (cmake/install.cmake)")
        endif()
        list(APPEND _flexsim_header_names ${h})
        list(APPEND _flexsim_header_roots ${root})
      endforeach()
      install(DIRECTORY ${root}/flexsim DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
      list(APPEND interface_dirs "$<BUILD_INTERFACE:${root}>")
    endforeach()
    list(APPEND interface_dirs "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
  endif()
  set_target_properties(flexsim_${name} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${interface_dirs}"
                                                   EXPORT_NAME ${name})
endforeach()

list(TRANSFORM FLEXSIM_INSTALLED_LIBRARIES PREPEND flexsim_ OUTPUT_VARIABLE _flexsim_targets)
install(TARGETS ${_flexsim_targets} EXPORT flexsim-targets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS flexsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT flexsim-targets NAMESPACE flexsim:: DESTINATION ${FLEXSIM_INSTALL_CMAKEDIR})

# the package's config: relocatable (paths relative to the file), with the dependencies the
# exported targets name (Eigen3::Eigen publicly, SUNDIALS, yaml-cpp and nlohmann_json as the static libraries' links)
configure_package_config_file(cmake/flexsim-config.cmake.in ${CMAKE_BINARY_DIR}/flexsim-config.cmake
                              INSTALL_DESTINATION ${FLEXSIM_INSTALL_CMAKEDIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/flexsim-config-version.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/flexsim-config.cmake ${CMAKE_BINARY_DIR}/flexsim-config-version.cmake
        DESTINATION ${FLEXSIM_INSTALL_CMAKEDIR})

# `flexsim sweep` and `flexsim animate` run the Python package: the one beside the executable in
# the build tree (build/python), or the installed one at this path from bin/
file(RELATIVE_PATH _flexsim_pythondir_from_bin /prefix/${CMAKE_INSTALL_BINDIR} /prefix/${FLEXSIM_INSTALL_PYTHONDIR})
target_compile_definitions(flexsim PRIVATE FLEXSIM_PYTHONDIR_FROM_BIN="${_flexsim_pythondir_from_bin}")

# the Python package: the binding and the pure-Python files the build copies into build/python/flexsim
if(FLEXSIM_BUILD_PYTHON)
  install(TARGETS flexsim_core LIBRARY DESTINATION ${FLEXSIM_INSTALL_PYTHONDIR}/flexsim COMPONENT python)
  install(FILES ${FLEXSIM_PY_SOURCES} DESTINATION ${FLEXSIM_INSTALL_PYTHONDIR}/flexsim COMPONENT python)
endif()

# the man page: `flexsim --help` (the command table of main.cpp) in roff; not in the instrumented
# builds (make sanitize, make fuzz), which are not installed and whose executable should not run
# in the build
if(NOT FLEXSIM_SANITIZE AND NOT FLEXSIM_BUILD_FUZZ)
  add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/flexsim.1
                     COMMAND ${CMAKE_COMMAND} -DFLEXSIM=$<TARGET_FILE:flexsim> -DVERSION=${PROJECT_VERSION}
                             -DOUT=${CMAKE_BINARY_DIR}/flexsim.1 -P ${CMAKE_SOURCE_DIR}/cmake/manpage.cmake
                     DEPENDS flexsim ${CMAKE_SOURCE_DIR}/cmake/manpage.cmake)
  add_custom_target(flexsim_manpage ALL DEPENDS ${CMAKE_BINARY_DIR}/flexsim.1)
  install(FILES ${CMAKE_BINARY_DIR}/flexsim.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
endif()

install(DIRECTORY scenes/ DESTINATION ${CMAKE_INSTALL_DATADIR}/flexsim/scenes FILES_MATCHING PATTERN "*.yaml")
# the generator of kernels on demand, which an installed flexsim finds beside it (kernel_provider.cpp)
install(DIRECTORY codegen/ DESTINATION ${CMAKE_INSTALL_DATADIR}/flexsim/codegen
        PATTERN __pycache__ EXCLUDE PATTERN "*.pyc" EXCLUDE)
install(DIRECTORY examples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/flexsim/examples
        PATTERN __pycache__ EXCLUDE PATTERN "*.pyc" EXCLUDE)
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs)

# ctest install_tree (tests/install_tree.py): the tree installed into a temporary prefix and moved,
# a consumer project built against it, the installed Python package imported from outside.  Not in
# the sanitizer build (its libraries need the sanitizer runtimes the consumer does not link) nor
# without the Python module.
if(FLEXSIM_BUILD_TESTS AND FLEXSIM_BUILD_PYTHON AND NOT FLEXSIM_SANITIZE)
  add_test(NAME install_tree
           COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/install_tree.py ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
  set_tests_properties(install_tree PROPERTIES TIMEOUT 240)
  # ctest pip_venv (tests/pip_venv.py): pip install --no-index --no-build-isolation of the source
  # into a temporary venv (setup.py builds the module in this build tree: nothing is compiled again)
  add_test(NAME pip_venv
           COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/pip_venv.py ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
  set_tests_properties(pip_venv PROPERTIES TIMEOUT 120)
endif()
