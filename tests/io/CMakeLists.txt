uwb_add_test(NAME io_tests
  SOURCES
    linktrack_log_test.cc
    measurement_log_test.cc
    experiment_config_test.cc
    recipe_test.cc
    run_metadata_test.cc
    ros2_bag_test.cc
    ros2_messages_test.cc
  LIBS uwb::io)

uwb_add_test(NAME mcap_tests SOURCES mcap_test.cc LIBS uwb::io)
