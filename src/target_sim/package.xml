<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>target_sim</name>
  <version>0.1.0</version>
  <description>
    Tumbling target of the spacegnc scenarios: cylinder-plus-panels geometry and inertia,
    torque-free Euler dynamics on the same Lie-group integrator as the servicer, grasp point
    and desired end-effector pose, and the post-grasp desired pose sampler.
  </description>
  <maintainer email="maintainers@spacegnc.dev">spacegnc maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>spacegnc_util</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>pinocchio</exec_depend>
  <exec_depend>space_manipulator_dynamics</exec_depend>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
