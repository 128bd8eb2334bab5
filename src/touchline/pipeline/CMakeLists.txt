touchline_add_module(NAME pipeline MODULES util video geometry calib detect team track pose events metrics io render EXTERNAL ${OpenCV_LIBS})
