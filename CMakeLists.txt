cmake_minimum_required(VERSION 3.16)
project(navbench VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(NAVBENCH_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
option(NAVBENCH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(NAVBENCH_BUILD_TESTS "Build the GoogleTest unit tests" ON)
option(NAVBENCH_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(NAVBENCH_BUILD_PLANNER "Build the planner (needs OMPL)" ON)
option(NAVBENCH_FUZZ "Build the libFuzzer decoder targets in test/fuzz (needs clang)" OFF)
option(NAVBENCH_BUILD_SSL "Build the SSL protocol gateway (needs protobuf and zlib)" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(NavbenchWarnings)
if(NAVBENCH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "NAVBENCH_FUZZ needs clang (libFuzzer); configure with "
                        "-DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang, "
                        "or run ./navbench fuzz-decoders")
  endif()
  # The whole tree gets coverage and sanitizer instrumentation, so the node code a fuzz
  # target calls is traced and checked as well; only the fuzz targets link libFuzzer.
  add_compile_options(-fsanitize=address,undefined,fuzzer-no-link -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# LCM comes from the PyPI wheel in .venv (see docs/architecture.md); ./navbench build
# passes its site-packages as CMAKE_PREFIX_PATH.
find_package(lcm 1.5.3 REQUIRED CONFIG)
include(${LCM_USE_FILE})
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)

if(NAVBENCH_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(NAVBENCH_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# Every executable lands in build/bin so scripts find them in one place.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

add_subdirectory(lcmtypes)
add_subdirectory(common)
add_subdirectory(simulator)
add_subdirectory(recorder)
# The coach is a process of its own: it includes nothing from the planner and needs no OMPL.
add_subdirectory(coach)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/planner/CMakeLists.txt AND NAVBENCH_BUILD_PLANNER)
  add_subdirectory(planner)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/referee/CMakeLists.txt)
  add_subdirectory(referee)
endif()
if(NAVBENCH_BUILD_SSL)
  add_subdirectory(ssl)
endif()
add_subdirectory(test)
if(NAVBENCH_FUZZ)
  add_subdirectory(test/fuzz)
endif()
