# libFuzzer targets (doc/testing.md "Fuzzing"), built inside the Clang
# sanitizer build (TOUCHLINE_FUZZ). Every *_fuzz.cc registers one target named
# after its file; all are linked into touchline_fuzz (one link of the
# instrumented libraries, not one per target).
file(GLOB TOUCHLINE_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cc)
add_executable(touchline_fuzz fuzz_main.cc ${TOUCHLINE_FUZZ_SOURCES})
target_include_directories(touchline_fuzz PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(touchline_fuzz PRIVATE ${TOUCHLINE_ALL_LIBS})
touchline_apply_common_settings(touchline_fuzz)
target_compile_options(touchline_fuzz PRIVATE -fsanitize=fuzzer)
target_link_options(touchline_fuzz PRIVATE -fsanitize=fuzzer)

# CI: each target tries TOUCHLINE_FUZZ_RUNS inputs with a fixed seed, from
# the seed corpus that scripts/make_fuzz_seeds.sh builds from ../shared/data
# (fixture fuzz.seeds) plus the regression inputs in fuzz/regressions/NAME/,
# every one of which runs first. A crash fails the test and leaves the input
# in build-asan-clang/fuzz/NAME/.
set(TOUCHLINE_FUZZ_RUNS 1000 CACHE STRING "Inputs each fuzz target tries in ctest (label fuzz): a count, not a time, so that every run tries the same inputs")
if(TOUCHLINE_BUILD_TESTS)
  set(seed_dir ${PROJECT_BINARY_DIR}/fuzz/seeds)
  add_test(NAME fuzz.seeds COMMAND ${PROJECT_SOURCE_DIR}/scripts/make_fuzz_seeds.sh ${seed_dir})
  set_tests_properties(fuzz.seeds PROPERTIES LABELS fuzz FIXTURES_SETUP fuzz_seeds)
  foreach(src IN LISTS TOUCHLINE_FUZZ_SOURCES)
    get_filename_component(stem ${src} NAME_WE)
    string(REGEX REPLACE "_fuzz$" "" name ${stem})
    add_test(NAME fuzz.${name}
      COMMAND ${PROJECT_SOURCE_DIR}/scripts/fuzz.sh --binary $<TARGET_FILE:touchline_fuzz>
              --seeds ${seed_dir} --work ${PROJECT_BINARY_DIR}/fuzz --runs ${TOUCHLINE_FUZZ_RUNS}
              ${name})
    set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz FIXTURES_REQUIRED fuzz_seeds TIMEOUT 120)
  endforeach()
endif()
