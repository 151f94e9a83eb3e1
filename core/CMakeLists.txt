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
  plain_name.cc
  range_std.cc
  sha256.cc
  text.cc
  text_table.cc
)
add_library(uwb::core ALIAS uwb_core)
uwb_setup_library(uwb_core)  # includes, PIC, export as uwb::core, install (cmake/uwb_install.cmake)
# libcrypto: SHA-256 (sha256.cc) of model training data and of the files records vouch for.
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
target_link_libraries(uwb_core PUBLIC Eigen3::Eigen PRIVATE OpenSSL::Crypto)
