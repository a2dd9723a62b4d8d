<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>drl_guidance</name>
  <version>0.1.0</version>
  <description>
    Guidance of the servicer arm for motion synchronisation with a tumbling target (paper 000):
    the episode simulation shared by environments and campaigns, the papers' pose errors, a
    classical damped-least-squares resolved-rate baseline, and the Gymnasium environment
    (MotionSync-v0) of learned guidance.
  </description>
  <maintainer email="maintainers@spacegnc.dev">spacegnc maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>episode_loop</exec_depend>
  <exec_depend>spacegnc_util</exec_depend>
  <exec_depend>space_manipulator_dynamics</exec_depend>
  <exec_depend>target_sim</exec_depend>
  <exec_depend>ctc_controller</exec_depend>
  <exec_depend>navigation</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>pinocchio</exec_depend>
  <exec_depend>proxsuite</exec_depend>
  <exec_depend>coal</exec_depend>
  <exec_depend>python3-gymnasium-pip</exec_depend>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>trajectory_msgs</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>python3-onnx-pip</exec_depend>
  <exec_depend>python3-onnxruntime-pip</exec_depend>
  <exec_depend>python3-stable-baselines3-pip</exec_depend>
  <exec_depend>python3-torch</exec_depend>
  <exec_depend>python3-tqdm</exec_depend>
  <exec_depend>python3-onnxscript-pip</exec_depend>

  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-yaml</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
