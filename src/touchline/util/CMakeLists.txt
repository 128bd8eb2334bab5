touchline_add_library(NAME util
  SOURCES allocator.cc status.cc log.cc paths.cc file.cc strings.cc csv.cc json.cc flags.cc random.cc version.cc
  DEPS nlohmann_json::nlohmann_json fmt::fmt Threads::Threads)
target_compile_definitions(touchline_util PRIVATE
  TOUCHLINE_DEFAULT_DATA_DIR="${TOUCHLINE_DEFAULT_SHARED_DIR}/data"
  TOUCHLINE_DEFAULT_MODEL_DIR="${TOUCHLINE_DEFAULT_SHARED_DIR}/models"
  TOUCHLINE_PROJECT_MODEL_DIR="${CMAKE_SOURCE_DIR}/models"
  TOUCHLINE_VERSION="${PROJECT_VERSION}")

touchline_add_test(NAME util
  SOURCES csv_test.cc flags_test.cc json_test.cc strings_test.cc file_test.cc
  DEPS touchline::util)
