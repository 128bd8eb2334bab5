touchline_add_module(NAME detect MODULES util math video EXTERNAL ${OpenCV_LIBS})
