# Shared GoogleTest main (seeds the random generator) and test helpers.
add_library(touchline_testing_main STATIC test_main.cc test_data.cc services.cc)
add_library(touchline::testing_main ALIAS touchline_testing_main)
target_include_directories(touchline_testing_main PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(touchline_testing_main PUBLIC GTest::gtest GTest::gmock touchline::util)
touchline_apply_common_settings(touchline_testing_main)
