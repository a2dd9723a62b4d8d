<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>multi_agent_docking</name>
  <version>0.1.0</version>
  <description>
    Paper 004: three planar 3-DOF chasers docking to a spinning target. Vectorised training and
    evaluation simulators, MAPPO (TorchRL: one actor per chaser, a centralised critic), the LQR
    baseline, inter-agent communication constraints (Table X), a Monte Carlo campaign system, and
    the docking plant, per-chaser guidance and comm-link nodes.
  </description>
  <maintainer email="maintainers@spacegnc.dev">spacegnc maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>spacegnc_util</exec_depend>
  <exec_depend>space_manipulator_dynamics</exec_depend>
  <exec_depend>episode_loop</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>python3-tensordict-pip</exec_depend>
  <exec_depend>python3-torch</exec_depend>
  <exec_depend>python3-torchrl-pip</exec_depend>
  <exec_depend>python3-tqdm</exec_depend>

  <test_depend>python3-pytest</test_depend>
  <test_depend>episode_bags</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
