find_package(nlohmann_json REQUIRED)
uwb_add_test(NAME pipeline_tests
  SOURCES
    cell_samples_file_test.cc
    coverage_test.cc
    dataset_test.cc
    experiment_test.cc
    generate_test.cc
    jobs_test.cc
    layout_check_test.cc
    layout_optimize_test.cc
    localize_test.cc
    models_test.cc
    parallel_for_test.cc
    preflight_test.cc
    stress_test.cc
  LIBS uwb::pipeline nlohmann_json::nlohmann_json)
