# Helper functions shared by every module. Each module is one library
# (touchline_<name>, alias touchline::<name>) with its tests beside it.

# Where the real data and models live by default: ../shared beside the
# project root. Overridable at run time by TOUCHLINE_DATA_DIR / TOUCHLINE_MODEL_DIR.
get_filename_component(TOUCHLINE_DEFAULT_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" ABSOLUTE)

# Precompiled headers (TOUCHLINE_PCH, doc/testing.md "Build time"): the
# system headers most translation units include (the standard library, fmt,
# nlohmann, OpenCV core/imgproc; GoogleTest for tests), whose parsing is
# most of the compile time of a typical file. Two headers are compiled once
# per tree, one for libraries and programs and one for tests, by two small
# host targets with the same flags; every other target reuses them
# (REUSE_FROM). Only system headers are in them, so a change to Touchline's
# own headers never rebuilds a precompiled header.
set(TOUCHLINE_PCH_HEADERS
  <algorithm> <array> <chrono> <cmath> <cstdint> <expected> <filesystem> <fstream> <functional>
  <map> <memory> <mutex> <optional> <random> <set> <string> <string_view> <thread> <vector>
  <fmt/format.h> <nlohmann/json.hpp> <opencv2/core.hpp> <opencv2/imgproc.hpp>)
set(TOUCHLINE_PCH_TEST_HEADERS ${TOUCHLINE_PCH_HEADERS} <gtest/gtest.h> <gmock/gmock.h>)

# Flags every Touchline target (and the precompiled-header hosts) compiles with.
function(touchline_apply_flags target)
  target_compile_features(${target} PUBLIC cxx_std_23)
  set_target_properties(${target} PROPERTIES CXX_EXTENSIONS OFF)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wno-unused-parameter)
  if(TOUCHLINE_SANITIZE)
    target_compile_options(${target} PUBLIC -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
    target_link_options(${target} PUBLIC -fsanitize=address,undefined)
  endif()
  if(TOUCHLINE_FUZZ)
    # Coverage instrumentation for libFuzzer in every library, so that the
    # fuzz targets (fuzz/) reuse the sanitizer build's objects; programs that
    # are not fuzz targets get the no-op callbacks of the sanitizer runtime.
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
  endif()
endfunction()

# The two precompiled-header hosts (called once, before the modules).
function(touchline_add_pch_hosts)
  if(NOT TOUCHLINE_PCH)
    return()
  endif()
  set(host_source ${PROJECT_SOURCE_DIR}/cmake/pch_host.cc)
  add_library(touchline_pch_lib STATIC ${host_source})
  target_link_libraries(touchline_pch_lib PRIVATE fmt::fmt nlohmann_json::nlohmann_json opencv_core opencv_imgproc)
  touchline_apply_flags(touchline_pch_lib)
  target_precompile_headers(touchline_pch_lib PRIVATE ${TOUCHLINE_PCH_HEADERS})
  if(TOUCHLINE_BUILD_TESTS)
    add_library(touchline_pch_test STATIC ${host_source})
    target_link_libraries(touchline_pch_test PRIVATE fmt::fmt nlohmann_json::nlohmann_json opencv_core opencv_imgproc
                          GTest::gtest GTest::gmock)
    touchline_apply_flags(touchline_pch_test)
    target_precompile_headers(touchline_pch_test PRIVATE ${TOUCHLINE_PCH_TEST_HEADERS})
  endif()
endfunction()

function(touchline_apply_common_settings target)
  touchline_apply_flags(${target})
  if(TOUCHLINE_PCH)
    # The headers' include folders, for a compiler that finds the
    # precompiled header unusable and reads the headers themselves.
    target_include_directories(${target} SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
    if(target STREQUAL "touchline_fuzz")
      # -fsanitize=fuzzer differs from the hosts' flags: its own header.
      target_precompile_headers(${target} PRIVATE ${TOUCHLINE_PCH_HEADERS})
    elseif(target MATCHES "_test$" OR target STREQUAL "touchline_testing_main")
      target_precompile_headers(${target} REUSE_FROM touchline_pch_test)
    else()
      target_precompile_headers(${target} REUSE_FROM touchline_pch_lib)
    endif()
  endif()
endfunction()

# touchline_add_library(NAME track SOURCES a.cc b.cc DEPS touchline::math ... PRIVATE_DEPS ...)
function(touchline_add_library)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  set(target touchline_${ARG_NAME})
  add_library(${target} STATIC ${ARG_SOURCES})
  add_library(touchline::${ARG_NAME} ALIAS ${target})
  target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${target} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  touchline_apply_common_settings(${target})
endfunction()

# touchline_add_test(NAME track SOURCES a_test.cc ... DEPS touchline::track)
# One test binary per module, linked with the shared test main; each
# GoogleTest case becomes one CTest test (discovered when ctest runs).
function(touchline_add_test)
  if(NOT TOUCHLINE_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;DEPS" ${ARGN})
  set(target touchline_${ARG_NAME}_test)
  add_executable(${target} ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE ${ARG_DEPS} touchline::testing_main)
  touchline_apply_common_settings(${target})
  gtest_discover_tests(${target}
    DISCOVERY_MODE PRE_TEST
    DISCOVERY_TIMEOUT 60
    WORKING_DIRECTORY ${PROJECT_BINARY_DIR}
    PROPERTIES LABELS ${ARG_NAME}
    ENVIRONMENT "TOUCHLINE_BINARY_DIR=${PROJECT_BINARY_DIR}")
endfunction()

# touchline_add_executable(NAME touchline SOURCES ... DEPS ...)
function(touchline_add_executable)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;DEPS" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_DEPS})
  touchline_apply_common_settings(${ARG_NAME})
endfunction()

# touchline_add_module(NAME metrics MODULES util math track ... EXTERNAL ${OpenCV_LIBS})
# Builds module NAME from every *.cc in its folder (and internal/) that is not
# a *_test.cc, and its test binary from every *_test.cc, so several people can
# add files to one module without editing its CMakeLists.txt. MODULES lists
# lower modules by short name; those not (yet) present are skipped. A module
# with no sources yet becomes an INTERFACE library.
function(touchline_add_module)
  cmake_parse_arguments(ARG "" "NAME" "MODULES;EXTERNAL" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc ${CMAKE_CURRENT_SOURCE_DIR}/internal/*.cc)
  file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc ${CMAKE_CURRENT_SOURCE_DIR}/internal/*_test.cc)
  if(tests)
    list(REMOVE_ITEM srcs ${tests})
  endif()
  set(deps "")
  foreach(m IN LISTS ARG_MODULES)
    if(TARGET touchline_${m})
      list(APPEND deps touchline::${m})
    endif()
  endforeach()
  set(target touchline_${ARG_NAME})
  if(srcs)
    touchline_add_library(NAME ${ARG_NAME} SOURCES ${srcs} DEPS ${deps} ${ARG_EXTERNAL})
  else()
    add_library(${target} INTERFACE)
    add_library(touchline::${ARG_NAME} ALIAS ${target})
    target_include_directories(${target} INTERFACE ${PROJECT_SOURCE_DIR}/src)
    target_link_libraries(${target} INTERFACE ${deps} ${ARG_EXTERNAL})
    target_compile_features(${target} INTERFACE cxx_std_23)
  endif()
  if(tests)
    touchline_add_test(NAME ${ARG_NAME} SOURCES ${tests} DEPS touchline::${ARG_NAME})
  endif()
endfunction()
