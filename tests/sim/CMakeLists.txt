# The world, scenes, robot and generator.
uwb_add_test(NAME sim_tests
  SOURCES
    scene_test.cc
    robot_test.cc
    trajectory_test.cc
    coverage_test.cc
    world_test.cc
    generator_test.cc
  LIBS uwb::sim)

# The pure channel model and its calibration against ../shared/data.
uwb_add_test(NAME channel_tests
  SOURCES
    channel_model_test.cc
    channel_calibration_test.cc
  LIBS uwb::sim)
