uwb_add_test(NAME model_tests
  SOURCES
    classifier_test.cc
    cli_test.cc
    features_test.cc
    labelled_data_test.cc
    metrics_test.cc
    mlp_test.cc
    model_file_test.cc
    python_loader_test.cc
    training_data_hash_test.cc
  LIBS uwb::model)
target_compile_definitions(model_tests PRIVATE UWB_MODEL_TEST_SOURCE_DIR="${UWB_SOURCE_DIR}")
