add_library(uwb_core
  atomic_file.cc
  config_keys.cc
  empirical_cdf.cc
  csv.cc
  error.cc
  estimate.cc
  estimate_csv.cc
  find_executable.cc
  linktrack.cc
  measurement.cc
  measurement_csv.cc
  measurement_table.cc
  range_std.cc
  text.cc
  text_table.cc
)
add_library(uwb::core ALIAS uwb_core)
target_include_directories(uwb_core PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(uwb_core PUBLIC Eigen3::Eigen)
