uwb_add_test(NAME core_tests
  SOURCES
    atomic_file_test.cc
    find_executable_test.cc
    linktrack_test.cc
    measurement_csv_test.cc
    range_std_test.cc
  LIBS uwb::core)
