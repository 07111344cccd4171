# The ROS 2 interface package wake_msgs (colcon build in a ROS 2 workspace; not part of wake's
# own build): the same samples as proto/wake/v1/wake.idl, under the same DDS type names.
cmake_minimum_required(VERSION 3.8)
project(wake_msgs)
find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/FleetState.msg"
  "msg/VesselBirths.msg"
  "msg/Births.msg"
  "msg/LiveSet.msg"
  "msg/ShipState.msg")
ament_package()
