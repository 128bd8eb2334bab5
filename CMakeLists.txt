cmake_minimum_required(VERSION 3.25)
project(touchline VERSION 0.1.0 LANGUAGES CXX)

# Options for optional heavy parts (STYLE: TOUCHLINE_<PART>_ENABLED). Pose
# has no option: it needs nothing beyond OpenCV DNN, which detection needs
# anyway, and an option would only scatter #ifdefs through render, pipeline,
# server and exe; `analyze --pose` is what keeps its cost optional.
option(TOUCHLINE_SERVER_ENABLED "Build the HTTP server and web UI host" ON)
option(TOUCHLINE_BUILD_TESTS "Build unit tests" ON)
option(TOUCHLINE_BUILD_BENCH "Build benchmarks" ON)
option(TOUCHLINE_SANITIZE "Build with -fsanitize=address,undefined" OFF)
# libFuzzer targets (fuzz/, doc/testing.md): need Clang and the sanitizer build.
option(TOUCHLINE_FUZZ "Build the libFuzzer targets in fuzz/ (Clang, with TOUCHLINE_SANITIZE)" OFF)
# Precompiled system headers (cmake/TouchlineHelpers.cmake); scripts/build.sh
# turns them on in the trees it configures (doc/testing.md "Build time").
option(TOUCHLINE_PCH "Precompile the common system headers" OFF)

if(TOUCHLINE_FUZZ AND NOT (TOUCHLINE_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang"))
  message(FATAL_ERROR "TOUCHLINE_FUZZ needs TOUCHLINE_SANITIZE=ON and Clang (scripts/build.sh --sanitize-clang)")
endif()
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  # libstdc++ 12 offers <expected> (Result<T>, util/status.h) only when
  # __cpp_concepts >= 202002L, for conditionally trivial special members
  # (P0848). Clang 16 implements P0848 but still reports 201907L; Clang 14
  # does not implement it and cannot build Touchline (doc/testing.md).
  if(CMAKE_CXX_COMPILER_VERSION VERSION_LESS 16)
    message(FATAL_ERROR "Clang ${CMAKE_CXX_COMPILER_VERSION} cannot compile libstdc++'s std::expected; use clang++-16")
  endif()
  add_compile_options(-Wno-macro-redefined -D__cpp_concepts=202002L)
endif()

if(CMAKE_SOURCE_DIR STREQUAL CMAKE_BINARY_DIR)
  message(FATAL_ERROR "In-source builds are not allowed; use cmake -B build")
endif()

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(TouchlineHelpers)

find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d dnn video features2d ml)
find_package(nlohmann_json 3 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(Threads REQUIRED)
find_package(fmt REQUIRED)
find_package(pugixml REQUIRED)

if(TOUCHLINE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

touchline_add_pch_hosts()
add_subdirectory(src/touchline)

if(TOUCHLINE_FUZZ)
  add_subdirectory(fuzz)
endif()

if(TOUCHLINE_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()
