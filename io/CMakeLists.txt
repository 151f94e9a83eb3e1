# uwb::io: file formats that need a library (the LinkTrack anchor sidecar YAML, the run metadata JSON,
# MCAP bags, loading any log by its kind). Depends on uwb::core; yaml-cpp, nlohmann_json, libzstd and liblz4
# stay PRIVATE.
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)

add_library(uwb_io
  linktrack_log.cc
  measurement_log.cc
  experiment_config.cc
  internal/yaml_fields.cc
  internal/mcap_compression.cc
  internal/mcap_crc32.cc
  internal/mcap_reader.cc
  internal/nodeframe_schema.cc
  mcap.cc
  recipe.cc
  ros2_bag.cc
  run_metadata.cc
  ros2_messages.cc
)
add_library(uwb::io ALIAS uwb_io)
uwb_setup_library(uwb_io)  # includes, PIC, export as uwb::io, install (cmake/uwb_install.cmake)
target_link_libraries(uwb_io
  PUBLIC uwb::core
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json PkgConfig::ZSTD PkgConfig::LZ4)
