# colcon build of io/ros2/uwbsim_msgs with Debian's ament_cmake and ROS 2's C/C++ IDL generators, and a C++
# consumer of the generated headers (colcon_build_test.sh says what it checks).
add_test(NAME ros2_uwbsim_msgs_colcon_build
         COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/colcon_build_test.sh" "${CMAKE_CURRENT_BINARY_DIR}/colcon_ws")
