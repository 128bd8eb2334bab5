touchline_add_module(NAME io MODULES util math video geometry calib detect team track events metrics EXTERNAL ${OpenCV_LIBS} pugixml::pugixml)
