touchline_add_module(NAME calib MODULES util math video geometry EXTERNAL ${OpenCV_LIBS})
# The shipped pitch-landmark model (models/pitch-landmarks/, trained by
# train/pitch_landmarks/) is read from the source tree.
target_compile_definitions(touchline_calib PRIVATE TOUCHLINE_SOURCE_MODEL_DIR="${PROJECT_SOURCE_DIR}/models")
