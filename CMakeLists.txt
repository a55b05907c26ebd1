cmake_minimum_required(VERSION 3.22)
project(dfg VERSION 0.1.0 LANGUAGES C CXX)

# One build for the framework, the `dfg` command, every node plugin, tests and benchmarks.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(DFG_BUILD_TESTS "Build the unit and integration tests" ON)
option(DFG_BUILD_BENCHMARKS "Build the Google Benchmark suite (test/bench, nodes/*/bench)" ON)
option(DFG_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(DFG_TSAN "Build with ThreadSanitizer (exclusive with DFG_SANITIZE and DFG_FUZZ)" OFF)
option(DFG_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; everything under ASan + UBSan)" OFF)
option(DFG_NATIVE "Tune for this machine's CPU (-march=native); off for portable builds" OFF)

include(GNUInstallDirs)
include(cmake/dfg_warnings.cmake)

if(DFG_TSAN AND (DFG_SANITIZE OR DFG_FUZZ))
  message(FATAL_ERROR "DFG_TSAN cannot be combined with DFG_SANITIZE or DFG_FUZZ (ThreadSanitizer "
                      "and AddressSanitizer exclude each other): use separate build folders")
endif()
if(DFG_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "DFG_FUZZ needs clang (libFuzzer): CC=clang CXX=clang++ cmake ... -DDFG_FUZZ=ON")
  endif()
  # Every library is instrumented for coverage (fuzzer-no-link); only the fuzz/ executables link
  # libFuzzer's main (-fsanitize=fuzzer, in fuzz/CMakeLists.txt).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
elseif(DFG_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(DFG_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
if(DFG_NATIVE)
  add_compile_options(-march=native)
else()
  # Debian 12's baseline is x86-64; AVX2+FMA is on every machine this project targets and makes
  # the Eigen matcher ~2.5x faster (docs/platform.md). Guarded so other architectures still build.
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag("-mavx2 -mfma" DFG_HAVE_AVX2)
  if(DFG_HAVE_AVX2 AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
    add_compile_options(-mavx2 -mfma)
  endif()
endif()

find_package(Threads REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 QUIET)

# Plugins land in one folder of the build tree so that the `dfg` command finds them
# without any environment set.
set(DFG_PLUGIN_BUILD_DIR "${CMAKE_BINARY_DIR}/plugins")
set(DFG_PLUGIN_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/dfg/plugins")
file(MAKE_DIRECTORY "${DFG_PLUGIN_BUILD_DIR}")

if(DFG_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
endif()
if(DFG_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

include(cmake/dfg_node.cmake)
include(cmake/dfg_layers.cmake)

add_subdirectory(framework)
add_subdirectory(libs)  # shared code: drivers, simulator, datasets (libs/README.md)
add_subdirectory(nodes)
add_subdirectory(tools)
if(DFG_BUILD_TESTS)
  add_subdirectory(test)
endif()
if(DFG_FUZZ)
  add_subdirectory(fuzz)
endif()

include(cmake/dfg_install.cmake)
# framework <- libs <- nodes: stops the configuration when a target breaks the layers.
dfg_check_layers()
