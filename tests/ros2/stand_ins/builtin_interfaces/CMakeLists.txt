# A stand-in for ROS 2's builtin_interfaces (README.md here): only what uwbsim_msgs uses.
cmake_minimum_required(VERSION 3.8)
project(builtin_interfaces)
find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
rosidl_generate_interfaces(${PROJECT_NAME} "msg/Time.msg")
ament_package()
