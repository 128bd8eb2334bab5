touchline_add_module(NAME geometry MODULES util EXTERNAL ${OpenCV_LIBS})
