find_package(CLI11 REQUIRED)
add_executable(uwbsim
  main.cc
  flags.cc
  dataset_command.cc
  experiment_command.cc
  export_command.cc
  generate_command.cc
  coverage_command.cc
  layout_check_command.cc
  layout_optimize_command.cc
  bag_info_command.cc
  linktrack_command.cc
  localize_commands.cc
  model_commands.cc
  render_commands.cc
  stress_command.cc
)
target_include_directories(uwbsim PRIVATE "${PROJECT_SOURCE_DIR}")
target_link_libraries(uwbsim PRIVATE uwb::pipeline CLI11::CLI11)
install(TARGETS uwbsim RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
