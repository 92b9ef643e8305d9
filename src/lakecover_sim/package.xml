<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>lakecover_sim</name>
  <version>0.1.0</version>
  <description>Deterministic survey-drive simulator: WitMotion bytes and DragonFly CAN frames recorded as bags, and the whole pipeline replayed offline.</description>
  <maintainer email="lakecover@users.noreply.github.com">lakecover developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>lakecover_common</exec_depend>
  <exec_depend>lakecover_planner</exec_depend>
  <exec_depend>wit_gps_driver</exec_depend>
  <exec_depend>dragonfly_radar_driver</exec_depend>
  <exec_depend>obstacle_monitor</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
