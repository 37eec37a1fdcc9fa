cmake_minimum_required(VERSION 3.25)
project(scole_lab VERSION 0.1.0 LANGUAGES CXX)

# SCOLE Lab: maneuver and vibration control of the laboratory SCOLE (see README.md).
# One library per folder; the dependency direction is engine <- api <- db <- server.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SCOLE_BUILD_TESTS "Build the GoogleTest suites" ON)
option(SCOLE_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(SCOLE_BUILD_FUZZ "Build the libFuzzer targets (clang++ only: cmake --preset fuzz)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic)

find_package(Eigen3 3.4 REQUIRED CONFIG)
find_package(SUNDIALS 6.4 REQUIRED CONFIG)
find_package(nlohmann_json 3.11 REQUIRED CONFIG)
find_package(SQLite3 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
# Debian's cpp-httplib is a compiled library: its pkg-config Cflags carry the
# OPENSSL/ZLIB/BROTLI defines that must match the .so (engineering-notes.md).
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
# MATLAB v5 .mat files of state-space results (server/mat_file.*): Debian's libmatio-dev.
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
find_package(CLI11 CONFIG REQUIRED)
find_package(spdlog CONFIG REQUIRED)

set(SCOLE_VERSION ${PROJECT_VERSION})
set(SCOLE_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})

add_subdirectory(engine)
add_subdirectory(api)
add_subdirectory(db)
add_subdirectory(server)

if(SCOLE_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SCOLE_BUILD_FUZZ AND NOT SCOLE_BUILD_TESTS)  # else tests/ adds tests/fuzz
  add_subdirectory(tests/fuzz)
endif()
if(SCOLE_BUILD_BENCH)
  find_package(benchmark CONFIG)
  if(benchmark_FOUND AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
    add_subdirectory(bench)
  endif()
endif()
