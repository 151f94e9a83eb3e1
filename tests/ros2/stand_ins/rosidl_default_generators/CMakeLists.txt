# A stand-in for ROS 2's rosidl_default_generators (README.md here).
cmake_minimum_required(VERSION 3.8)
project(rosidl_default_generators NONE)
find_package(ament_cmake REQUIRED)
ament_package(CONFIG_EXTRAS "rosidl_default_generators-extras.cmake")
