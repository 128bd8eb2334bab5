touchline_add_module(NAME pipeline MODULES util math video geometry calib detect team track pose events metrics io render EXTERNAL ${OpenCV_LIBS})
