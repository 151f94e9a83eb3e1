# ONNX's own protobuf messages, to read the ONNX export back (onnx_export_test.cc, cli_test.cc).
find_package(Protobuf REQUIRED)
find_package(ONNX REQUIRED)
uwb_add_test(NAME model_tests
  SOURCES
    classifier_test.cc
    cli_test.cc
    features_test.cc
    labelled_data_test.cc
    metrics_test.cc
    mlp_test.cc
    onnx_export_test.cc
    model_file_test.cc
    python_loader_test.cc
    training_data_hash_test.cc
  LIBS uwb::model onnx_proto)
target_compile_definitions(model_tests PRIVATE UWB_MODEL_TEST_SOURCE_DIR="${UWB_SOURCE_DIR}")
