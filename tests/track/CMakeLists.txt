tessera_add_test(test_track DEPS tessera_track tessera_render)
# Rendered multi-body pairs shared with the motion suite.
target_sources(test_track PRIVATE ${PROJECT_SOURCE_DIR}/tests/motion/multibody_scene.cpp
               ${PROJECT_SOURCE_DIR}/tests/motion/rendered_pair.cpp)
