touchline_add_module(NAME events MODULES util math geometry EXTERNAL ${OpenCV_LIBS})
