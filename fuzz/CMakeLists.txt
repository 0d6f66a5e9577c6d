# The libFuzzer build of the scenario reader: clang only, separate from the main build
# (bash scripts/fuzz.sh configures it in build-fuzz/). The reader's sources are compiled
# here with the fuzzer's coverage instrumentation and the address, undefined-behaviour
# and leak sanitizers.
cmake_minimum_required(VERSION 3.22)
project(claydem_fuzz LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzz target needs clang++ (libFuzzer): cmake -DCMAKE_CXX_COMPILER=clang++")
endif()
find_package(tomlplusplus REQUIRED)
find_package(OpenMP REQUIRED)  # the neighbour finder (overlap check) calls omp_*
set(SRC ${CMAKE_CURRENT_SOURCE_DIR}/../src)
add_executable(scenario_reader_fuzz
  scenario_reader_fuzz.cpp
  ${SRC}/claydem/io/scenario_reader.cpp
  ${SRC}/claydem/io/cover_reader.cpp
  ${SRC}/claydem/io/scenario_checks.cpp
  ${SRC}/claydem/io/calibration_reader.cpp
  ${SRC}/claydem/io/keys.cpp
  ${SRC}/claydem/io/reference_curve.cpp
  ${SRC}/claydem/scenario/summary_keys.cpp
  ${SRC}/claydem/scenario/cover_build.cpp
  ${SRC}/claydem/contact/neighbours.cpp
  ${SRC}/claydem/generate/lattice.cpp
  ${SRC}/claydem/core/particles.cpp
  ${SRC}/claydem/core/clusters.cpp)
target_include_directories(scenario_reader_fuzz PRIVATE ${SRC})
target_compile_options(scenario_reader_fuzz PRIVATE -g -O1 -fno-omit-frame-pointer
  -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
target_link_options(scenario_reader_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(scenario_reader_fuzz PRIVATE tomlplusplus::tomlplusplus OpenMP::OpenMP_CXX)
