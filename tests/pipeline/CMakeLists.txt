uwb_add_test(NAME pipeline_tests
  SOURCES
    generate_test.cc
    localize_test.cc
    models_test.cc
  LIBS uwb::pipeline)
