# uwb::pipeline: whole scenarios as one call each (generate, train, classify, localize + evaluate,
# render, plot). The only library that wires the modules together; apps/ and python/ are shells over it.
find_package(nlohmann_json REQUIRED)

add_library(uwb_pipeline
  dataset.cc
  experiment.cc
  frames.cc
  generate.cc
  jobs.cc
  coverage.cc
  internal/cell_samples_file.cc
  internal/coverage_cells.cc
  internal/tag_report.cc
  layout_check.cc
  layout_optimize.cc
  localize.cc
  merge.cc
  messages.cc
  models.cc
  preflight.cc
  render.cc
  shard.cc
  stress.cc
)
add_library(uwb::pipeline ALIAS uwb_pipeline)
uwb_setup_library(uwb_pipeline)  # includes, PIC, export as uwb::pipeline, install (cmake/uwb_install.cmake)
target_link_libraries(uwb_pipeline
  PUBLIC uwb::core uwb::io uwb::sim uwb::model uwb::localization uwb::renders
  PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(uwb_pipeline PRIVATE UWBSIM_VERSION="${PROJECT_VERSION}")
