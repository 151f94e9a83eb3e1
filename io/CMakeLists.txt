# uwb::io: file formats that need a library (the LinkTrack anchor sidecar YAML, the run metadata JSON,
# loading any log by its kind). Depends on uwb::core; yaml-cpp and nlohmann_json stay PRIVATE.
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)

add_library(uwb_io
  linktrack_log.cc
  measurement_log.cc
  experiment_config.cc
  internal/yaml_fields.cc
  recipe.cc
  run_metadata.cc
  ros2_messages.cc
)
add_library(uwb::io ALIAS uwb_io)
target_include_directories(uwb_io PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(uwb_io
  PUBLIC uwb::core
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json)
