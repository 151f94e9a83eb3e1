find_package(Ceres REQUIRED)

add_library(uwb_localization
  epoch_solver.cc
  epochs.cc
  error_statistics.cc
  evaluation.cc
  localizer.cc
  method.cc
)
add_library(uwb::localization ALIAS uwb_localization)
uwb_setup_library(uwb_localization)  # includes, PIC, export as uwb::localization, install (cmake/uwb_install.cmake)
target_link_libraries(uwb_localization PUBLIC uwb::core PRIVATE Ceres::ceres)
