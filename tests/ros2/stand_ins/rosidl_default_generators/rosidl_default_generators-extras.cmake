# Shim: the generators Debian 12 packages (C and C++), in place of ROS 2's full set.
find_package(rosidl_cmake REQUIRED)
find_package(rosidl_generator_c REQUIRED)
find_package(rosidl_generator_cpp REQUIRED)
