uwb_add_test(NAME core_tests
  SOURCES
    atomic_file_test.cc
    csv_reader_test.cc
    estimate_csv_test.cc
    find_executable_test.cc
    input_file_test.cc
    linktrack_test.cc
    measurement_csv_test.cc
    measurement_table_test.cc
    range_std_test.cc
    sha256_test.cc
    text_test.cc
    text_table_test.cc
  LIBS uwb::core)

# UWB_REQUIRE_SHARED_DATA (tests/testing/testing.h) with the data pointed somewhere empty: under CI=true the
# real-log tests must FAIL with the message, otherwise they are skipped with it.
set(_uwb_no_data "UWB_SHARED_DATA_DIR=${CMAKE_CURRENT_BINARY_DIR}/no_shared_data")
add_test(NAME shared_data_missing_fails_under_ci
         COMMAND core_tests --gtest_filter=MeasurementCsv.ReadsReal*)
set_tests_properties(shared_data_missing_fails_under_ci PROPERTIES
  ENVIRONMENT "CI=true;${_uwb_no_data};UWB_SOURCE_DIR=${UWB_SOURCE_DIR}"
  PASS_REGULAR_EXPRESSION "ewine_features.csv is missing: reading the real eWINE file was NOT checked [^\n]*\\(CI=true\\).* 2 FAILED TESTS")
add_test(NAME shared_data_missing_skips_outside_ci
         COMMAND core_tests --gtest_filter=MeasurementCsv.ReadsReal*)
set_tests_properties(shared_data_missing_skips_outside_ci PROPERTIES
  ENVIRONMENT "CI=false;${_uwb_no_data};UWB_SOURCE_DIR=${UWB_SOURCE_DIR}"
  PASS_REGULAR_EXPRESSION "ewine_features.csv is missing: reading the real eWINE file was NOT checked .*\\[  SKIPPED \\] 2 tests"
  FAIL_REGULAR_EXPRESSION "FAILED")
