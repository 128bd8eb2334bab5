touchline_add_module(NAME pose MODULES util math video geometry calib detect team track EXTERNAL ${OpenCV_LIBS})
