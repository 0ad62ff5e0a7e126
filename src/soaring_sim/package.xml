<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>soaring_sim</name>
  <version>0.1.0</version>
  <description>Point-mass soaring model, closed-loop climb, dynamics and recorder nodes, graph launcher</description>
  <maintainer email="dev@soaring.local">soaring developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>wind_sensor</exec_depend>
  <exec_depend>esc_controller</exec_depend>
  <exec_depend>soaring_guidance</exec_depend>
  <exec_depend>soaring_common</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-tqdm</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
