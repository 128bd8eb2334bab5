# HTTP API and web UI host (`touchline serve`). cpp-httplib comes from Debian's
# libcpp-httplib-dev as a header plus a shared library; its pkg-config file
# carries the CPPHTTPLIB_*_SUPPORT defines that the library was built with,
# which must match or the Request/Response layouts differ (crash at run time).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPP_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

touchline_add_module(NAME server
  MODULES util track pose tagging
  EXTERNAL PkgConfig::CPP_HTTPLIB Threads::Threads)
# Where `touchline serve` finds the front end when --web is not given.
target_compile_definitions(touchline_server PRIVATE
  TOUCHLINE_DEFAULT_WEB_DIR="${PROJECT_SOURCE_DIR}/web")
# Lets exe/serve_command.cc tell a build without the server (TOUCHLINE_SERVER_ENABLED=OFF).
target_compile_definitions(touchline_server PUBLIC TOUCHLINE_HAS_SERVER=1)

# End-to-end browser tests: playwright-core (web/node_modules, installed by
# scripts/setup.sh) drives Debian's /usr/bin/chromium against `touchline serve`.
if(TOUCHLINE_BUILD_TESTS)
  find_program(TOUCHLINE_NODE node)
  if(TOUCHLINE_NODE)
    add_test(NAME browser.e2e
      COMMAND ${TOUCHLINE_NODE} --test --test-concurrency=1 ${PROJECT_SOURCE_DIR}/web/test/e2e.test.mjs
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/web)
    set_tests_properties(browser.e2e PROPERTIES
      LABELS browser
      RUN_SERIAL TRUE
      TIMEOUT 600
      ENVIRONMENT "TOUCHLINE_BIN=$<TARGET_FILE:touchline>;TOUCHLINE_WEB_DIR=${PROJECT_SOURCE_DIR}/web")
  else()
    message(WARNING "node not found: the browser tests (label browser) are not registered; run scripts/setup.sh")
  endif()
endif()
