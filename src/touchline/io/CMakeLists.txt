touchline_add_module(NAME io MODULES util math geometry calib pose track events EXTERNAL ${OpenCV_LIBS} pugixml::pugixml)
if(TARGET touchline_io_test)
  # The committed learned event model lives in models/events.
  target_compile_definitions(touchline_io_test PRIVATE TOUCHLINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
