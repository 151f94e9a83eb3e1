uwb_add_test(NAME localization_tests
  SOURCES
    epoch_solver_test.cc
    epochs_test.cc
    error_statistics_test.cc
    localizer_test.cc
    evaluation_test.cc
  LIBS uwb::localization)
