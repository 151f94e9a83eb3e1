find_package(yaml-cpp REQUIRED)
find_package(urdfdom REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)

add_library(uwb_sim
  channel_model.cc
  generator.cc
  robot.cc
  scene.cc
  scene_snapshot.cc
  trajectory.cc
  world.cc
)
add_library(uwb::sim ALIAS uwb_sim)
uwb_setup_library(uwb_sim)  # includes, PIC, export as uwb::sim, install (cmake/uwb_install.cmake)
target_link_libraries(uwb_sim
  PUBLIC uwb::core
  PRIVATE PkgConfig::BULLET yaml-cpp ${urdfdom_TARGETS})
# urdfdom's imported targets (not ${urdfdom_LIBRARIES}, absolute paths): the exported uwb::sim names them,
# and the installed uwbsimConfig.cmake finds them again with find_dependency(urdfdom).
# Built-in scenes and robots (sim::DataDir): $UWBSIM_DATA_DIR, else the installed share/uwbsim beside the
# running executable, else the source tree.
target_compile_definitions(uwb_sim PRIVATE UWB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                           UWB_DATADIR_FROM_BINDIR="${UWB_DATADIR_FROM_BINDIR}")
