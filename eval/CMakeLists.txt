# eval depends on slam/core only: a metric must be usable on any TUM file from any SLAM system.
# OpenCV core/imgcodecs only for reading label PNGs (segmentation IoU); never engine code.
tessera_add_library(tessera_eval DEPS tessera_core opencv_core opencv_imgcodecs)
