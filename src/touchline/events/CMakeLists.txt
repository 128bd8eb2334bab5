touchline_add_module(NAME events MODULES util EXTERNAL ${OpenCV_LIBS})
