# The `touchline` binary. Every exe/*_command.cc registers its command group;
# they are compiled into the binary directly (not a static library) so that
# their static registrars are always linked.
file(GLOB TOUCHLINE_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_command.cc)
touchline_add_executable(NAME touchline
  SOURCES main.cc command.cc ${TOUCHLINE_COMMAND_SOURCES}
  DEPS ${TOUCHLINE_ALL_LIBS})
target_include_directories(touchline PRIVATE ${PROJECT_SOURCE_DIR}/src)

touchline_add_test(NAME exe SOURCES cli_test.cc analyze_cli_test.cc DEPS touchline::util)
add_dependencies(touchline_exe_test touchline)
