touchline_add_module(NAME team MODULES util math detect EXTERNAL ${OpenCV_LIBS})
if(TARGET touchline_team_test)
  # The hand labels of the player crops live in testdata/team.
  target_compile_definitions(touchline_team_test PRIVATE TOUCHLINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
