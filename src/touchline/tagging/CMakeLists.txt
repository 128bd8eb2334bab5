# libpq (Debian libpq-dev) is the PostgreSQL client of the PostgreSQL tag
# store backend (doc/database.md says why libpq and not libpqxx).
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBPQ REQUIRED IMPORTED_TARGET libpq)
touchline_add_module(NAME tagging MODULES util math geometry detect track events EXTERNAL SQLite::SQLite3 pugixml::pugixml PkgConfig::LIBPQ)

# The tag store suite on both backends (suite/): ONE CTest test running all
# its cases in one process, so that the PostgreSQL cluster it needs
# (testing/services.h) starts once per binary, not once per case.
if(TOUCHLINE_BUILD_TESTS)
  add_executable(touchline_tagging_suite_test suite/tag_store_suite_test.cc)
  target_link_libraries(touchline_tagging_suite_test PRIVATE touchline::tagging touchline::testing_main)
  touchline_apply_common_settings(touchline_tagging_suite_test)
  add_test(NAME tagging.store_suite COMMAND touchline_tagging_suite_test
    WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  set_tests_properties(tagging.store_suite PROPERTIES
    LABELS "tagging;services"
    TIMEOUT 600
    ENVIRONMENT "TOUCHLINE_BINARY_DIR=${PROJECT_BINARY_DIR}")
endif()
