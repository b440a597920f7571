cmake_minimum_required(VERSION 3.20)
project(flexsim VERSION 0.1 LANGUAGES CXX)

option(FLEXSIM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(FLEXSIM_BUILD_BENCH "Build the Google Benchmark drivers" ON)
option(FLEXSIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS REQUIRED)

if(FLEXSIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# ---- generated kernels: their own library, never edited by hand ----------------------------
include(generated/sources.cmake)
add_library(flexsim_generated STATIC ${FLEXSIM_GENERATED_SOURCES})
target_include_directories(flexsim_generated PUBLIC generated/include)
# Straight-line arithmetic: -O1 keeps the build short at no measurable cost in these kernels.
target_compile_options(flexsim_generated PRIVATE -O2 -Wall -Wno-unused-variable)

# ---- runtime ----------------------------------------------------------------------------------
add_library(flexsim_runtime STATIC
  runtime/model.cpp
  runtime/kinematics.cpp
  runtime/forward_dynamics.cpp
  runtime/dense_dynamics.cpp
  runtime/energy.cpp
  runtime/simulation.cpp
  runtime/modes.cpp
)
target_include_directories(flexsim_runtime PUBLIC runtime)
target_link_libraries(flexsim_runtime PUBLIC flexsim_generated Eigen3::Eigen SUNDIALS::cvode SUNDIALS::arkode
                      SUNDIALS::nvecserial SUNDIALS::sunlinsoldense SUNDIALS::sunlinsolspgmr SUNDIALS::sunmatrixdense)
target_compile_options(flexsim_runtime PRIVATE -Wall -Wextra)

# ---- tests ------------------------------------------------------------------------------------
if(FLEXSIM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  foreach(name kernels forward_dynamics physics)
    add_executable(${name}_test tests/${name}_test.cpp)
    target_link_libraries(${name}_test PRIVATE flexsim_runtime GTest::gtest GTest::gtest_main)
    target_include_directories(${name}_test PRIVATE tests)
    gtest_discover_tests(${name}_test DISCOVERY_TIMEOUT 120)
  endforeach()
  find_program(FLEXSIM_PYTHON /usr/bin/python3)
  add_test(NAME codegen_fresh
           COMMAND ${FLEXSIM_PYTHON} ${CMAKE_SOURCE_DIR}/tests/codegen_fresh.py ${CMAKE_SOURCE_DIR})
endif()

# ---- benchmarks -------------------------------------------------------------------------------
if(FLEXSIM_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_executable(flexsim_bench_rhs bench/rhs_bench.cpp bench/chains.cpp)
  target_link_libraries(flexsim_bench_rhs PRIVATE flexsim_runtime benchmark::benchmark)
endif()
