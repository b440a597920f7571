# The Debian package (CPack's DEB generator): everything cmake/install.cmake installs, under /usr.
#   make deb   ->   build/flexsim_VERSION_ARCH.deb   (apt-get install ./build/flexsim_*.deb)
# Depends: the shared libraries the executable and the Python module link (dpkg-shlibdeps finds
# them: SUNDIALS, yaml-cpp, libstdc++), python3 and numpy, which `import flexsim` needs.
# Recommends: what sweeps (Dask, pandas), plots and animations (matplotlib, ffmpeg) and the
# linear models (SciPy) import when used.  Suggests: the headers the CMake package's targets
# need to build against the installed libraries.
# cpack packages what the build made (make deb and the test build first): its preinstall step does
# not build every target again, which on 2 cores took minutes for a tree already built
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME flexsim)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "flexsim maintainers <flexsim@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "planar dynamics of orbiting flexible space manipulators")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_PACKAGE_DIRECTORY ${CMAKE_BINARY_DIR})
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)   # flexsim_VERSION_ARCH.deb
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "python3 (>= 3.11), python3-numpy")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS
    "python3-pandas, python3-scipy, python3-matplotlib, python3-yaml, python3-dask, python3-distributed, ffmpeg, python3-sympy, python3-jinja2, python3-mpmath, g++")   # the last four: kernels on demand
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "libeigen3-dev (>= 3.4), libsundials-dev, libyaml-cpp-dev, nlohmann-json3-dev, cmake")
include(CPack)

# ctest deb_package (tests/deb_package.py): packed into a temporary folder, apt-get's simulated
# installation, unpacked with dpkg -x and run from there
if(FLEXSIM_BUILD_TESTS AND FLEXSIM_BUILD_PYTHON AND NOT FLEXSIM_SANITIZE)
  add_test(NAME deb_package COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/deb_package.py ${CMAKE_BINARY_DIR})
  set_tests_properties(deb_package PROPERTIES TIMEOUT 180)
endif()
