<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>lakecover_bringup</name>
  <version>0.1.0</version>
  <description>Whole-boat launch, drive recorder, go/no-go preflight and deployment files (udev, systemd) for the Jetyak.</description>
  <maintainer email="lakecover@users.noreply.github.com">lakecover developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>lakecover_common</exec_depend>
  <exec_depend>lakecover_planner</exec_depend>
  <exec_depend>wit_gps_driver</exec_depend>
  <exec_depend>dragonfly_radar_driver</exec_depend>
  <exec_depend>obstacle_monitor</exec_depend>
  <exec_depend>lakecover_progress</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-rosbags-pip</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
