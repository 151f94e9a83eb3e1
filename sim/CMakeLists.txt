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
target_include_directories(uwb_sim PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(uwb_sim
  PUBLIC uwb::core
  PRIVATE PkgConfig::BULLET yaml-cpp ${urdfdom_LIBRARIES})
target_include_directories(uwb_sim PRIVATE ${urdfdom_INCLUDE_DIRS})
# Built-in scenes and robots are found relative to the source tree unless UWBSIM_DATA_DIR is set.
target_compile_definitions(uwb_sim PRIVATE UWB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
