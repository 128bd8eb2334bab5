touchline_add_module(NAME metrics MODULES util math video geometry calib detect EXTERNAL ${OpenCV_LIBS} pugixml::pugixml)
