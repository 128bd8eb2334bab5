touchline_add_module(NAME render MODULES util math geometry detect pose EXTERNAL ${OpenCV_LIBS})
