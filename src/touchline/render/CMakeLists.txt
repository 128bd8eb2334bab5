touchline_add_module(NAME render MODULES util math video geometry calib detect team track pose EXTERNAL ${OpenCV_LIBS})
