<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>navigation</name>
  <version>0.1.0</version>
  <description>
    Measurement models between the true states and guidance: white Gaussian noise, bias random
    walk, quantisation, delay and dropout per measured quantity (paper 004 Table X, generalised to
    every navigation state), and the nav_noise node that applies them to the episode's topics.
  </description>
  <maintainer email="maintainers@spacegnc.dev">spacegnc maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>spacegnc_util</exec_depend>
  <exec_depend>space_manipulator_dynamics</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>

  <test_depend>python3-pytest</test_depend>
  <test_depend>pinocchio</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
