tessera_add_test(test_map DEPS tessera_map tessera_render)
# Rendered multi-body scenes shared with the motion suite, error measures with the track suite.
target_sources(test_map PRIVATE ${PROJECT_SOURCE_DIR}/tests/motion/multibody_scene.cpp
               ${PROJECT_SOURCE_DIR}/tests/motion/rendered_pair.cpp
               ${PROJECT_SOURCE_DIR}/tests/track/track_scene.cpp)
