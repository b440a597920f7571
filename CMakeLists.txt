cmake_minimum_required(VERSION 3.20)
project(flexsim VERSION 0.1 LANGUAGES CXX)

option(FLEXSIM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(FLEXSIM_BUILD_BENCH "Build the Google Benchmark drivers" ON)
option(FLEXSIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FLEXSIM_BUILD_PYTHON "Build the Python module (python/, pybind11)" ON)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# The instrumented builds (sanitizers, fuzzing) check memory and undefined behaviour, not speed:
# they leave out the unroll pragmas of the small kernels (FLEXSIM_UNROLL, small.hpp), whose
# unrolled variants made the instrumented multiplier solver (multipliers.cpp) take 4 minutes to compile.
if(FLEXSIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_compile_definitions(FLEXSIM_UNROLL=)
  add_link_options(-fsanitize=address,undefined)
endif()

# The Python module is a shared object that links the static libraries: their code is compiled
# position independent (the executables are PIE anyway on Debian), without semantic
# interposition, which would keep GCC from inlining the libraries' exported functions.
if(FLEXSIM_BUILD_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  add_compile_options(-fno-semantic-interposition)
endif()

# ---- generated kernels: their own library, never edited by hand ----------------------------
include(generated/sources.cmake)
add_library(flexsim_generated STATIC ${FLEXSIM_GENERATED_SOURCES})
target_include_directories(flexsim_generated PUBLIC generated/include)
# -fno-tree-vectorize: see the runtime below (the 3-mode paper chain: 3150 -> 2400 ns per unit)
# (the same flags compile the kernels built on demand, runtime/dynamics/kernel_provider.cpp)
set(FLEXSIM_KERNEL_FLAGS -O2 -fno-tree-vectorize)
target_compile_options(flexsim_generated PRIVATE ${FLEXSIM_KERNEL_FLAGS} -Wall -Wno-unused-variable)

# ---- runtime: libraries by layer, one direction of dependency ------------------------------
# dynamics (Eigen, the generated kernels) <- simulation (five rooms below; SUNDIALS) <- scene
# (yaml-cpp) <- cli.
# Each library's folder holds its own flexsim/ headers and only it and its dependants see them,
# so an include against the direction (a dynamics file including a simulation or scene header,
# the simulation including scene.hpp or yaml-cpp) does not compile.
#
# -O2 -fno-tree-vectorize, not Release's -O3: GCC's auto-vectorizer turns the loops over the
# 3 x 3 and 2 x 2 blocks of the O(N) passes into shuffles and peeled remainders.  On the rigid
# chain of bench/peers_bench.cpp, per body: -O3 -30 % slower than -O2, and -O2 15-20 % slower
# than -O2 -fno-tree-vectorize.  Eigen's own SIMD (explicit intrinsics) is not affected.
function(flexsim_runtime_options target)
  target_compile_options(${target} PRIVATE -Wall -Wextra "$<$<CONFIG:Release>:-O2;-fno-tree-vectorize>")
endfunction()

add_library(flexsim_dynamics STATIC
  runtime/dynamics/coordinates.cpp
  runtime/dynamics/model.cpp
  runtime/dynamics/kinematics.cpp
  runtime/dynamics/cos_sin.cpp
  runtime/dynamics/body_terms.cpp
  runtime/dynamics/workspace.cpp
  runtime/dynamics/forward_dynamics.cpp
  runtime/dynamics/multipliers.cpp
  runtime/dynamics/articulated.cpp
  runtime/dynamics/dense_dynamics.cpp
  runtime/dynamics/energy.cpp
  runtime/dynamics/geometry.cpp
  runtime/dynamics/kernel_provider.cpp
  runtime/dynamics/spatial/model.cpp
  runtime/dynamics/spatial/articulated.cpp
  runtime/dynamics/spatial/flexible_body.cpp
  runtime/dynamics/spatial/platform_body.cpp
  runtime/dynamics/spatial/reference.cpp
  runtime/dynamics/spatial/dense_dynamics.cpp
  runtime/dynamics/spatial/energy.cpp
  runtime/dynamics/spatial/field.cpp
  runtime/dynamics/spatial/reference_field.cpp
  runtime/dynamics/spatial/reference_shapes.cpp
  runtime/dynamics/dynamics.cpp
  runtime/dynamics/spatial/dynamics.cpp
  runtime/dynamics/spatial/points.cpp
  runtime/dynamics/spatial/geometry.cpp
)
target_include_directories(flexsim_dynamics PUBLIC runtime/dynamics)
target_link_libraries(flexsim_dynamics PUBLIC flexsim_generated Eigen3::Eigen ${CMAKE_DL_LIBS})
# where the kernels a scene needs beyond the catalogue come from (each overridable at run time,
# flexsim/kernel_provider.hpp): the generator, the kernels' header, the compiler and its flags
list(JOIN FLEXSIM_KERNEL_FLAGS " " FLEXSIM_KERNEL_FLAGS_TEXT)
set_source_files_properties(runtime/dynamics/kernel_provider.cpp PROPERTIES COMPILE_DEFINITIONS
  "FLEXSIM_KERNEL_CODEGEN_DIR=\"${CMAKE_SOURCE_DIR}/codegen\";FLEXSIM_KERNEL_INCLUDE_DIR=\"${CMAKE_SOURCE_DIR}/generated/include\";FLEXSIM_KERNEL_CXX=\"${CMAKE_CXX_COMPILER}\";FLEXSIM_KERNEL_FLAGS=\"${FLEXSIM_KERNEL_FLAGS_TEXT}\"")
flexsim_runtime_options(flexsim_dynamics)
# one loop over the chain's angles, vectorized; no fused multiply-adds, so that its AVX2 clone and
# its baseline one give the same bits (cos_sin.cpp)
set_source_files_properties(runtime/dynamics/cos_sin.cpp PROPERTIES COMPILE_OPTIONS "-ftree-vectorize;-ffp-contract=off")
# the spatial recursion's 3-vectors and 3 x 3 blocks: vectorized it is some 20 % faster a body on
# issue 25's z-y chain (1.9 -> 1.55 us at N = 10, 195 -> 160 us at N = 1000), unlike the planar
# passes above; no reassociation, so the same bits
set_source_files_properties(runtime/dynamics/spatial/articulated.cpp runtime/dynamics/spatial/flexible_body.cpp
                            PROPERTIES COMPILE_OPTIONS "-ftree-vectorize")

# The simulation layer is five rooms, each its own library and include root, one direction:
# io (atomic files) and dynamics <- plant (the first-order system, controller, output rows)
# <- integration (SUNDIALS and the fixed-step methods) and analysis (linear model, modes,
# validity) <- run (the run session, its folder, error estimate, work-precision study).
# flexsim_simulation is all of them (docs/architecture.md).
add_library(flexsim_io STATIC runtime/io/files.cpp)
target_include_directories(flexsim_io PUBLIC runtime/io)
target_link_libraries(flexsim_io PUBLIC nlohmann_json::nlohmann_json)   # flexsim/json.hpp, header-only
flexsim_runtime_options(flexsim_io)

add_library(flexsim_plant STATIC
  runtime/plant/plant.cpp
  runtime/plant/control.cpp
  runtime/plant/shaping.cpp
  runtime/plant/control_loop.cpp
  runtime/plant/output_rows.cpp
)
target_include_directories(flexsim_plant PUBLIC runtime/plant)
target_link_libraries(flexsim_plant PUBLIC flexsim_dynamics)
flexsim_runtime_options(flexsim_plant)

add_library(flexsim_integration STATIC
  runtime/integration/integrator.cpp
  runtime/integration/cvode_family.cpp
  runtime/integration/arkode_family.cpp
  runtime/integration/fixed_step_family.cpp
  runtime/integration/exponential_adams.cpp
  runtime/integration/serial_ops.cpp
  runtime/integration/stiffness.cpp
)
target_include_directories(flexsim_integration PUBLIC runtime/integration)
target_link_libraries(flexsim_integration PUBLIC flexsim_plant)
target_link_libraries(flexsim_integration PRIVATE SUNDIALS::cvode SUNDIALS::arkode SUNDIALS::nvecserial
                      SUNDIALS::sunlinsoldense SUNDIALS::sunlinsolspgmr SUNDIALS::sunmatrixdense
                      SUNDIALS::sunnonlinsolfixedpoint)
flexsim_runtime_options(flexsim_integration)
# element-wise loops only (no reductions are reordered without -ffast-math): vectorizing them
# leaves every result bit for bit (serial_ops.hpp)
set_source_files_properties(runtime/integration/serial_ops.cpp PROPERTIES COMPILE_OPTIONS "-ftree-vectorize")

add_library(flexsim_analysis STATIC
  runtime/analysis/linearize.cpp
  runtime/analysis/modes.cpp
  runtime/analysis/validity.cpp
  runtime/analysis/spatial_validity.cpp
  runtime/analysis/contact.cpp
  runtime/analysis/riccati.cpp
  runtime/analysis/vibration.cpp
)
target_include_directories(flexsim_analysis PUBLIC runtime/analysis)
target_link_libraries(flexsim_analysis PUBLIC flexsim_plant flexsim_io)
flexsim_runtime_options(flexsim_analysis)

find_package(nlohmann_json 3 REQUIRED)   # the run room's JSON (public: run.hpp returns it): run.json, geometry.json, wp.json, their reader
add_library(flexsim_run STATIC
  runtime/run/run.cpp
  runtime/run/state_file.cpp
  runtime/run/run_folder.cpp
  runtime/run/run_files.cpp
  runtime/run/run_summary.cpp
  runtime/run/error_estimate.cpp
  runtime/run/work_precision.cpp
)
target_include_directories(flexsim_run PUBLIC runtime/run)
target_link_libraries(flexsim_run PUBLIC flexsim_integration flexsim_analysis flexsim_io nlohmann_json::nlohmann_json)
flexsim_runtime_options(flexsim_run)

add_library(flexsim_simulation INTERFACE)
target_link_libraries(flexsim_simulation INTERFACE flexsim_run)

add_library(flexsim_scene STATIC runtime/scene/scene.cpp)
target_include_directories(flexsim_scene PUBLIC runtime/scene)
target_link_libraries(flexsim_scene PUBLIC flexsim_simulation PRIVATE yaml-cpp)
flexsim_runtime_options(flexsim_scene)

# the viewer's page template (viewer/view.html), compiled into the executable: `flexsim view`
# needs no file beside it
add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/view_template.cpp
                   COMMAND ${CMAKE_COMMAND} -DIN=${CMAKE_SOURCE_DIR}/viewer/view.html
                           -DOUT=${CMAKE_BINARY_DIR}/view_template.cpp -P ${CMAKE_SOURCE_DIR}/viewer/embed.cmake
                   DEPENDS ${CMAKE_SOURCE_DIR}/viewer/view.html ${CMAKE_SOURCE_DIR}/viewer/view3d.js
                           ${CMAKE_SOURCE_DIR}/viewer/embed.cmake)
add_executable(flexsim runtime/cli/main.cpp runtime/cli/view.cpp ${CMAKE_BINARY_DIR}/view_template.cpp)
target_link_libraries(flexsim PRIVATE flexsim_scene)
target_compile_options(flexsim PRIVATE -Wall -Wextra)

# ---- Python module ----------------------------------------------------------------------------
if(FLEXSIM_BUILD_PYTHON)
  add_subdirectory(python)
endif()

# ---- tests ------------------------------------------------------------------------------------
if(FLEXSIM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  # each test links the lowest library it tests
  foreach(name_lib kernels:flexsim_dynamics cos_sin:flexsim_dynamics forward_dynamics:flexsim_dynamics
                   physics:flexsim_simulation modes:flexsim_simulation
                   control:flexsim_simulation integrator:flexsim_simulation run:flexsim_scene scene:flexsim_scene
                   shaping:flexsim_scene
                   cli:flexsim_scene lifecycle:flexsim_scene validity:flexsim_scene geometry:flexsim_scene
                   stiffness:flexsim_scene stiffening:flexsim_scene run_summary:flexsim_scene
                   spatial_dynamics:flexsim_dynamics spatial_model:flexsim_dynamics
                   spatial_orbit:flexsim_dynamics spatial_plant:flexsim_simulation
                   spatial_kernels:flexsim_generated spatial_tele_kernels:flexsim_generated
                   spatial_reference:flexsim_dynamics spatial_platform_reference:flexsim_dynamics
                   spatial_tele_reference:flexsim_scene spatial_platform_dynamics:flexsim_simulation
                   spatial_tele_dynamics:flexsim_scene spatial_paper_runs:flexsim_scene
                   spatial_runs:flexsim_scene spatial_control:flexsim_scene control_loop:flexsim_scene
                   vibration:flexsim_scene spatial_platform_output:flexsim_scene
                   control_model:flexsim_scene spatial_vibration:flexsim_scene spatial_validity:flexsim_scene)
    string(REPLACE ":" ";" name_lib ${name_lib})
    list(GET name_lib 0 name)
    list(GET name_lib 1 lib)
    add_executable(${name}_test tests/${name}_test.cpp)
    target_link_libraries(${name}_test PRIVATE ${lib} GTest::gtest GTest::gtest_main)
    target_include_directories(${name}_test PRIVATE tests)
    gtest_discover_tests(${name}_test DISCOVERY_TIMEOUT 120)
  endforeach()
  # scene_test reads yaml-cpp itself (damaged-text robustness)
  target_link_libraries(scene_test PRIVATE yaml-cpp)
  target_compile_definitions(scene_test PRIVATE FLEXSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_compile_definitions(run_test PRIVATE FLEXSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_compile_definitions(shaping_test PRIVATE FLEXSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_compile_definitions(spatial_control_test PRIVATE FLEXSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_compile_definitions(spatial_tele_dynamics_test PRIVATE FLEXSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_compile_definitions(spatial_paper_runs_test PRIVATE FLEXSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_compile_definitions(spatial_tele_reference_test PRIVATE FLEXSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_compile_definitions(control_loop_test PRIVATE FLEXSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_compile_definitions(vibration_test PRIVATE FLEXSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_compile_definitions(control_model_test PRIVATE FLEXSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_compile_definitions(spatial_vibration_test PRIVATE FLEXSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_compile_definitions(geometry_test PRIVATE FLEXSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_compile_definitions(validity_test PRIVATE FLEXSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_compile_definitions(spatial_validity_test PRIVATE FLEXSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_compile_definitions(stiffness_test PRIVATE FLEXSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_compile_definitions(stiffening_test PRIVATE FLEXSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_compile_definitions(run_summary_test PRIVATE FLEXSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_compile_definitions(cli_test PRIVATE FLEXSIM_BINARY="$<TARGET_FILE:flexsim>"
                                             FLEXSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_dependencies(cli_test flexsim)
  target_compile_definitions(spatial_runs_test PRIVATE FLEXSIM_BINARY="$<TARGET_FILE:flexsim>"
                                                      FLEXSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_dependencies(spatial_runs_test flexsim)
  target_compile_definitions(spatial_platform_output_test PRIVATE FLEXSIM_BINARY="$<TARGET_FILE:flexsim>")
  add_dependencies(spatial_platform_output_test flexsim)
  target_compile_definitions(lifecycle_test PRIVATE FLEXSIM_BINARY="$<TARGET_FILE:flexsim>"
                                                   FLEXSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_dependencies(lifecycle_test flexsim)
  # kernels built on demand: one shape set beyond the catalogue built into a fresh cache, checked
  # by kernels_test.cpp's code as the catalogue's are, and the cache's mechanics (one ctest test:
  # its cases are known only once the shape set is built)
  add_executable(kernels_ondemand_test tests/kernel_provider_test.cpp tests/kernels_test.cpp)
  target_link_libraries(kernels_ondemand_test PRIVATE flexsim_dynamics GTest::gtest)
  target_include_directories(kernels_ondemand_test PRIVATE tests)
  target_compile_definitions(kernels_ondemand_test PRIVATE FLEXSIM_ONDEMAND_SET="unit_s6_r0_fixed")
  add_test(NAME kernels_ondemand COMMAND kernels_ondemand_test)
  set_tests_properties(kernels_ondemand PROPERTIES TIMEOUT 600)
  add_test(NAME layers COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/layers.py ${CMAKE_SOURCE_DIR})
  if(FLEXSIM_BUILD_PYTHON)
    # the Python module's suite (tests/python) and the example scripts (examples/), against the
    # module in build/python and this build's flexsim executable
    add_test(NAME python_pytest
             COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_SOURCE_DIR}/tests/python
             WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
    set_tests_properties(python_pytest PROPERTIES ENVIRONMENT
      "PYTHONPATH=${CMAKE_BINARY_DIR}/python;FLEXSIM_BINARY=$<TARGET_FILE:flexsim>;FLEXSIM_SOURCE_DIR=${CMAKE_SOURCE_DIR};MPLBACKEND=Agg")
    # sweeps on real Dask processes (tests/sweep: LocalCluster, dask scheduler/worker on 127.0.0.1)
    add_test(NAME sweep_pytest
             COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_SOURCE_DIR}/tests/sweep
             WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
    set_tests_properties(sweep_pytest PROPERTIES TIMEOUT 400 ENVIRONMENT
      "PYTHONPATH=${CMAKE_BINARY_DIR}/python;FLEXSIM_BINARY=$<TARGET_FILE:flexsim>;FLEXSIM_SOURCE_DIR=${CMAKE_SOURCE_DIR};MPLBACKEND=Agg")
  endif()
  # flexsim view in a real browser: Debian's chromium, headless, over the DevTools protocol on a pipe.
  # Their timeouts are three times longer under the sanitizers, whose flexsim runs (arm_100's among
  # them) are 4-6 times slower: viewer3d_browser took 332 s of its 400 there on a loaded machine.
  set(_flexsim_slow 1)
  if(FLEXSIM_SANITIZE)
    set(_flexsim_slow 3)
  endif()
  add_test(NAME viewer_browser
           COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/viewer_test.py $<TARGET_FILE:flexsim> ${CMAKE_SOURCE_DIR})
  math(EXPR _flexsim_timeout "300 * ${_flexsim_slow}")
  set_tests_properties(viewer_browser PROPERTIES TIMEOUT ${_flexsim_timeout})
  # a spatial run's 3D page (WebGL through SwiftShader), the same way
  add_test(NAME viewer3d_browser
           COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/viewer3d_test.py $<TARGET_FILE:flexsim> ${CMAKE_SOURCE_DIR})
  math(EXPR _flexsim_timeout "400 * ${_flexsim_slow}")
  set_tests_properties(viewer3d_browser PROPERTIES TIMEOUT ${_flexsim_timeout})
  add_test(NAME plot_pytest COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider tests/test_plot.py
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(plot_pytest PROPERTIES ENVIRONMENT FLEXSIM_BINARY=$<TARGET_FILE:flexsim>)   # real runs
  # the short stress scenes under an implicit and an explicit method (make stress runs them all)
  add_test(NAME stress_quick
           COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/stress.py --build ${CMAKE_BINARY_DIR}
                   --out ${CMAKE_BINARY_DIR}/stress_quick --quick --methods bdf,dopri5 --timeout 120
                   --only joint_1e8,four_modes,length_min,length_max,heavy_payload,folded_arm,slew_30s,fast_slew_3s)
  set_tests_properties(stress_quick PROPERTIES DEPENDS cli_test)
  find_program(FLEXSIM_PYTHON /usr/bin/python3)
  # freshness of generated/: the hashes of catalogue.json in seconds; the full regeneration
  # (minutes, label `full`: `ctest -L full`, CI) is left out of `make test`
  add_test(NAME codegen_fresh
           COMMAND ${FLEXSIM_PYTHON} ${CMAKE_SOURCE_DIR}/tests/codegen_fresh.py ${CMAKE_SOURCE_DIR})
  add_test(NAME codegen_full
           COMMAND ${FLEXSIM_PYTHON} ${CMAKE_SOURCE_DIR}/tests/codegen_fresh.py ${CMAKE_SOURCE_DIR} --full)
  set_tests_properties(codegen_full PROPERTIES LABELS full)
endif()

# ---- benchmarks -------------------------------------------------------------------------------
if(FLEXSIM_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_executable(flexsim_bench_rhs bench/rhs_bench.cpp bench/chains.cpp)
  target_link_libraries(flexsim_bench_rhs PRIVATE flexsim_simulation benchmark::benchmark)
  add_executable(flexsim_bench_phases bench/phases.cpp bench/chains.cpp)
  target_link_libraries(flexsim_bench_phases PRIVATE flexsim_simulation)
  target_compile_options(flexsim_bench_phases PRIVATE -Wall -Wextra)
  # an on-demand kernel against the committed one of the same shape set (issue 28: no slower a call)
  add_executable(flexsim_bench_kernel_call bench/kernel_call_bench.cpp)
  target_link_libraries(flexsim_bench_kernel_call PRIVATE flexsim_dynamics)
  target_compile_options(flexsim_bench_kernel_call PRIVATE -Wall -Wextra)
  add_executable(flexsim_bench_accel bench/accel_bench.cpp)
  target_link_libraries(flexsim_bench_accel PRIVATE flexsim_scene)
  target_compile_options(flexsim_bench_accel PRIVATE -Wall -Wextra)
  # the spatial flexible units against the planar ones, one run (issue 25's 2.5 times)
  add_executable(flexsim_bench_spatial_flexible bench/spatial_flexible_bench.cpp)
  target_link_libraries(flexsim_bench_spatial_flexible PRIVATE flexsim_dynamics)
  target_compile_options(flexsim_bench_spatial_flexible PRIVATE -Wall -Wextra)
endif()

# ---- peers: flexsim against MuJoCo 2.2, Simbody 3.7 and DART 6.12 (bench/peers_bench.cpp, the
# planar chain; bench/peers_spatial_bench.cpp, the spatial one) ---------------------------------
option(FLEXSIM_BUILD_PEERS "MuJoCo/Simbody/DART comparison benchmarks" OFF)
# the benchmarks need the peers; the test suite takes them where they are installed, except in the
# sanitizer build, whose -fno-sanitize-recover would judge the peers' inline header code and
# their uninstrumented libraries (flexsim's spatial recursion is spatial_dynamics_test's there)
if(FLEXSIM_BUILD_PEERS)
  set(_flexsim_peers_find REQUIRED)
else()
  set(_flexsim_peers_find QUIET)
endif()
if(FLEXSIM_BUILD_PEERS OR (FLEXSIM_BUILD_TESTS AND NOT FLEXSIM_SANITIZE))
  find_package(mujoco ${_flexsim_peers_find})
  find_package(Simbody ${_flexsim_peers_find})
  find_package(DART 6.12 CONFIG ${_flexsim_peers_find} COMPONENTS dart)
endif()
if(mujoco_FOUND AND Simbody_FOUND AND DART_FOUND)
  # Debian's libmujoco-dev 2.2.2 exports /usr/include/libqhull_r/ without depending on
  # libqhull-dev; MuJoCo's public headers do not need it, so drop include paths that do not exist.
  get_target_property(_flexsim_mj_inc mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
  set(_flexsim_mj_inc_ok)
  foreach(_dir IN LISTS _flexsim_mj_inc)
    if(EXISTS "${_dir}")
      list(APPEND _flexsim_mj_inc_ok "${_dir}")
    endif()
  endforeach()
  set_target_properties(mujoco::mujoco PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_flexsim_mj_inc_ok}")
  # the chains in the peers' engines and in flexsim, one file an engine (bench/spatial_chain.hpp)
  add_library(flexsim_peer_chains STATIC bench/mjcf.cpp bench/chains.cpp bench/spatial_chain.cpp
                                         bench/spatial_flexsim.cpp bench/spatial_mujoco.cpp
                                         bench/spatial_simbody.cpp bench/spatial_dart.cpp)
  target_link_libraries(flexsim_peer_chains PUBLIC flexsim_dynamics mujoco::mujoco PRIVATE ${Simbody_LIBRARIES} dart)
  target_include_directories(flexsim_peer_chains PUBLIC bench)
  target_compile_options(flexsim_peer_chains PRIVATE -Wall -Wextra)
  # Debian builds Simbody without NDEBUG, and the layout of SimTK::CacheEntryInfo (inline in
  # StateImpl.h) depends on it: a client compiled with -DNDEBUG corrupts the State.  So the files
  # that include Simbody.h are compiled with NDEBUG undefined (flexsim's own code is in
  # flexsim_dynamics, unaffected).
  set_source_files_properties(bench/spatial_simbody.cpp PROPERTIES COMPILE_OPTIONS -UNDEBUG)
endif()
# the benchmark's spatial chain in flexsim against its dense solve and the peers (issue 25)
if(FLEXSIM_BUILD_TESTS AND TARGET flexsim_peer_chains)
  add_executable(peers_spatial_test tests/peers_spatial_test.cpp)
  target_link_libraries(peers_spatial_test PRIVATE flexsim_peer_chains GTest::gtest GTest::gtest_main)
  target_compile_options(peers_spatial_test PRIVATE -Wall -Wextra)
  gtest_discover_tests(peers_spatial_test DISCOVERY_TIMEOUT 120)
endif()
if(FLEXSIM_BUILD_PEERS)
  add_executable(flexsim_bench_peers bench/peers_bench.cpp)
  target_link_libraries(flexsim_bench_peers PRIVATE flexsim_peer_chains ${Simbody_LIBRARIES})
  target_compile_options(flexsim_bench_peers PRIVATE -UNDEBUG -Wall -Wextra)
  add_executable(flexsim_bench_peers_spatial bench/peers_spatial_bench.cpp)
  target_link_libraries(flexsim_bench_peers_spatial PRIVATE flexsim_peer_chains)
  target_compile_options(flexsim_bench_peers_spatial PRIVATE -Wall -Wextra)
endif()

# ---- fuzzing: libFuzzer on the scene parser (make fuzz) ---------------------------------------
option(FLEXSIM_BUILD_FUZZ "Build the libFuzzer target of the scene parser (needs clang)" OFF)
if(FLEXSIM_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "FLEXSIM_BUILD_FUZZ needs clang: configure with CXX=clang++")
  endif()
  # Coverage feedback and sanitizers in the runtime libraries (the parser and Model::build), and their
  # runtime libraries in whatever links it; the generated kernels stay uninstrumented.
  foreach(lib flexsim_dynamics flexsim_io flexsim_plant flexsim_integration flexsim_analysis flexsim_run flexsim_scene)
    target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link,address,undefined
                           -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
    target_compile_definitions(${lib} PRIVATE FLEXSIM_UNROLL=)
    target_link_options(${lib} INTERFACE -fsanitize=address,undefined)
  endforeach()
  add_executable(scene_fuzz fuzz/scene_fuzz.cpp)
  target_link_libraries(scene_fuzz PRIVATE flexsim_scene)
  target_compile_options(scene_fuzz PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
                         -fno-omit-frame-pointer -Wall -Wextra)
  target_link_options(scene_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
endif()

# ---- installed like a library: the install tree and its CMake package (cmake/install.cmake);
# the Debian package (cmake/package.cmake, make deb); docs/install.md ---------------------------
include(cmake/install.cmake)
include(cmake/package.cmake)
