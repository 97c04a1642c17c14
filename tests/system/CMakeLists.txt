tessera_add_test(test_system DEPS tessera_slam tessera_datasets tessera_synth tessera_render)
# The OpenCV convention test renders its pair with the motion suite's helper.
target_sources(test_system PRIVATE ${PROJECT_SOURCE_DIR}/tests/motion/rendered_pair.cpp)
