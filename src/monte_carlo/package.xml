<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>monte_carlo</name>
  <version>0.1.0</version>
  <description>
    Monte Carlo campaigns of spacegnc (runner, systems, results, statistics, reports and
    figures, paper 004's evaluation) and the spacegnc subcommands episode, launch, mc and report.
  </description>
  <maintainer email="maintainers@spacegnc.dev">spacegnc maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>episode_loop</exec_depend>
  <exec_depend>episode_bags</exec_depend>
  <exec_depend>spacegnc_util</exec_depend>
  <exec_depend>drl_guidance</exec_depend>
  <!-- docking_report: paper 004's evaluation through the campaign runner -->
  <exec_depend>multi_agent_docking</exec_depend>
  <exec_depend>pinocchio</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>space_manipulator_dynamics</exec_depend>
  <exec_depend>target_sim</exec_depend>
  <exec_depend>ctc_controller</exec_depend>
  <exec_depend>navigation</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <!-- for ros2 launch on a ROS 2 install; the pip workspace uses spacegnc launch -->
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>
  <!-- recorder and replay; the bag libraries (mcap, mcap-ros2-support, rosbags) are pip
       dependencies pinned in the repository's requirements.txt -->
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>python3-ray-pip</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-torch</exec_depend>
  <exec_depend>python3-tqdm</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
