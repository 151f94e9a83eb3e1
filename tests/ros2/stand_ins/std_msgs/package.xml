<?xml version="1.0"?>
<package format="3">
  <name>std_msgs</name><version>0.0.0</version><description>stand-in, tests/ros2/stand_ins/README.md</description>
  <maintainer email="x@example.com">x</maintainer><license>none</license>
  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>
  <depend>builtin_interfaces</depend>
  <member_of_group>rosidl_interface_packages</member_of_group>
  <export><build_type>ament_cmake</build_type></export>
</package>
