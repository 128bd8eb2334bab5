touchline_add_module(NAME pose MODULES util math geometry detect track EXTERNAL ${OpenCV_LIBS})
