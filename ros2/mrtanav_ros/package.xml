<?xml version="1.0"?>
<package format="3">
  <name>mrtanav_ros</name>
  <version>0.1.0</version>
  <description>ROS 2 node running an exported mrtanav policy (ONNX) on each Turtlebot3 of a team.</description>
  <maintainer email="mrtanav@example.org">mrtanav developers</maintainer>
  <license>MIT</license>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
