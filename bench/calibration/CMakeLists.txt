# eWINE cross-check (issue 3): dumps synthetic samples from the pure channel model. The channel model
# source is compiled in directly so this needs neither Bullet nor the rest of uwb::sim.
add_executable(channel_dump
  channel_dump.cc
  ${PROJECT_SOURCE_DIR}/sim/channel_model.cc
)
target_link_libraries(channel_dump PRIVATE uwb::core)
