find_package(CLI11 REQUIRED)
add_executable(uwbsim
  main.cc
  data_input.cc
  generate_command.cc
  linktrack_command.cc
  localize_commands.cc
  model_commands.cc
  render_commands.cc
)
target_include_directories(uwbsim PRIVATE "${PROJECT_SOURCE_DIR}")
target_link_libraries(uwbsim PRIVATE uwb::core uwb::sim CLI11::CLI11)
target_compile_definitions(uwbsim PRIVATE UWB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
find_package(nlohmann_json REQUIRED)
target_link_libraries(uwbsim PRIVATE uwb::localization uwb::model nlohmann_json::nlohmann_json)
target_link_libraries(uwbsim PRIVATE uwb::renders)
