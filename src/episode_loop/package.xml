<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>episode_loop</name>
  <version>0.1.0</version>
  <description>
    One episode loop of spacegnc (plant, target, navigation, controller at 100 Hz, guidance at
    its period, monitor) with the papers' tasks as plug-ins: motion synchronisation first.
    The episode-file sections, the papers' verdict, the in-process runner, the episode_monitor
    node, and the graph's node table and launcher.
  </description>
  <maintainer email="maintainers@spacegnc.dev">spacegnc maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>spacegnc_util</exec_depend>
  <exec_depend>space_manipulator_dynamics</exec_depend>
  <exec_depend>target_sim</exec_depend>
  <exec_depend>navigation</exec_depend>
  <exec_depend>ctc_controller</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>pinocchio</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <!-- for ros2 launch on a ROS 2 install; the pip workspace uses spacegnc launch -->
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
