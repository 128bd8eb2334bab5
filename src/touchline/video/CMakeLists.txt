touchline_add_module(NAME video MODULES util EXTERNAL ${OpenCV_LIBS})
