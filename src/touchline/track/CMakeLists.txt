touchline_add_module(NAME track MODULES util math video geometry detect EXTERNAL ${OpenCV_LIBS})
