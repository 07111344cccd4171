<?xml version="1.0"?>
<!-- A ROS 2 interface package of waked's DDS types (proto/wake/v1/wake.idl): build it in a
     colcon workspace to echo or subscribe to rt/wake/* from ROS 2 nodes (docs/daemon.md,
     "Distribution"). -->
<package format="3">
  <name>wake_msgs</name>
  <version>1.0.0</version>
  <description>Ship wakes as waked publishes them: fleet state, particle births and live sets, and the ship state it subscribes to.</description>
  <maintainer email="wake@localhost">wake</maintainer>
  <license>wake (packaging/debian/copyright)</license>
  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>
  <exec_depend>rosidl_default_runtime</exec_depend>
  <member_of_group>rosidl_interface_packages</member_of_group>
  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
