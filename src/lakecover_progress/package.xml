<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>lakecover_progress</name>
  <version>0.1.0</version>
  <description>Coverage progress: which lakebed cells the sensor saw along the boat's real track, what is left, and the rest replanned.</description>
  <maintainer email="lakecover@users.noreply.github.com">lakecover developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>lakecover_common</exec_depend>
  <exec_depend>lakecover_planner</exec_depend>
  <exec_depend>lakecover_sim</exec_depend>
  <exec_depend>wit_gps_driver</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-rasterio</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
