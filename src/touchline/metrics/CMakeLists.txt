touchline_add_module(NAME metrics MODULES util math video geometry calib detect pose events io EXTERNAL ${OpenCV_LIBS} pugixml::pugixml)
