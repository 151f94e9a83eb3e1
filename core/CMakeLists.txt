add_library(uwb_core
  atomic_file.cc
  config_keys.cc
  empirical_cdf.cc
  csv.cc
  error.cc
  estimate.cc
  estimate_csv.cc
  find_executable.cc
  input_file.cc
  linktrack.cc
  measurement.cc
  measurement_csv.cc
  measurement_table.cc
  range_std.cc
  text.cc
  text_table.cc
)
add_library(uwb::core ALIAS uwb_core)
uwb_setup_library(uwb_core)  # includes, PIC, export as uwb::core, install (cmake/uwb_install.cmake)
target_link_libraries(uwb_core PUBLIC Eigen3::Eigen)
