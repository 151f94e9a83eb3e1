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
target_include_directories(uwb_localization PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(uwb_localization PUBLIC uwb::core PRIVATE Ceres::ceres)
