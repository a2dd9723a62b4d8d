<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>ctc_controller</name>
  <version>0.1.0</version>
  <description>
    Computed-torque control of the free-flying servicer (paper 001 eq. (12), paper 002 eq. (3)):
    feedback linearisation on the controller's own Pinocchio model, PD gains of paper 001 Table 1,
    saturation, base and arm set-points.
  </description>
  <maintainer email="maintainers@spacegnc.dev">spacegnc maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>spacegnc_util</exec_depend>
  <exec_depend>space_manipulator_dynamics</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>pinocchio</exec_depend>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>trajectory_msgs</exec_depend>

  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-yaml</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
